// libFuzzer target: the scene reader (TOML text -> Scene). stvkc::Error is the expected outcome of
// bad input; any other exception, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/error.hpp"
#include "scene/scene_toml.hpp"

// Non-ASCII input included: the reader's own check (scene/toml_text_check.hpp) keeps toml++ 3.3's
// undefined behaviour on it out of reach, and this target tests that it does.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    stvkc::parse_scene(text, "fuzz/scene.toml");
  } catch (const stvkc::Error&) {
  }
  return 0;
}
