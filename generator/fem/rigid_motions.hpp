#pragma once
// Whether the constraints leave a part of the mesh a rigid motion, from the geometry: for every
// connected part (elements joined at a vertex), the rigid motions (2 translations and a rotation
// in 2D, 3 and 3 in 3D) restricted to its fixed DOFs must have full rank, so that none of them
// keeps every fixed DOF at zero. The stiffness's own pivots cannot tell this apart from a thin,
// properly clamped bar, whose bending is as soft, relative to its stretching, as round-off.
#include <optional>
#include <vector>

#include "mesh/mesh.hpp"

namespace stvkc {

struct FreeRigidMotion {
  int vertex = 0;          // the part's lowest vertex
  int part_vertices = 0;   // vertices in the part
  int fixed_vertices = 0;  // of them, vertices with a fixed DOF
  int free_motions = 0;    // rigid motions the constraints leave free (1 to 3 in 2D, 1 to 6)
};

// fixed: sorted fixed DOFs (dim * vertex + component). The first part with a free rigid motion.
std::optional<FreeRigidMotion> free_rigid_motion(const Mesh& mesh, const std::vector<int>& fixed);

}  // namespace stvkc
