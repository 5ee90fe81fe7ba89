#pragma once
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "fem/problem.hpp"
#include "reduced/reduced_model.hpp"
#include "sim/load_problem.hpp"

namespace stvkc {

int cmd_modes(const std::vector<std::string>& argv);
int cmd_static(const std::vector<std::string>& argv);
int cmd_simulate(const std::vector<std::string>& argv);
int cmd_precompute(const std::vector<std::string>& argv);
int cmd_generate(const std::vector<std::string>& argv);
int cmd_report(const std::vector<std::string>& argv);

// The scene argument of a subcommand: exactly one positional.
std::string scene_argument(const Args& args, const char* command);

// --full or --reduced, exactly one; true for --full.
bool full_or_reduced(const Args& args, const char* command);

// The reduced model of a --reduced run: --model FILE, or precomputed from the scene in memory.
ReducedModel reduced_model_for(const Args& args, const Problem& problem);

}  // namespace stvkc
