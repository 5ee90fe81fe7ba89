#pragma once
// Upper limits on the work one command may start, so that a typo (--size 300, a huge mesh) is a
// message naming the limit instead of hours of computing or an allocation that fails after
// minutes. docs/limits.md lists them with the settings that raise them. The limits of the scene's
// and the model's settings (integrator.steps, newton_iterations, max_substeps, ...) are their
// ranges in schema/settings.toml.
#include <cstdint>
#include <string>

namespace stvkc {

// Nesting of Vega *INCLUDE files: a real mesh includes a file or two; deeper is a mistake (a file
// that includes itself under another name ends here too, after the cycle check).
inline constexpr int kMaxIncludeDepth = 16;

// The estimated memory of a precompute (C4, C3 and the blocks they are made from), and the
// estimated size of a trajectory CSV, above which a command refuses to start.
inline constexpr std::uintmax_t kMaxPrecomputeBytes = std::uintmax_t{4} << 30;
inline constexpr std::uintmax_t kMaxOutputBytes = std::uintmax_t{16} << 30;
inline constexpr const char* kMaxMemorySetting = "STVKC_MAX_MEMORY_BYTES";
inline constexpr const char* kMaxOutputSetting = "STVKC_MAX_OUTPUT_BYTES";

// `default_limit`, or the positive integer in the environment variable `setting` when it is set.
std::uintmax_t limit_from_environment(const char* setting, std::uintmax_t default_limit);

// "8.2 GB": a byte count for messages.
std::string human_bytes(double bytes);

}  // namespace stvkc
