#pragma once
// What a basis was built from, as the model file records it. Here rather than with the reduced
// model that carries it, so that the basis stage need not include the reduced stage.
#include <Eigen/Core>
#include <string>

namespace stvkc {

struct BasisInfo {
  std::string kind;  // "modes", "modal_derivatives" or "file"
  int linear_modes = 0;
  bool modal_derivatives = false;
  int size = 0;
  int load_vectors = 0;  // static load responses among the first columns (basis.load_vectors)
  Eigen::VectorXd frequencies_hz;  // of the linear modes, when computed
};

}  // namespace stvkc
