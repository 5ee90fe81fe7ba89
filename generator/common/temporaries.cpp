#include "common/temporaries.hpp"

#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstring>
#include <mutex>

#include "common/error.hpp"

namespace stvkc {

namespace {

// Slots the handler reads without a lock: each holds a heap copy of a path or null.
std::array<std::atomic<char*>, kMaxTemporaries> slots{};
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void remove_temporaries_and_reraise(int sig) {
  for (auto& slot : slots)
    if (char* path = slot.load()) ::unlink(path);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void install_handlers() {
  for (const int sig : kSignals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;
    struct sigaction sa {};
    sa.sa_handler = remove_temporaries_and_reraise;
    sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

}  // namespace

int register_temporary(const std::filesystem::path& path) {
  static std::once_flag installed;
  std::call_once(installed, install_handlers);
  static std::atomic<int> next{0};  // where the search for a free slot starts
  const std::string& text = path.native();
  char* copy = new char[text.size() + 1];
  std::memcpy(copy, text.c_str(), text.size() + 1);
  const int start = next.load();
  for (int k = 0; k < kMaxTemporaries; ++k) {
    const int i = (start + k) % kMaxTemporaries;
    char* expected = nullptr;
    if (slots[i].compare_exchange_strong(expected, copy)) {
      next.store((i + 1) % kMaxTemporaries);
      return i;
    }
  }
  delete[] copy;
  fail("{}: more than {} temporary outputs at once; write fewer VTK frames (raise --vtk-every)",
       path.string(), kMaxTemporaries);
}

void unregister_temporary(int slot) {
  if (slot < 0 || slot >= kMaxTemporaries) return;
  delete[] slots[slot].exchange(nullptr);
}

}  // namespace stvkc
