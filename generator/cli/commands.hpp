#pragma once
// The commands of stvkc: what each reads from the command line, and what runs it. main.cpp
// declares the command line itself with CLI11 and owns help, errors and exit codes. CLI11 is
// kept to that one translation unit, and Eigen out of it, since both are slow to compile and a
// first build (scripts/demo.sh) waits for every file here.
#include <string>
#include <vector>

#include "common/error.hpp"

namespace stvkc {

struct Problem;
struct ReducedModel;

// Bad usage CLI11 cannot see (options that conflict once their meaning is known): exit code 2
// with the command's usage, like a parse error.
class UsageError : public Error {
 public:
  using Error::Error;
};

// The options of a command that runs the full space or the reduced model (static, simulate).
struct SolveChoice {
  bool full = false, reduced = false;
  std::string model;  // --model FILE; empty: precompute from the scene in memory
  bool quiet = false;
};

struct ModesArgs {
  std::string scene;
  int n = 10;
};

struct InputsArgs {
  std::string scene;
};

struct PrecomputeArgs {
  std::string input, out;
  int size = 0;     // 0: the scene's basis.size
  int threads = 0;  // 0: all cores
  bool quiet = false;
  std::string depfile;  // empty: none
};

struct GenerateArgs {
  std::string model, out_dir;
  std::string form, scalar, name;  // empty: as the model file says
  std::string c4_layout;           // empty: the renderer's choice by r and scalar
};

struct LayoutArgs {
  std::string model, out;
  std::string scalar = "double";
  std::string c4_layout;  // empty: no tables, only the surface
  std::string name;       // the renderer's --name, checked here as a model's name is
};

struct ReportArgs {
  std::string scene;
  std::string out_dir;  // empty: out/report/<the scene's folder>
  std::vector<int> sizes;
  std::vector<std::string> bases;
  int projection_steps = 0;
  bool quiet = false, no_plots = false;
};

// ReportOptions' defaults, so that the help shows what a run without the option uses.
ReportArgs default_report_args();

struct StaticArgs {
  std::string scene;
  std::string out = "u.csv";
  SolveChoice choice;
};

struct SimulateArgs {
  std::string scene, out;
  std::string vtk_dir;  // empty: no ParaView series
  int vtk_every = 1;
  SolveChoice choice;
};

int cmd_modes(const ModesArgs& args);
int cmd_precompute(const PrecomputeArgs& args);
int cmd_inputs(const InputsArgs& args);
int cmd_generate(const GenerateArgs& args);
int cmd_layout(const LayoutArgs& args);
int cmd_report(const ReportArgs& args);
int cmd_static(const StaticArgs& args);
int cmd_simulate(const SimulateArgs& args);

// --full or --reduced, exactly one; true for --full.
bool full_or_reduced(const SolveChoice& choice, const char* command);

// The reduced model of a --reduced run: --model FILE, or precomputed from the scene in memory.
ReducedModel reduced_model_for(const SolveChoice& choice, const Problem& problem);

}  // namespace stvkc
