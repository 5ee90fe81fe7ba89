// libFuzzer target: the Vega fixed-vertex reader (.bou -> sorted zero-based vertices). An input
// is two bytes of the mesh's vertex count (little-endian, so 0 to 65535 vertices) and the .bou
// text, which goes to a scratch file on every run. stvkc::Error is the expected outcome; a result
// outside the mesh is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "common/error.hpp"
#include "fuzz_util.hpp"
#include "mesh/mesh_bou.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const int num_vertices = data[0] | (data[1] << 8);
  const auto& scratch = stvkc::fuzz::scratch();
  const auto file = scratch.write(
      "fuzz.bou", std::string_view(reinterpret_cast<const char*>(data) + 2, size - 2));
  try {
    const auto vertices = stvkc::read_bou(file, "fuzz.bou", num_vertices);
    for (size_t k = 0; k < vertices.size(); ++k)
      if (vertices[k] < 0 || vertices[k] >= num_vertices ||
          (k > 0 && vertices[k] <= vertices[k - 1]))
        std::abort();
  } catch (const stvkc::Error&) {
  }
  return 0;
}
