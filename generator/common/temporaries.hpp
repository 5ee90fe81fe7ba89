#pragma once
// Temporaries that a SIGINT, SIGTERM or SIGHUP must not leave behind. An AtomicFile's temporary
// (up to a whole CSV) is removed by its destructor when a command fails, but a signal ends the
// process without unwinding: the handler, installed on the first registration where the signal
// is not ignored, unlinks every registered path (unlink is async-signal-safe) and re-raises the
// signal with its default action, so the exit status still says which signal it was.
#include <filesystem>

namespace stvkc {

// At most kMaxTemporaries at once; more is an error naming what to do. A VTK series waits for
// its one commit with a temporary a frame, so this bounds the frames of one run.
inline constexpr int kMaxTemporaries = 1 << 16;

// Registers `path` and returns its slot, for unregister_temporary once it is renamed or removed.
int register_temporary(const std::filesystem::path& path);
void unregister_temporary(int slot);

}  // namespace stvkc
