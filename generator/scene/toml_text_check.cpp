#include "scene/toml_text_check.hpp"

#include <cstdint>
#include <utility>

#include "common/error.hpp"

namespace stvkc {
namespace {

// The code point that starts at s[i] (UTF-8; a malformed sequence is left to toml++, which
// reports it) and its length in bytes.
char32_t code_point_at(std::string_view s, size_t i, size_t& length) {
  const auto b = static_cast<unsigned char>(s[i]);
  length = b < 0xE0 ? 2 : b < 0xF0 ? 3 : 4;
  char32_t c = b & (b < 0xE0 ? 0x1F : b < 0xF0 ? 0x0F : 0x07);
  for (size_t k = 1; k < length && i + k < s.size(); ++k)
    c = (c << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
  return c;
}

// Whether toml++ 3.3.0's is_non_ascii_horizontal_whitespace reaches its TOML_UNREACHABLE for c:
// the code points of its lookup's three unhandled blocks (U+00A1..U+0499, U+2BAE..U+2FA7 but
// U+3000 is handled, and U+F950..U+FEFE), which include Latin-1, Greek and Cyrillic letters.
bool toml_3_3_mishandles(char32_t c) {
  if (c < 0xA0 || c > 0xFEFF) return false;
  const auto block = (static_cast<std::uint64_t>(c) - 0xA0) / 0x3FA;
  if ((std::uint64_t{1} << block) & 0x7FFFFFFFFFFFF75Eull) return false;
  if (c == 0xA0 || c == 0x3000 || c == 0xFEFF) return false;
  return block != 5 && block != 7;
}

class Scanner {
 public:
  Scanner(std::string_view text, const std::string& file) : s_(text), out_(text), file_(file) {}

  std::string run() {
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == '#') {
        comment();
      } else if (starts_with("\"\"\"")) {
        advance(3);
        multi_line_basic();
      } else if (starts_with("'''")) {
        advance(3);
        until("'''", false);
      } else if (c == '"') {
        advance(1);
        until("\"", true);
      } else if (c == '\'') {
        advance(1);
        until("'", false);
      } else if (static_cast<unsigned char>(c) >= 0x80) {
        refuse("outside a string or a comment (TOML keys, values and syntax are ASCII there)");
      } else {
        advance(1);
      }
    }
    return std::move(out_);
  }

 private:
  bool mishandled_at(size_t i, size_t& length) const {
    return static_cast<unsigned char>(s_[i]) >= 0xC0 &&
           toml_3_3_mishandles(code_point_at(s_, i, length));
  }

  bool starts_with(std::string_view t) const { return s_.substr(i_, t.size()) == t; }

  void advance(size_t n) {
    for (size_t k = 0; k < n && i_ < s_.size(); ++k, ++i_) {
      if (s_[i_] == '\n') {
        ++line_;
        line_start_ = i_ + 1;
      }
    }
  }

  // A comment's characters are dropped by the parser anyway: the mishandled ones become '?'.
  void comment() {
    while (i_ < s_.size() && s_[i_] != '\n') {
      size_t length = 1;
      if (mishandled_at(i_, length))
        for (size_t k = 0; k < length && i_ + k < s_.size(); ++k) out_[i_ + k] = '?';
      i_ += length;
    }
  }

  // One character of a string: refused when toml++ 3.3 mishandles it.
  void string_character() {
    size_t length = 1;
    if (mishandled_at(i_, length))
      refuse(
          "in a string: this build's TOML library (toml++ 3.3) cannot read it safely; use ASCII "
          "there (comments may hold any character)");
    advance(1);
  }

  // To the closing delimiter (or the end of the line for a single-line string: toml++ reports an
  // unterminated one itself).
  void until(std::string_view close, bool escapes) {
    const bool single_line = close.size() == 1;
    while (i_ < s_.size()) {
      if (single_line && s_[i_] == '\n') return;
      if (escapes && s_[i_] == '\\') {
        advance(2);
        continue;
      }
      if (starts_with(close)) {
        advance(close.size());
        return;
      }
      string_character();
    }
  }

  void multi_line_basic() {
    while (i_ < s_.size()) {
      if (starts_with("\"\"\"")) {
        advance(3);
        while (i_ < s_.size() && s_[i_] == '"') advance(1);  // up to two quotes belong inside
        return;
      }
      if (s_[i_] == '\\') {
        advance(1);
        if (i_ < s_.size()) string_character();
        continue;
      }
      string_character();
    }
  }

  [[noreturn]] void refuse(const char* where) const {
    size_t length = 1;
    const char32_t c = code_point_at(s_, i_, length);
    fail("{}:{}:{}: the character U+{:04X} '{}' is {}; see docs/scene_format.md", file_, line_,
         i_ - line_start_ + 1, static_cast<std::uint32_t>(c), s_.substr(i_, length), where);
  }

  std::string_view s_;
  std::string out_;
  const std::string& file_;
  size_t i_ = 0, line_ = 1, line_start_ = 0;
};

}  // namespace

std::string toml_text_for_parser(std::string_view text, const std::string& file) {
  return Scanner(text, file).run();
}

}  // namespace stvkc
