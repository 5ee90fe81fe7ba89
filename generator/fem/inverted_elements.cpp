#include "fem/inverted_elements.hpp"

#include <type_traits>

#include "fem/stvk_fem.hpp"

namespace stvkc {

InvertedElements inverted_elements(const Fem& fem, const Eigen::VectorXd& u) {
  return visit_fem(fem, [&](const auto& f) {
    constexpr int Dim = std::decay_t<decltype(f)>::Shape::kVertices - 1;
    InvertedElements r;
    r.total = f.mesh().num_elements();
    for (int e = 0; e < r.total; ++e) {
      const auto G = displacement_gradient<Dim>(f.geometry()[e], f.element_dofs(u, e));
      const double J = (ElementShape<Dim>::Matrix::Identity() + G).determinant();
      if (!(J > 0.0)) {
        if (r.count++ == 0) r.first = e;
      }
    }
    return r;
  });
}

}  // namespace stvkc
