#pragma once
// A check of a scene's text before toml++ parses it. TOML allows non-ASCII characters only in
// strings and comments; toml++ 3.3.0 (Debian 12's) classifies some of them elsewhere with a lookup
// that ends in __builtin_unreachable (upstream issues marzer/tomlplusplus#190 and #295, fixed in
// 3.4), which is undefined behaviour — a crash under clang. So such a character gets this file's
// own error with line and column (or, in a comment, is replaced), and toml++ never sees it.
#include <string>
#include <string_view>

namespace stvkc {

// The text to hand to toml++: `text` with the characters toml++ 3.3 mishandles replaced by '?' in
// comments. Throws stvkc::Error "<file>:<line>:<column>: ..." for a non-ASCII character outside a
// string or a comment (TOML has none there) and for a mishandled one in a string.
std::string toml_text_for_parser(std::string_view text, const std::string& file);

}  // namespace stvkc
