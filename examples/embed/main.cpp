// Embeds the generated cantilever solver: steps it through the scene's 2 s and prints the tip
// displacement every 0.05 s. On top of the scene's loads (gravity, and a tip traction released at
// t = 0.5 s) the app pushes the tip up with a hand of 5 N from t = 1.0 s to 1.2 s, through
// stepper.set_user_force: Model::point_force turns a force at a vertex into the reduced force Uᵀ F.
#include <cmath>
#include <cstdio>

#include "cantilever.hpp"

namespace {

using Model = stvk::models::cantilever::Model;
using Scalar = Model::Scalar;

// The vertex at the free end's mid-height: largest x, then y nearest the middle of that edge.
int tip_vertex() {
  const Scalar* X = Model::rest_positions();
  Scalar x_max = X[0], y_min = X[1], y_max = X[1];
  for (int v = 0; v < Model::kNumVertices; ++v) {
    x_max = std::fmax(x_max, X[2 * v]);
    y_min = std::fmin(y_min, X[2 * v + 1]);
    y_max = std::fmax(y_max, X[2 * v + 1]);
  }
  const Scalar y_mid = Scalar(0.5) * (y_min + y_max);
  int best = 0;
  Scalar best_score = INFINITY;
  for (int v = 0; v < Model::kNumVertices; ++v) {
    const Scalar score = (x_max - X[2 * v]) * 1e3 + std::fabs(X[2 * v + 1] - y_mid);
    if (score < best_score) best_score = score, best = v;
  }
  return best;
}

}  // namespace

int main() {
  const int tip = tip_vertex();
  // The reduced force Uᵀ F of 5 N upwards at the tip: from the tip's two rows of U only.
  Scalar hand[Model::r] = {};
  const Scalar push[2] = {0.0, 5.0};  // N
  Model::point_force(tip, push, hand);

  Model::Stepper stepper;
  const auto& s = stepper.settings();
  const int steps = 2000, every = 50;
  std::printf("# cantilever (r = %d, dt = %g s): tip vertex %d at (%g, %g)\n", Model::r, s.dt, tip,
              Model::rest_positions()[2 * tip], Model::rest_positions()[2 * tip + 1]);
  std::printf("# %8s %14s %14s %10s\n", "t [s]", "tip u_x [m]", "tip u_y [m]", "fallbacks");
  for (int n = 0; n <= steps; ++n) {
    if (n % every == 0) {
      Scalar u[2];  // the tip's displacement alone, without reconstructing all of u
      Model::vertex_displacements(&tip, 1, stepper.q(), u);
      std::printf("%10.3f %14.6e %14.6e %10d\n", stepper.time(), u[0], u[1],
                  stepper.fallback_count());
    }
    if (n == steps) break;
    // The hand acts on the step that ends in [1.0, 1.2] s.
    const Scalar t_next = stepper.time() + s.dt;
    stepper.set_user_force(t_next >= Scalar(1.0) && t_next <= Scalar(1.2) ? hand : nullptr);
    const stvk::Status status = stepper.step();
    if (status == stvk::Status::diverged) {
      std::printf("step %d at t = %g: %s\n", n, stepper.time(), stvk::to_string(status));
      return 1;
    }
  }
  return 0;
}
