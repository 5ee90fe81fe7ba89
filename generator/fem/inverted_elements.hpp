#pragma once
// Elements a displacement turns inside out (det F ≤ 0). StVK has equilibria there (its energy
// softens under compression and rises again past inversion), so Newton can converge to one and a
// simulation can pass through one: a solver's success says nothing about them, a count does.
#include <Eigen/Core>

#include "fem/fem.hpp"

namespace stvkc {

struct InvertedElements {
  int count = 0;   // elements with det F ≤ 0
  int first = -1;  // the lowest such element, -1 when none
  int total = 0;   // elements in the mesh
};

// u over all DOFs.
InvertedElements inverted_elements(const Fem& fem, const Eigen::VectorXd& u);

}  // namespace stvkc
