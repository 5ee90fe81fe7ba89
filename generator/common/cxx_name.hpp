#pragma once
// The rule a model's name must follow, shared by the scene reader, the C++ model-file reader and
// (through cxx_keywords.inc and cxx_taken_names.inc) the renderer's model-file reader, so that a
// name one of them takes is never refused by another. The name becomes stvk::models::<name> and
// the generated file names. The macro list is the compiler's, made at build time into the build
// tree, so only the C++ side has it: the renderer runs `stvkc layout` on every model it renders,
// which reads the model (and a --name) through this check.
#include <algorithm>
#include <cstddef>
#include <iterator>
#include <string_view>

namespace stvkc {

// Longer names make file names and symbols no one types; docs/limits.md lists it.
inline constexpr std::size_t kMaxNameLength = 64;

enum class NameProblem {
  None,
  NotIdentifier,  // empty, or not letters, digits and _ starting with a letter or _
  Keyword,        // a word of cxx_keywords.inc
  Reserved,       // contains __ or starts with _ and a capital (reserved to the implementation)
  Taken,          // a word of cxx_taken_names.inc (std, Eigen, errno, assert, ...)
  Macro,          // a macro of the standard headers, Eigen or the runtime (cxx_macro_names.inc)
  TooLong,        // more than kMaxNameLength characters
};

inline NameProblem check_cxx_name(std::string_view s) {
  static constexpr std::string_view kKeywords[] = {
#include "common/cxx_keywords.inc"
  };
  static constexpr std::string_view kTaken[] = {
#include "common/cxx_taken_names.inc"
  };
  // Written at build time by the compiler's -dM -E (generator/common/list_macro_names.py).
  static constexpr std::string_view kMacros[] = {
#include "common/cxx_macro_names.inc"
  };
  const auto alpha = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (s.empty() || !alpha(s.front()) ||
      !std::all_of(s.begin(), s.end(), [&](char c) { return alpha(c) || digit(c); }))
    return NameProblem::NotIdentifier;
  if (s.size() > kMaxNameLength) return NameProblem::TooLong;
  if (std::find(std::begin(kKeywords), std::end(kKeywords), s) != std::end(kKeywords))
    return NameProblem::Keyword;
  if (s.find("__") != std::string_view::npos ||
      (s.size() >= 2 && s[0] == '_' && s[1] >= 'A' && s[1] <= 'Z'))
    return NameProblem::Reserved;
  if (std::find(std::begin(kTaken), std::end(kTaken), s) != std::end(kTaken))
    return NameProblem::Taken;
  if (std::find(std::begin(kMacros), std::end(kMacros), s) != std::end(kMacros))
    return NameProblem::Macro;
  return NameProblem::None;
}

// What is wrong, for "name 'x' <what>; rename the scene" (empty for NameProblem::None).
inline const char* name_problem_text(NameProblem p) {
  switch (p) {
    case NameProblem::None:
      return "";
    case NameProblem::NotIdentifier:
      return "is not a C++ identifier (letters, digits and _, not starting with a digit)";
    case NameProblem::Keyword:
      return "is a C++ keyword";
    case NameProblem::Reserved:
      return "is reserved in C++ (contains __ or starts with _ and a capital)";
    case NameProblem::Taken:
      return "is already used by the generated code or the standard headers (a namespace or a "
             "macro such as std, Eigen, errno, assert)";
    case NameProblem::Macro:
      return "is a macro of the standard C or C++ headers, Eigen or the stvk runtime (such as "
             "LONG_MAX, ENOENT, M_E, EIGEN_PI), so the generated code would not compile";
    case NameProblem::TooLong:
      return "is longer than 64 characters";
  }
  return "";
}

}  // namespace stvkc
