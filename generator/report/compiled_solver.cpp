#include "report/compiled_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "common/error.hpp"
#include "common/renderer.hpp"
#include "common/subprocess.hpp"
#include "common/tool_paths.hpp"
#include "model/model_file.hpp"

namespace stvkc {

namespace fs = std::filesystem;

CompiledSolver build_solver(const ReducedModel& model, const fs::path& dir,
                            const std::string& form) {
  fs::create_directories(dir);
  const fs::path header = dir / (model.name + ".json");
  write_model(model, header);
  CompiledSolver s;
  const ProcessResult rendered = run_renderer({header, dir, form, "", "", "stvkc report", ""});
  if (rendered.exit_code != 0) fail("rendering {} failed:\n{}", header.string(), rendered.err);
  s.render_seconds = rendered.seconds;
  // The renderer's last line says which form it chose: "...: r = 20, table, double -> ...".
  const std::regex chosen(R"(r = \d+, (\w+), )");
  std::smatch m;
  s.form = std::regex_search(rendered.err, m, chosen) ? m[1].str() : form;

  s.exe = dir / "solver";
  std::vector<std::string> cmd = {cxx_compiler(),
                                  "-std=c++20",
                                  "-O3",
                                  "-march=native",
                                  "-DNDEBUG",
                                  "-I" + dir.string(),
                                  "-I" + runtime_include_dir().string(),
                                  "-I" + eigen_include_dir(),
                                  fmt::format("-DSTVKC_MODEL_HEADER=\"{}.hpp\"", model.name),
                                  fmt::format("-DSTVKC_MODEL=stvk::models::{}::Model", model.name),
                                  solver_driver_source().string()};
  if (fs::exists(dir / (model.name + ".cpp")))
    cmd.push_back((dir / (model.name + ".cpp")).string());
  cmd.insert(cmd.end(), {"-o", s.exe.string()});
  const ProcessResult compiled = run_process(cmd);
  if (compiled.exit_code != 0)
    fail("compiling the generated solver failed:\n{}\n{}", command_line(cmd), compiled.err);
  s.compile_seconds = compiled.seconds;
  return s;
}

std::vector<CompiledSolver> build_solvers(const std::vector<SolverJob>& jobs) {
  std::vector<CompiledSolver> solvers(jobs.size());
  std::vector<std::exception_ptr> errors(jobs.size());
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i; (i = next++) < jobs.size();) {
      try {
        solvers[i] = build_solver(*jobs[i].model, jobs[i].dir, jobs[i].form);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const std::size_t count =
      std::min<std::size_t>(jobs.size(), std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> threads;
  for (std::size_t t = 1; t < count; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return solvers;
}

SolverRun run_solver(const CompiledSolver& s, int r, int steps) {
  const fs::path traj = s.exe.parent_path() / "trajectory.bin";
  const ProcessResult p = run_process({s.exe.string(), std::to_string(steps), traj.string()});
  if (p.exit_code != 0)
    fail("the generated solver {} failed (exit {}):\n{}", s.exe.string(), p.exit_code, p.err);
  SolverRun run;
  std::istringstream summary(p.out);
  std::string key;
  while (summary >> key) {
    if (key == "steps")
      summary >> run.steps;
    else if (key == "fallbacks")
      summary >> run.fallbacks;
    else if (key == "diverged_at")
      summary >> run.diverged_at;
    else if (key == "over_budget")
      summary >> run.over_budget;
    else if (key == "mean_newton")
      summary >> run.mean_newton;
    else if (key == "median_step_us")
      summary >> run.median_step_us;
  }
  std::ifstream in(traj, std::ios::binary);
  run.q.resize(r, run.steps + 1);
  in.read(reinterpret_cast<char*>(run.q.data()),
          static_cast<std::streamsize>(sizeof(double) * run.q.size()));
  if (!in)
    fail("{}: the solver's trajectory is shorter than its {} steps", traj.string(), run.steps);
  return run;
}

}  // namespace stvkc
