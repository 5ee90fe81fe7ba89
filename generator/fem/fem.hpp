#pragma once
// The full-space model as the stages above the FEM see it, whatever the dimension: energy,
// internal force, tangent stiffness and mass over one sparsity pattern. StvkFem<2> (triangles) and
// StvkFem<3> (tetrahedra) implement it; code that needs the element geometry visits the concrete
// class with visit_fem (fem/stvk_fem.hpp).
#include <Eigen/Sparse>
#include <utility>

#include "fem/dof_map.hpp"
#include "mesh/mesh.hpp"

namespace stvkc {

using SparseMatrix = Eigen::SparseMatrix<double>;

enum class MassKind { Consistent, Lumped };

class Fem {
 public:
  virtual ~Fem() = default;
  Fem(const Fem&) = delete;
  Fem& operator=(const Fem&) = delete;

  int dim() const { return mesh_.dim; }
  const Mesh& mesh() const { return mesh_; }
  const DofMap& dofs() const { return dofs_; }
  int num_free() const { return dofs_.num_free(); }

  // u is over all DOFs.
  virtual double energy(const Eigen::VectorXd& u) const = 0;
  virtual Eigen::VectorXd internal_force(const Eigen::VectorXd& u) const = 0;  // over all DOFs
  // Over the free DOFs: force restricted, and the tangent stiffness in the shared pattern.
  virtual void force_and_stiffness(const Eigen::VectorXd& u, Eigen::VectorXd& f_free,
                                   SparseMatrix& K_free) const = 0;
  SparseMatrix stiffness(const Eigen::VectorXd& u) const {
    Eigen::VectorXd f;
    SparseMatrix K;
    force_and_stiffness(u, f, K);
    return K;
  }
  SparseMatrix rest_stiffness() const { return stiffness(Eigen::VectorXd::Zero(dofs_.num_dofs())); }
  virtual SparseMatrix mass(MassKind kind = MassKind::Consistent) const = 0;  // free DOFs
  // Mass over all DOFs, consistent (for loads, mass norms and reconstruction checks).
  virtual SparseMatrix mass_all_dofs() const = 0;
  // An empty matrix in the shared pattern (all values zero).
  const SparseMatrix& pattern() const { return pattern_; }

 protected:
  Fem(const Mesh& mesh, DofMap dofs) : mesh_(mesh), dofs_(std::move(dofs)) {}
  Mesh mesh_;
  DofMap dofs_;
  SparseMatrix pattern_;
};

}  // namespace stvkc
