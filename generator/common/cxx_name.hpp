#pragma once
// The rule a model's name must follow, shared by the scene reader, the C++ model-file reader and
// (through cxx_keywords.inc) the renderer's model-file reader, so that a name one of them takes
// is never refused by another. The name becomes stvk::models::<name> and the generated file names.
#include <algorithm>
#include <iterator>
#include <string_view>

namespace stvkc {

enum class NameProblem {
  None,
  NotIdentifier,  // empty, or not letters, digits and _ starting with a letter or _
  Keyword,        // a word of cxx_keywords.inc
  Reserved,       // contains __ or starts with _ and a capital (reserved to the implementation)
};

inline NameProblem check_cxx_name(std::string_view s) {
  static constexpr std::string_view kKeywords[] = {
#include "common/cxx_keywords.inc"
  };
  const auto alpha = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (s.empty() || !alpha(s.front()) ||
      !std::all_of(s.begin(), s.end(), [&](char c) { return alpha(c) || digit(c); }))
    return NameProblem::NotIdentifier;
  if (std::find(std::begin(kKeywords), std::end(kKeywords), s) != std::end(kKeywords))
    return NameProblem::Keyword;
  if (s.find("__") != std::string_view::npos ||
      (s.size() >= 2 && s[0] == '_' && s[1] >= 'A' && s[1] <= 'Z'))
    return NameProblem::Reserved;
  return NameProblem::None;
}

}  // namespace stvkc
