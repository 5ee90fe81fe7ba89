#include "fem/stvk_fem.hpp"

#include <algorithm>
#include <utility>

#include "common/error.hpp"
#include "mesh/mesh_check.hpp"

namespace stvkc {

namespace {

template <int Dim>
std::vector<int> with_unused_vertices_fixed(const Mesh& mesh, std::vector<int> fixed) {
  for (int v : unused_vertices(mesh))
    for (int c = 0; c < Dim; ++c) fixed.push_back(Dim * v + c);
  std::sort(fixed.begin(), fixed.end());
  fixed.erase(std::unique(fixed.begin(), fixed.end()), fixed.end());
  return fixed;
}

}  // namespace

template <int Dim>
StvkFem<Dim>::StvkFem(const Mesh& mesh, std::vector<Material> materials,
                      std::vector<int> element_material, const std::vector<int>& fixed_dofs)
    : Fem(mesh, DofMap(mesh.num_dofs(), with_unused_vertices_fixed<Dim>(mesh, fixed_dofs))),
      materials_(std::move(materials)),
      element_material_(std::move(element_material)) {
  if (mesh.dim != Dim) fail("internal: a {}D mesh given to the {}D FEM", mesh.dim, Dim);
  const int ne = mesh.num_elements();
  if (materials_.empty()) fail("internal: the FEM needs at least one material");
  if (element_material_.empty()) element_material_.assign(ne, 0);
  if (static_cast<int>(element_material_.size()) != ne)
    fail("internal: {} material indices for {} elements", element_material_.size(), ne);
  for (int m : element_material_)
    if (m < 0 || m >= num_materials()) fail("internal: material index {} out of range", m);
  for (const Material& m : materials_) lames_.push_back(lame_parameters(m, Dim));
  geometry_.reserve(ne);
  for (int e = 0; e < ne; ++e) {
    typename Shape::Positions X;
    for (int a = 0; a < Shape::kVertices; ++a) X.col(a) = mesh.vertices.col(mesh.elements(a, e));
    geometry_.push_back(element_geometry<Dim>(X, material(e).thickness));
    if (!(geometry_.back().signed_det > 0.0))
      fail("{}: element {} is degenerate or inverted (det Dm = {}); check the mesh", mesh.source, e,
           geometry_.back().signed_det);
  }

  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(ne) * Shape::kDofs * Shape::kDofs);
  std::vector<int> free(static_cast<size_t>(ne) * Shape::kDofs);
  for (int e = 0; e < ne; ++e)
    for (int a = 0; a < Shape::kVertices; ++a)
      for (int c = 0; c < Dim; ++c)
        free[e * Shape::kDofs + Dim * a + c] = dofs_.free_index(Dim * mesh.elements(a, e) + c);
  for (int e = 0; e < ne; ++e)
    for (int i = 0; i < Shape::kDofs; ++i)
      for (int j = 0; j < Shape::kDofs; ++j) {
        const int fi = free[e * Shape::kDofs + i], fj = free[e * Shape::kDofs + j];
        if (fi >= 0 && fj >= 0) triplets.emplace_back(fi, fj, 0.0);
      }
  pattern_.resize(num_free(), num_free());
  pattern_.setFromTriplets(triplets.begin(), triplets.end());
  pattern_.makeCompressed();

  scatter_.assign(static_cast<size_t>(ne) * Shape::kDofs * Shape::kDofs, -1);
  const int* outer = pattern_.outerIndexPtr();
  const int* inner = pattern_.innerIndexPtr();
  for (int e = 0; e < ne; ++e)
    for (int j = 0; j < Shape::kDofs; ++j) {
      const int fj = free[e * Shape::kDofs + j];
      if (fj < 0) continue;
      for (int i = 0; i < Shape::kDofs; ++i) {
        const int fi = free[e * Shape::kDofs + i];
        if (fi < 0) continue;
        const int* pos = std::lower_bound(inner + outer[fj], inner + outer[fj + 1], fi);
        scatter_[(static_cast<size_t>(e) * Shape::kDofs + j) * Shape::kDofs + i] =
            static_cast<int>(pos - inner);
      }
    }
}

template <int Dim>
typename StvkFem<Dim>::Shape::DofVector StvkFem<Dim>::element_dofs(const Eigen::VectorXd& u,
                                                                   int e) const {
  typename Shape::DofVector ue;
  for (int a = 0; a < Shape::kVertices; ++a)
    ue.template segment<Dim>(Dim * a) = u.template segment<Dim>(Dim * mesh_.elements(a, e));
  return ue;
}

template <int Dim>
double StvkFem<Dim>::energy(const Eigen::VectorXd& u) const {
  double W = 0.0;
  for (int e = 0; e < mesh_.num_elements(); ++e)
    W += element_energy<Dim>(geometry_[e], lame(e), element_dofs(u, e));
  return W;
}

template <int Dim>
Eigen::VectorXd StvkFem<Dim>::internal_force(const Eigen::VectorXd& u) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs_.num_dofs());
  for (int e = 0; e < mesh_.num_elements(); ++e) {
    const auto fe = element_force<Dim>(geometry_[e], lame(e), element_dofs(u, e));
    for (int a = 0; a < Shape::kVertices; ++a)
      f.template segment<Dim>(Dim * mesh_.elements(a, e)) += fe.template segment<Dim>(Dim * a);
  }
  return f;
}

template <int Dim>
void StvkFem<Dim>::force_and_stiffness(const Eigen::VectorXd& u, Eigen::VectorXd& f_free,
                                       SparseMatrix& K_free) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs_.num_dofs());
  if (K_free.nonZeros() != pattern_.nonZeros() || K_free.rows() != pattern_.rows())
    K_free = pattern_;
  double* values = K_free.valuePtr();
  std::fill(values, values + K_free.nonZeros(), 0.0);
  typename Shape::DofVector fe;
  typename Shape::DofMatrix Ke;
  for (int e = 0; e < mesh_.num_elements(); ++e) {
    element_force_and_stiffness<Dim>(geometry_[e], lame(e), element_dofs(u, e), fe, Ke);
    for (int a = 0; a < Shape::kVertices; ++a)
      f.template segment<Dim>(Dim * mesh_.elements(a, e)) += fe.template segment<Dim>(Dim * a);
    const int* slot = &scatter_[static_cast<size_t>(e) * Shape::kDofs * Shape::kDofs];
    for (int j = 0; j < Shape::kDofs; ++j)
      for (int i = 0; i < Shape::kDofs; ++i, ++slot)
        if (*slot >= 0) values[*slot] += Ke(i, j);
  }
  f_free = dofs_.restrict(f);
}

template <int Dim>
SparseMatrix StvkFem<Dim>::mass(MassKind kind) const {
  SparseMatrix M = pattern_;
  double* values = M.valuePtr();
  std::fill(values, values + M.nonZeros(), 0.0);
  constexpr int n = Shape::kVertices;
  for (int e = 0; e < mesh_.num_elements(); ++e) {
    const double m = material(e).density * geometry_[e].volume;
    const int* slot = &scatter_[static_cast<size_t>(e) * Shape::kDofs * Shape::kDofs];
    for (int b = 0; b < n; ++b)
      for (int k = 0; k < Dim; ++k)
        for (int a = 0; a < n; ++a)
          for (int c = 0; c < Dim; ++c, ++slot) {
            if (*slot < 0 || c != k) continue;
            // Linear simplex: ∫ N_a N_b = V (1 + δ_ab) / ((d+1)(d+2)); lumping gives V / (d+1).
            if (kind == MassKind::Consistent)
              values[*slot] += m * (a == b ? 2.0 : 1.0) / ((n) * (n + 1));
            else if (a == b)
              values[*slot] += m / n;
          }
  }
  return M;
}

template <int Dim>
SparseMatrix StvkFem<Dim>::mass_all_dofs() const {
  std::vector<Eigen::Triplet<double>> t;
  constexpr int n = Shape::kVertices;
  for (int e = 0; e < mesh_.num_elements(); ++e) {
    const double m = material(e).density * geometry_[e].volume;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int c = 0; c < Dim; ++c)
          t.emplace_back(Dim * mesh_.elements(a, e) + c, Dim * mesh_.elements(b, e) + c,
                         m * (a == b ? 2.0 : 1.0) / (n * (n + 1)));
  }
  SparseMatrix M(dofs_.num_dofs(), dofs_.num_dofs());
  M.setFromTriplets(t.begin(), t.end());
  return M;
}

template class StvkFem<2>;
template class StvkFem<3>;

}  // namespace stvkc
