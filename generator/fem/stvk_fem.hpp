#pragma once
// The full-space StVK model of a triangle (Dim = 2) or tetrahedron (Dim = 3) mesh, each element
// with its own material: the sparse matrices over the free DOFs share one sparsity pattern so that
// Newmark's system matrix a·M + b·K is a loop over the value arrays.
#include <vector>

#include "fem/fem.hpp"
#include "fem/material.hpp"
#include "fem/stvk_element.hpp"

namespace stvkc {

template <int Dim>
class StvkFem final : public Fem {
 public:
  using Shape = ElementShape<Dim>;

  // fixed_dofs: sorted unique constrained DOFs. DOFs of vertices no element uses are fixed too
  // (they carry no stiffness and no mass). Element e has materials[element_material[e]];
  // element_material may be empty when there is one material.
  StvkFem(const Mesh& mesh, std::vector<Material> materials, std::vector<int> element_material,
          const std::vector<int>& fixed_dofs);
  StvkFem(const Mesh& mesh, const Material& material, const std::vector<int>& fixed_dofs)
      : StvkFem(mesh, std::vector<Material>{material}, {}, fixed_dofs) {}

  int num_materials() const { return static_cast<int>(materials_.size()); }
  const Material& material_of(int m) const { return materials_[m]; }
  const Lame& lame_of(int m) const { return lames_[m]; }
  int material_index(int e) const { return element_material_[e]; }
  const Material& material(int e) const { return materials_[element_material_[e]]; }
  const Lame& lame(int e) const { return lames_[element_material_[e]]; }
  const std::vector<ElementGeometry<Dim>>& geometry() const { return geometry_; }

  typename Shape::DofVector element_dofs(const Eigen::VectorXd& u, int e) const;
  double energy(const Eigen::VectorXd& u) const override;
  Eigen::VectorXd internal_force(const Eigen::VectorXd& u) const override;
  void force_and_stiffness(const Eigen::VectorXd& u, Eigen::VectorXd& f_free,
                           SparseMatrix& K_free) const override;
  SparseMatrix mass(MassKind kind = MassKind::Consistent) const override;
  SparseMatrix mass_all_dofs() const override;

 private:
  std::vector<Material> materials_;
  std::vector<Lame> lames_;
  std::vector<int> element_material_;  // one per element
  std::vector<ElementGeometry<Dim>> geometry_;
  // For element e and local (i, j): position in pattern_'s value array, -1 if a DOF is fixed.
  std::vector<int> scatter_;
};

extern template class StvkFem<2>;
extern template class StvkFem<3>;

// Calls f with fem as the StvkFem of its dimension; f must return one type for both.
template <typename F>
decltype(auto) visit_fem(const Fem& fem, F&& f) {
  if (fem.dim() == 3) return f(static_cast<const StvkFem<3>&>(fem));
  return f(static_cast<const StvkFem<2>&>(fem));
}

}  // namespace stvkc
