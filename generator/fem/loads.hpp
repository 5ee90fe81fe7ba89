#pragma once
// External loads of a scene as constant nodal force vectors over all DOFs, each with its time
// window: f_ext(t) = Σ over active loads.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "fem/stvk_fem.hpp"
#include "scene/scene.hpp"

namespace stvkc {

struct NodalLoad {
  Load::Kind kind = Load::Kind::Gravity;
  Eigen::VectorXd force;  // over all DOFs
  double start = 0.0;
  double end = 0.0;
  bool active(double t) const { return t >= start && t <= end; }
};

std::vector<NodalLoad> assemble_loads(const Fem& fem, const Scene& scene);

// Σ of the loads active at time t, over all DOFs.
Eigen::VectorXd external_force(const std::vector<NodalLoad>& loads, double t, int num_dofs);

}  // namespace stvkc
