// This machine's limits for one core, the yardsticks of bench_runtime's "fraction of limit":
//   - peak FMA rate in double and float: independent FMA chains in stvk::Pack registers, the
//     vectors of the generated table kernels (compiled with the same STVKC_KERNEL_OPTIONS: 512 bits
//     where the machine has AVX-512); 12 accumulators against a latency of 4 cycles and 2 FMA
//     pipes, so the pipes never wait on a result;
//   - read bandwidth from L1, L2, L3 and DRAM: streaming sums over buffers of 16 KB, 256 KB, 4 MB
//     and 256 MB (plus 16 MB in L3, about the size of the largest generated table, r = 60 in
//     double).
// Every figure is the best of several timed runs: on a shared machine the best run is the one
// least disturbed by other work, and a limit is what the core can do, not what it did on average.
// The median is printed and stored as well, to show how much the machine was disturbed.
//
//   ./build/bench/machine_limits [--out FILE] [--quick]
//
// Writes FILE (default build/bench/machine.json, next to the program) as JSON; bench_runtime
// reads it from there unless given --machine=FILE.
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <new>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stvk/pack.hpp"

#if !defined(__AVX2__) || !defined(__FMA__)
#error "machine_limits measures AVX2 + FMA: configure with STVKC_NATIVE=ON on an AVX2 machine"
#endif

#ifndef STVKC_COMPILE_FLAGS
#define STVKC_COMPILE_FLAGS "?"
#endif

namespace {

// The thread's CPU time, not the wall clock: the machine is shared, and time spent descheduled is
// not time the kernel ran (cache and TLB refills after a switch still count, so a best run is
// still a measured run).
double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Keeps a value alive without a store the compiler could drop.
template <class T>
void keep(const T& v) {
  asm volatile("" : : "x"(v));
}

struct Rate {
  double best = 0, median = 0;  // per second, of whatever the kernel counts
};

// Runs kernel(iterations) until one run takes at least min_seconds, then `runs` timed runs.
template <class Kernel>
Rate measure(Kernel&& kernel, double units_per_iteration, int runs, double min_seconds) {
  long iterations = 1;
  for (;;) {
    const double t0 = thread_seconds();
    kernel(iterations);
    const double s = thread_seconds() - t0;
    if (s >= min_seconds) break;
    iterations = s > 1e-4 ? static_cast<long>(iterations * 1.2 * min_seconds / s) : iterations * 10;
  }
  std::vector<double> rates;
  for (int i = 0; i < runs; ++i) {
    const double t0 = thread_seconds();
    kernel(iterations);
    rates.push_back(units_per_iteration * static_cast<double>(iterations) /
                    (thread_seconds() - t0));
  }
  std::sort(rates.begin(), rates.end());
  return {rates.back(), rates[rates.size() / 2]};
}

// --- FMA peak ------------------------------------------------------------------------------------
// acc = acc · a + b converges to b / (1 − a) = 0.1: no overflow, no denormals, and no chain can be
// folded by the compiler (a and b come from memory it cannot see through).
constexpr int kChains = 12;

template <class Scalar>
__attribute__((noinline)) Scalar fma_chains(long iterations, Scalar a, Scalar b) {
  using Pack = stvk::Pack<Scalar>;
  Pack acc[kChains];
  for (int k = 0; k < kChains; ++k) acc[k] = Pack{} + Scalar(0.01) * static_cast<Scalar>(k);
  for (long it = 0; it < iterations; ++it) {
    for (int k = 0; k < kChains; ++k) acc[k] = acc[k] * a + b;
  }
  Pack s = acc[0];
  for (int k = 1; k < kChains; ++k) s += acc[k];
  return stvk::lane_sum<Scalar>(s);
}

// --- read bandwidth -----------------------------------------------------------------------------
// A sum of the buffer into 8 independent Pack accumulators (8 Packs an iteration): two loads and
// two vector adds a cycle is the load limit here. (The alternatives tried, FMAs instead of adds
// and more accumulators, were no faster: docs/performance.md.)
__attribute__((noinline)) double sum_buffer(const double* x, std::size_t n, long passes) {
  using Pack = stvk::Pack<double>;
  constexpr int kLanes = stvk::kPackSize<double>;
  Pack acc[8] = {};
  for (long pass = 0; pass < passes; ++pass) {
    for (std::size_t i = 0; i < n; i += 8 * kLanes) {
      for (int k = 0; k < 8; ++k) {
        Pack c;
        std::memcpy(&c, x + i + kLanes * k, sizeof c);
        acc[k] += c;
      }
    }
    keep(acc[0]);  // one pass is not folded into the next
  }
  Pack s = {};
  for (auto& a : acc) s += a;
  return stvk::lane_sum<double>(s);
}

struct Level {
  const char* name;
  std::size_t bytes;
};

std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown";
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

long cache_size(int name) {
  const long v = sysconf(name);
  return v > 0 ? v : 0;
}

}  // namespace

int main(int argc, char** argv) {
#ifdef STVKC_MACHINE_JSON
  std::string out = STVKC_MACHINE_JSON;
#else
  std::string out = "machine.json";
#endif
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) {
      out = argv[++i];
    } else if (!std::strcmp(argv[i], "--quick")) {
      quick = true;
    } else {
      std::fprintf(stderr, "usage: %s [--out FILE] [--quick]\n", argv[0]);
      return 2;
    }
  }
  // Short runs, many of them: a run of 20 ms is less likely to share its core than a long one.
  const int runs = quick ? 5 : 25;
  const double min_seconds = 0.02;
  const std::string load_before = load_average();

  // 2 flops per FMA lane, kChains FMAs per iteration.
  volatile double a_pd = 0.9999999, b_pd = 1e-8;
  volatile float a_ps = 0.9999f, b_ps = 1e-5f;
  const Rate fma_d = measure([&](long n) { keep(fma_chains<double>(n, a_pd, b_pd)); },
                             2.0 * stvk::kPackSize<double> * kChains, runs, min_seconds);
  const Rate fma_f = measure([&](long n) { keep(fma_chains<float>(n, a_ps, b_ps)); },
                             2.0 * stvk::kPackSize<float> * kChains, runs, min_seconds);

  const Level levels[] = {{"L1", 16u << 10},
                          {"L2", 256u << 10},
                          {"L3", 4u << 20},
                          {"L3", 16u << 20},
                          {"DRAM", 256u << 20}};
  nlohmann::ordered_json bw = nlohmann::ordered_json::array();
  std::printf("machine limits, one core (%s); load average before: %s\n", cpu_name().c_str(),
              load_before.c_str());
  std::printf("compiled with: %s\nvectors: %d bits (stvk::Pack, as in the table kernels)\n\n",
              STVKC_COMPILE_FLAGS, 8 * stvk::kPackBytes);
  std::printf("| limit | buffer | best | median |\n| --- | ---: | ---: | ---: |\n");
  std::printf("| FMA peak, double | registers | %.1f GFLOP/s | %.1f GFLOP/s |\n", fma_d.best * 1e-9,
              fma_d.median * 1e-9);
  std::printf("| FMA peak, float | registers | %.1f GFLOP/s | %.1f GFLOP/s |\n", fma_f.best * 1e-9,
              fma_f.median * 1e-9);
  for (const Level& level : levels) {
    const std::size_t n = level.bytes / sizeof(double);
    std::unique_ptr<double, decltype(&std::free)> buffer(
        static_cast<double*>(std::aligned_alloc(64, level.bytes)), &std::free);
    for (std::size_t i = 0; i < n; ++i) buffer.get()[i] = 1.0 / static_cast<double>(i + 1);
    const double* x = buffer.get();
    const Rate r = measure([&](long passes) { keep(sum_buffer(x, n, passes)); },
                           static_cast<double>(level.bytes), runs, min_seconds);
    std::printf("| read bandwidth, %s | %zu KB | %.1f GB/s | %.1f GB/s |\n", level.name,
                level.bytes >> 10, r.best * 1e-9, r.median * 1e-9);
    bw.push_back({{"level", level.name},
                  {"buffer_bytes", level.bytes},
                  {"best_gbs", r.best * 1e-9},
                  {"median_gbs", r.median * 1e-9}});
  }
  const std::string load_after = load_average();
  std::printf("\nload average after: %s\n", load_after.c_str());

  nlohmann::ordered_json j;
  j["cpu"] = cpu_name();
  j["compile_flags"] = STVKC_COMPILE_FLAGS;
  j["vector_bits"] = 8 * stvk::kPackBytes;
  j["runs"] = runs;
  j["load_average"] = {{"before", load_before}, {"after", load_after}};
  // As the OS reports them. Inside a VM the L3 may be the whole socket's; a core reads at L3 speed
  // only from its own CCX's share (bench_runtime caps it, see there).
  j["cache_bytes"] = {{"L1", cache_size(_SC_LEVEL1_DCACHE_SIZE)},
                      {"L2", cache_size(_SC_LEVEL2_CACHE_SIZE)},
                      {"L3", cache_size(_SC_LEVEL3_CACHE_SIZE)}};
  j["fma_peak_gflops"] = {
      {"double", {{"best", fma_d.best * 1e-9}, {"median", fma_d.median * 1e-9}}},
      {"float", {{"best", fma_f.best * 1e-9}, {"median", fma_f.median * 1e-9}}}};
  j["read_bandwidth"] = bw;
  std::ofstream file(out);
  if (!file) {
    std::fprintf(stderr, "machine_limits: cannot write %s; pass --out to a writable path\n",
                 out.c_str());
    return 1;
  }
  file << j.dump(2) << "\n";
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
