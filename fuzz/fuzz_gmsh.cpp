// libFuzzer target: the gmsh reader (.msh text -> Mesh, 2D or 3D), then check_mesh and the
// derived quantities the FEM uses, as make_problem runs them. stvkc::Error is the expected outcome.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/error.hpp"
#include "mesh/mesh_check.hpp"
#include "mesh/mesh_gmsh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    stvkc::Mesh mesh =
        stvkc::parse_gmsh(std::string(reinterpret_cast<const char*>(data), size), "fuzz.msh");
    stvkc::check_mesh(mesh);
    stvkc::mesh_size(mesh);
    stvkc::unused_vertices(mesh);
    if (mesh.dim == 2) stvkc::boundary_edges(mesh);
  } catch (const stvkc::Error&) {
  }
  return 0;
}
