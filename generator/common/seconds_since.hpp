#pragma once
// Wall-clock seconds since a time point: the precompute's phase times in its log.
#include <chrono>

namespace stvkc {

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace stvkc
