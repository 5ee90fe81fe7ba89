#include "mesh/text_lines.hpp"

#include <fmt/format.h>

#include <cctype>
#include <charconv>

#include "common/error.hpp"
#include "mesh/mesh_io.hpp"

namespace stvkc {

std::vector<TextLine> data_lines(std::string_view text, bool commas) {
  const auto separator = [commas](char c) {
    return std::isspace(static_cast<unsigned char>(c)) || (commas && c == ',');
  };
  std::vector<TextLine> lines;
  int number = 0;
  for (size_t begin = 0; begin < text.size();) {
    size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    ++number;
    std::string_view line = text.substr(begin, end - begin);
    line = line.substr(0, line.find('#'));
    TextLine data{number, {}};
    for (size_t i = 0; i < line.size();) {
      while (i < line.size() && separator(line[i])) ++i;
      const size_t start = i;
      while (i < line.size() && !separator(line[i])) ++i;
      if (i > start) data.tokens.push_back(line.substr(start, i - start));
    }
    if (!data.tokens.empty()) lines.push_back(std::move(data));
    begin = end + 1;
  }
  return lines;
}

TextLines::TextLines(const std::filesystem::path& path, std::string name, bool commas)
    : TextLines(read_mesh_text(path, name), name, commas) {}

TextLines::TextLines(std::string text, std::string name, bool commas)
    : name_(std::move(name)), text_(std::move(text)), lines_(data_lines(text_, commas)) {}

void TextLines::error(int line, const std::string& message) const {
  fail("{}:{}: {}", name_, line, message);
}

long long TextLines::integer(const TextLine& line, size_t k, std::string_view what) const {
  const std::string_view token = line.tokens[k];
  long long value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size())
    error(line.number, fmt::format("expected {} (an integer), found '{}'", what, token));
  return value;
}

int TextLines::count(const TextLine& line, size_t k, std::string_view what) const {
  const long long value = integer(line, k, what);
  if (value < 0 || value > 2'000'000'000)
    error(line.number, fmt::format("{} is {}, which is not a valid count", what, value));
  return static_cast<int>(value);
}

double TextLines::number(const TextLine& line, size_t k, std::string_view what) const {
  std::string_view token = line.tokens[k];
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  double value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size())
    error(line.number, fmt::format("expected {} (a number), found '{}'", what, line.tokens[k]));
  return value;
}

int TextLines::header_field(size_t k, int fallback, std::string_view what) const {
  return k < lines_[0].tokens.size() ? count(lines_[0], k, what) : fallback;
}

void TextLines::check_records(int expected, size_t fields, std::string_view records,
                              std::string_view layout) const {
  const int have = static_cast<int>(lines_.size()) - 1;
  if (have < expected)
    error(lines_.back().number,
          fmt::format("the file ends after {} of the {} {} its header (line {}) announces; the "
                      "file is truncated or the count is wrong",
                      have, expected, records, lines_[0].number));
  if (have > expected)
    error(lines_[expected + 1].number,
          fmt::format("more {} than the {} the header (line {}) announces; fix the count", records,
                      expected, lines_[0].number));
  for (int i = 1; i <= expected; ++i)
    if (lines_[i].tokens.size() != fields)
      error(lines_[i].number,
            fmt::format("expected {} fields ({}) as the header (line {}) says, found {}; fix "
                        "the line or the header",
                        fields, layout, lines_[0].number, lines_[i].tokens.size()));
}

}  // namespace stvkc
