#pragma once
// The subcommands of stvkc. Each one registers its options on the CLI11 app and hands back what
// to run once the command line has parsed; main.cpp owns parsing, help, and the exit codes.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "common/error.hpp"
#include "fem/problem.hpp"
#include "reduced/reduced_model.hpp"

namespace stvkc {

// Bad usage CLI11 cannot see (options that conflict once their meaning is known): exit code 2
// with the command's usage, like a parse error.
class UsageError : public Error {
 public:
  using Error::Error;
};

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  // called only after the command line parsed
};

Command add_modes(CLI::App& parent);
Command add_precompute(CLI::App& parent);
Command add_generate(CLI::App& parent);
Command add_report(CLI::App& parent);
Command add_static(CLI::App& parent);
Command add_simulate(CLI::App& parent);

// Checks a whole number >= min on the text as typed, before CLI11 converts it, so "2.5", "4x"
// and "four" are refused with one message instead of being truncated or wrapped around.
CLI::Validator whole_number(int min);

// The options of a command that runs the full space or the reduced model (static, simulate).
struct SolveChoice {
  bool full = false, reduced = false;
  std::string model;  // --model FILE; empty: precompute from the scene in memory
  bool quiet = false;
};

// Adds --full, --reduced, --model and --quiet to a command.
void add_solve_choice(CLI::App& command, SolveChoice& choice);

// --full or --reduced, exactly one; true for --full.
bool full_or_reduced(const SolveChoice& choice, const char* command);

// The reduced model of a --reduced run: --model FILE, or precomputed from the scene in memory.
ReducedModel reduced_model_for(const SolveChoice& choice, const Problem& problem);

}  // namespace stvkc
