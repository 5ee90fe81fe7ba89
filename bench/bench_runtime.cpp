// Run time of the reduced model: generated models of examples/bench/scene.toml (10,000 triangles,
// 10 linear modes and their modal derivatives) in both forms and scalars, against the reference
// evaluator (generic tables at run time) and direct projection of the full mesh (no precompute).
//
//   bench_runtime [--machine=FILE] [--model=FILE] [Google Benchmark flags]
//
// Benchmarks, per model or baseline and r: `force` (internal_force), `stiffness`, `fused`
// (internal_force_and_stiffness) — one call each, at a realistic q (3 × the linear sag under
// gravity) — and `step`: one implicit Newmark step with the scene's settings and gravity on.
// Times are CPU time of the benchmark thread (the machine is shared; Google Benchmark's rate
// counters use it too); the wall-clock column is in the console/JSON output as well.
//
// Counters:
//   FLOP/s  the flops of the formula below per call, divided by the time. They are the useful
//           operations of the polynomial, the same for every form: zero padding, halved diagonals
//           and pruned zeros do not change them.
//   bytes   the coefficient bytes one call reads, as the generated code lays them out (table form:
//           the padded tables of the generated .cpp; unrolled: its literals; reference: the model
//           file's packed tables).
//   limit   the fraction of the binding limit reached: t_limit / t, with
//           t_limit = max(flops / FMA peak, bytes / read bandwidth of the cache level the bytes fit
//           in), the peak and bandwidths of this machine as bench/machine_limits measured them
//           (read from --machine=FILE, default build/bench/machine.json next to this program; run
//           machine_limits first, scripts/bench.sh does). Without that file it is 0. (A rate
//           counter: the console prints it with a "/s" it does not have.) limit_us is t_limit.
//
// The flop count, with P = r (r + 1) / 2 pairs (a multiply-add is 2 flops):
//   z_p = w q_i q_j            2P − r
//   M3 = C3 q                  2 P r      (P × r table)
//   M4 = C4 z                  2 P²       (the symmetric P × P pair table times z; the code reads
//                                          its packed triangle once and uses each entry twice)
//   f = (K0 + 3 M3 + 4 M4) q   4P + 2 r²  (G over the pairs, then G q)
//   K = K0 + 6 M3 + 12 M4      4P
//   W (energy, in a step)      5P
//   force = z + M3 + M4 + f; stiffness = z + M3 + M4 + K; fused = z + M3 + M4 + f + K;
//   step = fused + W + r³/3 (the LDLᵀ or Cholesky factorization) + 3 r² (forming A, two
//          triangular solves) + 30 r (Newmark vector updates), to within a few r: at r ≥ 10 the
//          pair terms are > 90 % of it.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "common/pairs.hpp"
#include "fem/problem.hpp"
#include "model/model_file.hpp"
#include "reduced/precompute.hpp"
#include "reduced/projected_model.hpp"
#include "reduced/reference_evaluator.hpp"
#include "runtime_bench.hpp"
#include "sim/load_problem.hpp"
#include "stvk/safe_newmark.hpp"

#ifdef STVKC_HAVE_BENCH_MODELS
namespace stvkc::bench {
void register_bench_models();  // bench/models: generated from the list in its CMakeLists.txt
}
#endif

namespace stvkc::bench {
namespace {

const char* const kScene = STVKC_SOURCE_DIR "/examples/bench/scene.toml";
const int kSizes[] = {5, 10, 20, 30, 40, 60};

// --- flops and bytes -----------------------------------------------------------------------------

// m4_flops: M4 = C4(·,·,q,q), 2 P² for the pair tables (full or packed: the packed triangle does
// the same multiply-adds on half the numbers).
double flops(Op op, int r_int, double m4_flops = -1) {
  const double r = r_int, P = r * (r + 1) / 2;
  const double pair_terms = (2 * P - r) + 2 * P * r + (m4_flops >= 0 ? m4_flops : 2 * P * P);
  const double f = 4 * P + 2 * r * r, K = 4 * P;
  switch (op) {
    case Op::force:
      return pair_terms + f;
    case Op::stiffness:
      return pair_terms + K;
    case Op::fused:
      return pair_terms + f + K;
    case Op::step:
      return pair_terms + f + K + 5 * P + r * r * r / 3 + 3 * r * r + 30 * r;
  }
  return 0;
}

// How many times a call reads the K0 table: the force, the stiffness and the energy read it once
// each (the fused call two of them, a step all three).
int k0_reads(Op op) {
  switch (op) {
    case Op::force:
      return 1;
    case Op::stiffness:
      return 1;
    case Op::fused:
      return 2;
    case Op::step:
      return 3;
  }
  return 1;
}

// What a generated table-form .cpp says of its C4 table (templates/tables.j2): its size, and
// which layout it is: the full (pairs × pairs) table, its packed lower triangle, or the distinct
// entries of the fully symmetric tensor.
struct C4Layout {
  long size = 0;
  std::string name = "packed_triangle";
};

std::optional<C4Layout> generated_c4_layout(const std::string& source) {
  std::ifstream in(source);
  std::string line;
  static const std::regex size(R"(Kernel::kC4Size == (\d+),)");
  static const std::regex name(R"(stvk::C4Layout::(\w+),)");
  std::smatch m;
  std::optional<long> n;
  std::string layout = "packed_triangle";
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, size)) n = std::stol(m[1]);
    if (std::regex_search(line, m, name)) layout = m[1];
  }
  if (!n) return std::nullopt;
  return C4Layout{*n, layout};
}

// The C4 layout of a model (cached per source file): what its .cpp says, else the packed
// triangle; unrolled models have none.
const C4Layout& c4_layout_of(const ModelInfo& info) {
  static std::map<std::string, C4Layout> from_source;
  auto it = from_source.find(info.source);
  if (it == from_source.end()) {
    std::optional<C4Layout> layout;
    if (!info.source.empty()) layout = generated_c4_layout(info.source);
    it = from_source.emplace(info.source, layout.value_or(C4Layout{-1})).first;
  }
  return it->second;
}

// The symmetric layout's M4 (stvk/symmetric_c4.hpp): four multiply-adds per stored C4 number and
// three per number of T (both with their padding to cache lines), in place of the pair formula's
// 2 P² flops.
double symmetric_m4_flops(int r_int, int scalar_bytes, long c4_size) {
  const long block = 64 / scalar_bytes;
  long t3 = 0;
  for (long k = 0; k < r_int; ++k)
    for (long j = 0; j <= k; ++j) t3 += (j / block + 1) * block;
  return 8.0 * static_cast<double>(c4_size) + 6.0 * static_cast<double>(t3);
}

// The table form's layout (runtime/stvk/table_layout.hpp): K0 and C3 rows padded to whole cache
// lines; C4 either in full with rows padded like them, or its packed lower triangle with rows
// padded to whole lines too.
double table_bytes(const ModelInfo& info, Op op) {
  const long r = info.r, P = num_pairs(info.r), block = 64 / info.scalar_bytes;
  const long padded = (P + block - 1) / block * block;
  long triangle = 0;
  for (long p = 0; p < P; ++p) triangle += (p / block + 1) * block;
  const C4Layout& layout = c4_layout_of(info);
  long c4 = triangle;
  if (layout.size < 0) {
    static bool said = false;
    if (!said) {
      fmt::print(stderr,
                 "bench_runtime: no kC4Size in {}; assuming the packed triangle of "
                 "stvk/table_layout.hpp ({} numbers)\n",
                 info.source, triangle);
      said = true;
    }
  } else {
    c4 = layout.size;  // the file's, which the .cpp static_asserts against stvk/table_layout.hpp
  }
  const long loads = op == Op::step ? r : 0;  // kLoad0, the gravity load
  return static_cast<double>(info.scalar_bytes) *
         static_cast<double>(k0_reads(op) * padded + r * padded + c4 + loads);
}

// The unrolled form's literals: every C3 and C4 term once per use (C4 appears in both rows of a
// pair, so P² of them) and K0 per read.
double unrolled_bytes(const ModelInfo& info, Op op) {
  const double r = info.r, P = num_pairs(info.r);
  return info.scalar_bytes * (P * r + P * P + k0_reads(op) * P + (op == Op::step ? r : 0));
}

// The reference evaluator reads the model file's tables: K0 (r × r, twice), C3 (P × r) and the
// packed C4 triangle.
double reference_bytes(int r_int, Op op) {
  const double r = r_int, P = num_pairs(r_int);
  return 8 * (2 * r * r + P * r + P * (P + 1) / 2 + (op == Op::step ? r : 0));
}

// --- this machine's limits -----------------------------------------------------------------------

struct Bandwidth {
  std::string level;
  double buffer_bytes = 0, bytes_per_second = 0;
};

struct MachineLimits {
  bool loaded = false;
  std::string file;
  double fma_peak[2] = {0, 0};  // flop/s: double, float
  double cache[3] = {48 << 10, 1 << 20, 32 << 20};
  std::vector<Bandwidth> bandwidth;
};

MachineLimits& machine() {
  static MachineLimits m;
  return m;
}

void load_machine(const std::string& path) {
  MachineLimits& m = machine();
  m.file = path;
  std::ifstream in(path);
  if (!in) {
    fmt::print(stderr,
               "bench_runtime: no {}: the `limit` counter will be 0 (run "
               "machine_limits first, or pass --machine=FILE)\n",
               path);
    return;
  }
  const nlohmann::json j = nlohmann::json::parse(in);
  m.fma_peak[0] = j.at("fma_peak_gflops").at("double").at("best").get<double>() * 1e9;
  m.fma_peak[1] = j.at("fma_peak_gflops").at("float").at("best").get<double>() * 1e9;
  const auto& c = j.at("cache_bytes");
  const char* names[] = {"L1", "L2", "L3"};
  for (int i = 0; i < 3; ++i)
    if (c.at(names[i]).get<double>() > 0) m.cache[i] = c.at(names[i]).get<double>();
  // One core reads at L3 speed only from its own CCX's share of the L3 (32 MB on this EPYC); the
  // VM reports the whole socket's (16 × 32 MB), so the L3 level is capped at 32 MB.
  m.cache[2] = std::min(m.cache[2], 32.0 * (1 << 20));
  for (const auto& b : j.at("read_bandwidth")) {
    m.bandwidth.push_back({b.at("level").get<std::string>(), b.at("buffer_bytes").get<double>(),
                           b.at("best_gbs").get<double>() * 1e9});
  }
  m.loaded = true;
}

// The measured bandwidth for a working set: the level it fits in (by capacity) and, of that
// level's measurements, the one whose buffer size is nearest (log scale).
const Bandwidth* bandwidth_for(double working_set) {
  const MachineLimits& m = machine();
  const char* level = working_set <= m.cache[0]   ? "L1"
                      : working_set <= m.cache[1] ? "L2"
                      : working_set <= m.cache[2] ? "L3"
                                                  : "DRAM";
  const Bandwidth* best = nullptr;
  for (const Bandwidth& b : m.bandwidth) {
    if (b.level.rfind(level, 0) != 0) continue;
    if (!best || std::abs(std::log(b.buffer_bytes / working_set)) <
                     std::abs(std::log(best->buffer_bytes / working_set)))
      best = &b;
  }
  return best;
}

std::string megabytes(double bytes) {
  return bytes >= 1e6 ? fmt::format("{:.2f} MB", bytes / 1e6)
                      : fmt::format("{:.1f} KB", bytes / 1e3);
}

void add_counters(benchmark::State& state, double n_flops, double n_bytes, int scalar_bytes,
                  const std::string& what) {
  using benchmark::Counter;
  state.counters["FLOP/s"] = Counter(n_flops, Counter::kIsIterationInvariantRate);
  state.counters["bytes"] = Counter(n_bytes);
  state.counters["B/s"] = Counter(n_bytes, Counter::kIsIterationInvariantRate);
  std::string label = what;
  if (machine().loaded) {
    const double t_fma = n_flops / machine().fma_peak[scalar_bytes == 4 ? 1 : 0];
    const Bandwidth* bw = bandwidth_for(n_bytes);
    const double t_mem = bw ? n_bytes / bw->bytes_per_second : 0;
    const double t_limit = std::max(t_fma, t_mem);
    state.counters["limit"] = Counter(t_limit, Counter::kIsIterationInvariantRate);
    state.counters["limit_us"] = Counter(t_limit * 1e6);
    label += t_mem >= t_fma ? fmt::format(", {}-bound ({})", bw->level, megabytes(n_bytes))
                            : fmt::format(", FMA-bound ({})", megabytes(n_bytes));
  }
  state.SetLabel(label);
}

// --- baselines -----------------------------------------------------------------------------------

std::string g_model_file;

// The bench scene's model at its full size (from --model, the r = 60 model bench/models builds, or
// precomputed here), its cuts to each r, and the scene's FEM for the projection.
struct Baseline {
  ReducedModel full;
  Problem problem;
  std::map<int, ReducedModel> cut;

  static Baseline& get() {
    static Baseline b = [] {
      Baseline x;
      x.problem = load_problem(kScene);
      if (!g_model_file.empty() && std::filesystem::exists(g_model_file)) {
        x.full = read_model(g_model_file);
      } else {
        fmt::print(stderr, "bench_runtime: no model file{}; precomputing {} (r = {})\n",
                   g_model_file.empty() ? "" : " " + g_model_file, kScene,
                   x.problem.scene.basis.size);
        PrecomputeOptions o;
        o.progress = false;
        x.full = precompute(x.problem, o);
      }
      return x;
    }();
    return b;
  }

  const ReducedModel& at(int r) {
    auto it = cut.find(r);
    if (it == cut.end()) it = cut.emplace(r, truncate(full, r)).first;
    return it->second;
  }
};

Eigen::VectorXd realistic_q(const ReducedModel& m) {
  const Eigen::VectorXd f = reference_external_force(m, 0.0);
  return 3.0 * m.K0.ldlt().solve(f);
}

template <class Model>
void run_baseline(benchmark::State& state, Op op, const ReducedModel& m, const Model& model) {
  const int r = m.r;
  const Eigen::VectorXd q = realistic_q(m);
  Eigen::VectorXd f(r);
  Eigen::MatrixXd K(r, r);
  switch (op) {
    case Op::force:
      for (auto _ : state) {
        model.internal_force(q.data(), f.data(), nullptr);
        benchmark::DoNotOptimize(f.data());
        benchmark::ClobberMemory();
      }
      break;
    case Op::stiffness:
      for (auto _ : state) {
        model.stiffness(q.data(), K.data());
        benchmark::DoNotOptimize(K.data());
        benchmark::ClobberMemory();
      }
      break;
    case Op::fused:
      for (auto _ : state) {
        model.internal_force_and_stiffness(q.data(), f.data(), K.data(), nullptr);
        benchmark::DoNotOptimize(f.data());
        benchmark::DoNotOptimize(K.data());
        benchmark::ClobberMemory();
      }
      break;
    case Op::step: {
      stvk::SafeNewmarkStepper<Model> stepper(model);
      for (auto _ : state) {
        if (stepper.step() == stvk::Status::diverged) stepper.reset();
        benchmark::DoNotOptimize(stepper.q());
      }
      break;
    }
  }
}

void register_baselines() {
  const Op ops[] = {Op::force, Op::stiffness, Op::fused, Op::step};
  for (int r : kSizes) {
    for (Op op : ops) {
      benchmark::RegisterBenchmark(
          fmt::format("reference/r{}/{}", r, op_name(op)).c_str(),
          [r, op](benchmark::State& state) {
            Baseline& b = Baseline::get();
            if (r > b.full.r) return state.SkipWithError("the model file is smaller than r");
            const ReducedModel& m = b.at(r);
            run_baseline(state, op, m, ReferenceModel(&m));
            add_counters(state, flops(op, r), reference_bytes(r, op), 8,
                         fmt::format("reference evaluator f64 r={}", r));
          })
          ->Unit(benchmark::kMicrosecond);
    }
  }
  for (int r : kSizes) {
    for (Op op : ops) {
      benchmark::RegisterBenchmark(
          fmt::format("projection/r{}/{}", r, op_name(op)).c_str(),
          [r, op](benchmark::State& state) {
            Baseline& b = Baseline::get();
            if (r > b.full.r) return state.SkipWithError("the model file is smaller than r");
            const ReducedModel& m = b.at(r);
            run_baseline(state, op, m, ProjectedModel(b.problem.fem.get(), &m));
            state.SetLabel(fmt::format("projection U^T R(Uq), U^T K(Uq) U f64 r={}, {} triangles",
                                       r, b.problem.mesh().num_elements()));
          })
          ->Unit(benchmark::kMicrosecond);
    }
  }
}

}  // namespace

const char* op_name(Op op) {
  switch (op) {
    case Op::force:
      return "force";
    case Op::stiffness:
      return "stiffness";
    case Op::fused:
      return "fused";
    case Op::step:
      return "step";
  }
  return "?";
}

void add_generated_counters(benchmark::State& state, const ModelInfo& info, Op op) {
  const double n_bytes = info.form == "table" ? table_bytes(info, op) : unrolled_bytes(info, op);
  const C4Layout& layout = c4_layout_of(info);
  const double m4 =
      layout.name == "symmetric" ? symmetric_m4_flops(info.r, info.scalar_bytes, layout.size) : -1;
  add_counters(state, flops(op, info.r, m4), n_bytes, info.scalar_bytes,
               fmt::format("{} f{} r={}", info.form, 8 * info.scalar_bytes, info.r));
}

}  // namespace stvkc::bench

int main(int argc, char** argv) {
  std::string machine_file = STVKC_MACHINE_JSON;
#ifdef STVKC_BENCH_MODEL_JSON
  stvkc::bench::g_model_file = STVKC_BENCH_MODEL_JSON;
#endif
  // Our own flags out of argv before Google Benchmark sees it.
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    if (!std::strncmp(argv[i], "--machine=", 10))
      machine_file = argv[i] + 10;
    else if (!std::strncmp(argv[i], "--model=", 8))
      stvkc::bench::g_model_file = argv[i] + 8;
    else
      argv[kept++] = argv[i];
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  stvkc::bench::load_machine(machine_file);
  benchmark::AddCustomContext("machine_limits", machine_file);
  {
    std::ifstream in("/proc/loadavg");
    std::string a, b, c;
    in >> a >> b >> c;
    benchmark::AddCustomContext("load_average_at_start", a + " " + b + " " + c);
  }
#ifdef STVKC_HAVE_BENCH_MODELS
  stvkc::bench::register_bench_models();
#endif
  stvkc::bench::register_baselines();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
