#include "fem/stiffness_derivative.hpp"

#include "common/pairs.hpp"
#include "fem/mode_gradients.hpp"

namespace stvkc {

Eigen::MatrixXd stiffness_derivatives(const StvkFem<2>& fem, const Eigen::MatrixXd& Psi) {
  using M2 = Eigen::Matrix2d;
  const int k = static_cast<int>(Psi.cols());
  const Lame& l = fem.lame();
  auto S = [&](const M2& X) -> M2 {
    return 2.0 * l.mu * X + l.lambda * X.trace() * M2::Identity();
  };
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(Psi.rows(), num_pairs(k));
  Eigen::Matrix<double, 4, Eigen::Dynamic> G;
  std::vector<M2> Gi(k), SL(k);
  for (int e = 0; e < fem.mesh().num_elements(); ++e) {
    mode_gradients<2>(fem, Psi, e, G);
    for (int i = 0; i < k; ++i) {
      Gi[i] = Eigen::Map<const M2>(G.col(i).data());
      SL[i] = S(0.5 * (Gi[i] + Gi[i].transpose()));
    }
    const auto& g = fem.geometry()[e];
    for (int j = 0; j < k; ++j)
      for (int i = 0; i <= j; ++i) {
        const M2 GtG = Gi[i].transpose() * Gi[j];
        const M2 d2P = Gi[i] * SL[j] + Gi[j] * SL[i] + S(0.5 * (GtG + GtG.transpose()));
        const Eigen::Matrix<double, 2, 3> f = g.volume * d2P * g.grad;
        for (int a = 0; a < 3; ++a)
          out.block<2, 1>(2 * fem.mesh().elements(a, e), pair_index(i, j)) += f.col(a);
      }
  }
  return out;
}

}  // namespace stvkc
