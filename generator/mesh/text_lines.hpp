#pragma once
// The line-oriented mesh text files (Triangle and TetGen's .node/.ele, Vega's .veg and .bou):
// each data line split into tokens, '#' comments and blank lines dropped, with checked number
// parsing whose errors name the file and the line. The file is read through read_mesh_text, so
// every one of these readers is bounded like the others.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace stvkc {

// One line that holds data: its 1-based number in the file and its tokens.
struct TextLine {
  int number;
  std::vector<std::string_view> tokens;
};

// The data lines of `text`. Tokens are separated by whitespace and, when `commas`, by commas too
// (Vega writes "ENU, 1000, 1e6, 0.45" and "1, 2, 3,").
std::vector<TextLine> data_lines(std::string_view text, bool commas);

class TextLines {
 public:
  TextLines(const std::filesystem::path& path, std::string name, bool commas = false);
  // The same from a text already read (a file with its own messages for being missing).
  TextLines(std::string text, std::string name, bool commas);
  // The tokens point into the text, which a move of a short string would not carry along.
  TextLines(const TextLines&) = delete;
  TextLines& operator=(const TextLines&) = delete;

  const std::string& name() const { return name_; }
  const std::vector<TextLine>& lines() const { return lines_; }
  size_t bytes() const { return text_.size(); }
  // The text buffer's real size, spare capacity included: what a budget of memory counts.
  size_t buffer_bytes() const { return text_.capacity(); }

  [[noreturn]] void error(int line, const std::string& message) const;

  long long integer(const TextLine& line, size_t k, std::string_view what) const;
  // A non-negative integer that fits an int.
  int count(const TextLine& line, size_t k, std::string_view what) const;
  double number(const TextLine& line, size_t k, std::string_view what) const;

  // The first line's k-th field, or a default when the line is shorter (as Triangle allows).
  int header_field(size_t k, int fallback, std::string_view what) const;

  // The data lines after the header must be exactly `expected` records of `fields` tokens.
  void check_records(int expected, size_t fields, std::string_view records,
                     std::string_view layout) const;

 private:
  std::string name_;
  std::string text_;
  std::vector<TextLine> lines_;
};

}  // namespace stvkc
