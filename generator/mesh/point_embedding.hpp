#pragma once
// Points embedded in a tetrahedral mesh: for each point the tetrahedron that contains it (or,
// for a point just outside the volume, the nearest one) and its barycentric weights there, so
// that a point moves as u(p) = Σ_a w_a u(vertex a). What [render] drives a surface with.
#include <Eigen/Core>

#include "mesh/mesh.hpp"

namespace stvkc {

struct PointEmbedding {
  Eigen::VectorXi element;   // per point: the tetrahedron it is in, or the nearest one
  Eigen::Matrix4Xd weights;  // per point: barycentric weights, ≥ 0, summing to 1
  Eigen::VectorXd distance;  // per point: 0 inside, else the distance to the nearest tetrahedron
};

// A uniform grid over the tetrahedra's bounding boxes (about one tetrahedron a cell) finds the
// candidates, so the cost is O(points + tetrahedra) for points inside or near the mesh, not
// their product. A point outside gets the weights of its closest point on the nearest
// tetrahedron. A weight within 1e-12 of 1 becomes exactly 1 (the others 0), so a point on a mesh
// vertex moves exactly with it.
PointEmbedding embed_points(const Mesh& tets, const Eigen::Matrix3Xd& points);

}  // namespace stvkc
