// libFuzzer target: the Triangle reader (.node + .ele -> Mesh), then check_mesh. An input is the
// .node text, a NUL byte and the .ele text; the reader takes paths, so both go to a scratch folder
// on every run. stvkc::Error is the expected outcome.
#include <cstddef>
#include <cstdint>

#include "common/error.hpp"
#include "fuzz_util.hpp"
#include "mesh/mesh_check.hpp"
#include "mesh/mesh_triangle.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto ele = stvkc::fuzz::write_node_ele(data, size);
  try {
    stvkc::Mesh mesh = stvkc::read_triangle(ele, "fuzz.ele");
    stvkc::check_mesh(mesh);
    stvkc::boundary_edges(mesh);
  } catch (const stvkc::Error&) {
  }
  return 0;
}
