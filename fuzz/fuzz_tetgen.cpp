// libFuzzer target: a .node + .ele pair through read_mesh, which reads the .node header's dimension
// and hands the pair to the TetGen reader (3) or the Triangle reader (2), then check_mesh. An input
// is the .node text, a NUL byte and the .ele text; the readers take paths, so both go to a scratch
// folder on every run. stvkc::Error is the expected outcome.
#include <cstddef>
#include <cstdint>

#include "common/error.hpp"
#include "fuzz_util.hpp"
#include "mesh/mesh_check.hpp"
#include "mesh/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto ele = stvkc::fuzz::write_node_ele(data, size);
  try {
    stvkc::Mesh mesh = stvkc::read_mesh(ele, "fuzz.ele");
    stvkc::check_mesh(mesh);
    stvkc::mesh_size(mesh);
    stvkc::unused_vertices(mesh);
  } catch (const stvkc::Error&) {
  }
  return 0;
}
