#pragma once
// The scene's [render] surface, embedded in its tetrahedra: each render vertex follows the
// tetrahedron it lies in (docs/runtime_and_codegen.md, "Render meshes").
#include "mesh/mesh.hpp"
#include "mesh/mesh_obj.hpp"
#include "mesh/point_embedding.hpp"
#include "scene/scene.hpp"

namespace stvkc {

struct RenderMesh {
  SurfaceMesh surface;
  PointEmbedding embedding;
};

// Reads the OBJ of scene.render_file and embeds its vertices in `tets`. A vertex outside the
// volume mesh gets a warning naming its index and distance (one summary line when more than a
// few are outside).
RenderMesh embed_render_mesh(const Scene& scene, const Mesh& tets);

// The render basis U_render = W U: row 3v + c is Σ_a w_a(v) row (3 tet_a(v) + c) of U (all DOFs
// × r, vertex-major), n_render · 3 × r.
Eigen::MatrixXd render_basis(const RenderMesh& render, const Mesh& tets, const Eigen::MatrixXd& U);

}  // namespace stvkc
