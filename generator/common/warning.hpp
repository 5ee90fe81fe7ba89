#pragma once
// A warning: legal input that is surely not what was meant (a load on fixed vertices only, a
// report size given twice). One line on stderr, "stvkc: warning: <file>: ...", and the command
// goes on with exit 0; docs/limits.md lists them.
#include <fmt/format.h>

#include <cstdio>
#include <utility>

namespace stvkc {

template <typename... Args>
void warn(fmt::format_string<Args...> format, Args&&... args) {
  fmt::print(stderr, "stvkc: warning: {}\n", fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace stvkc
