#pragma once
// The checks of a scene that need its mesh's dimension, which the parser does not read: vectors
// with as many components as the mesh has axes, and the 2D-only material keys absent in 3D.
// (Box bounds on an axis the mesh lacks are refused by select_vertices.)
#include "mesh/mesh.hpp"
#include "scene/scene.hpp"

namespace stvkc {

// Throws Error naming the scene file and line of the first key that does not fit mesh.dim.
void check_scene_dimension(const Scene& scene, const Mesh& mesh);

}  // namespace stvkc
