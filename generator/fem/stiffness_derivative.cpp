#include "fem/stiffness_derivative.hpp"

#include <vector>

#include "common/pairs.hpp"
#include "fem/mode_gradients.hpp"

namespace stvkc {

template <int Dim>
Eigen::MatrixXd stiffness_derivatives(const StvkFem<Dim>& fem, const Eigen::MatrixXd& Psi) {
  using MD = Eigen::Matrix<double, Dim, Dim>;
  const int k = static_cast<int>(Psi.cols());
  const Lame* l = nullptr;  // of the element at hand
  auto S = [&](const MD& X) -> MD {
    return 2.0 * l->mu * X + l->lambda * X.trace() * MD::Identity();
  };
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(Psi.rows(), num_pairs(k));
  Eigen::Matrix<double, Dim * Dim, Eigen::Dynamic> G;
  std::vector<MD> Gi(k), SL(k);
  for (int e = 0; e < fem.mesh().num_elements(); ++e) {
    mode_gradients<Dim>(fem, Psi, e, G);
    l = &fem.lame(e);
    for (int i = 0; i < k; ++i) {
      Gi[i] = Eigen::Map<const MD>(G.col(i).data());
      SL[i] = S(0.5 * (Gi[i] + Gi[i].transpose()));
    }
    const auto& g = fem.geometry()[e];
    for (int j = 0; j < k; ++j)
      for (int i = 0; i <= j; ++i) {
        const MD GtG = Gi[i].transpose() * Gi[j];
        const MD d2P = Gi[i] * SL[j] + Gi[j] * SL[i] + S(0.5 * (GtG + GtG.transpose()));
        const Eigen::Matrix<double, Dim, Dim + 1> f = g.volume * d2P * g.grad;
        for (int a = 0; a <= Dim; ++a)
          out.template block<Dim, 1>(Dim * fem.mesh().elements(a, e), pair_index(i, j)) += f.col(a);
      }
  }
  return out;
}

template Eigen::MatrixXd stiffness_derivatives<2>(const StvkFem<2>&, const Eigen::MatrixXd&);
template Eigen::MatrixXd stiffness_derivatives<3>(const StvkFem<3>&, const Eigen::MatrixXd&);

Eigen::MatrixXd stiffness_derivatives(const Fem& fem, const Eigen::MatrixXd& Psi) {
  return visit_fem(fem, [&](const auto& f) { return stiffness_derivatives(f, Psi); });
}

}  // namespace stvkc
