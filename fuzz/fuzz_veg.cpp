// libFuzzer target: the Vega reader (.veg -> Mesh with materials and sets), then check_mesh. An
// input is the .veg text, a NUL byte and the text of inc.veg, which the first may *INCLUDE (so may
// inc.veg itself, which reaches the cycle check). The reader takes paths, so both go to a scratch
// folder on every run. stvkc::Error is the expected outcome; warnings go to stderr.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/error.hpp"
#include "fuzz_util.hpp"
#include "mesh/mesh_check.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/mesh_veg.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto [veg, included] =
      stvkc::fuzz::split_at_nul(std::string_view(reinterpret_cast<const char*>(data), size));
  const auto& scratch = stvkc::fuzz::scratch();
  const auto file = scratch.write("fuzz.veg", veg);
  scratch.write("inc.veg", included);
  stvkc::mesh_sha256(file);
  try {
    stvkc::Mesh mesh = stvkc::read_veg(file, "fuzz.veg");
    stvkc::check_mesh(mesh);
    stvkc::mesh_size(mesh);
    stvkc::unused_vertices(mesh);
  } catch (const stvkc::Error&) {
  }
  return 0;
}
