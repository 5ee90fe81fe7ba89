#pragma once
// The 3D cantilever under refinement (examples/cantilever_3d/refine, 1 m × 0.1 m × 0.1 m, the
// material of its scene) against beam theory: the natural frequencies, each mode classified by
// its shape (bending in y or z, torsion, axial), and the static tip deflection under a small tip
// shear. bench/convergence_table_3d prints it as tables; tests/test_convergence_3d.cpp asserts it.
#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "basis/modes.hpp"
#include "fem/problem.hpp"
#include "sim/static_solve.hpp"

namespace stvkc::beam3d {

constexpr double kLength = 1.0, kSide = 0.1;
constexpr double kE = 1.0e7, kNu = 0.3, kRho = 1000.0;
constexpr double kArea = kSide * kSide;
constexpr double kInertia = kSide * kSide * kSide * kSide / 12.0;  // about y and about z
// A tip shear giving 1e-4 L of deflection by Euler-Bernoulli: the linear regime.
constexpr double kTipLoad = 1e-4 * kLength * 3.0 * kE * kInertia / (kLength * kLength * kLength);
// Enough for four bending pairs among the torsion and axial modes (theory: B1 1.6, B2 10.1,
// T1 14.2, A1 25, B3 28.3, T2 42.7, B4 55.5 Hz), with room for the coarse meshes' stiffening.
constexpr int kModes = 14;
constexpr int kBendingOrders = 4;
// n cells across the section (10 n along).
inline const std::vector<int>& refinements() {
  static const std::vector<int> n = {2, 4, 8};
  return n;
}

// Bending modes come in pairs, one frequency for both directions by theory (a square section).
// On these meshes every cross-section triangle has the same diagonal, which makes the section's
// stiffness anisotropic: each pair splits into a lower and an upper mode that bend along the
// square's diagonals (measured: the angle column of bench/convergence_table_3d).
enum class Shape { Bending, Torsion, Axial };

inline const char* shape_name(Shape s) {
  switch (s) {
    case Shape::Bending:
      return "bending";
    case Shape::Torsion:
      return "torsion";
    case Shape::Axial:
      return "axial";
  }
  return "?";
}

inline double bending_theory(int n) {  // Euler-Bernoulli, n = 1, 2, ...
  static const double beta_l[] = {1.8751040687, 4.6940911330, 7.8547574382, 10.9955407349};
  const double b = beta_l[n - 1];
  return b * b / (2.0 * std::numbers::pi * kLength * kLength) *
         std::sqrt(kE * kInertia / (kRho * kArea));
}

inline double axial_theory(int n) {  // a clamped-free rod
  return (2.0 * n - 1.0) / (4.0 * kLength) * std::sqrt(kE / kRho);
}

// Saint-Venant torsion of a square: J = 0.1406 a⁴ (Roark), polar moment a⁴/6.
inline double torsion_theory(int n) {
  const double G = kE / (2.0 * (1.0 + kNu));
  const double J = 0.140577 * std::pow(kSide, 4), Ip = std::pow(kSide, 4) / 6.0;
  return (2.0 * n - 1.0) / (4.0 * kLength) * std::sqrt(G * J / (kRho * Ip));
}

inline double tip_euler_bernoulli() {
  return kTipLoad * std::pow(kLength, 3) / (3.0 * kE * kInertia);
}

// With the shear term P L / (κ G A), κ = 5/6 as in 2D.
inline double tip_timoshenko() {
  const double G = kE / (2.0 * (1.0 + kNu));
  return tip_euler_bernoulli() + kTipLoad * kLength / (5.0 / 6.0 * G * kArea);
}

inline std::string mesh_file(const std::string& source_dir, int n) {
  return source_dir + "/examples/cantilever_3d/refine/beam_n" + std::to_string(n) + ".msh";
}

inline Scene beam_scene(const std::string& source_dir, int n) {
  Scene s;
  s.name = "beam_n" + std::to_string(n);
  s.file = s.name + ".toml";
  s.mesh_file = mesh_file(source_dir, n);
  s.material.youngs_modulus = kE;
  s.material.poisson_ratio = kNu;
  s.material.density = kRho;
  VertexSelector clamp;
  clamp.kind = VertexSelector::Kind::Group;
  clamp.group = "clamp";
  s.constraints.push_back(clamp);
  Load tip;  // a shear along -z on the tip face
  tip.kind = Load::Kind::Traction;
  tip.where.kind = VertexSelector::Kind::Group;
  tip.where.group = "tip";
  tip.value = Eigen::VectorXd::Zero(3);
  tip.value[2] = -kTipLoad / kArea;
  s.loads.push_back(tip);
  return s;
}

struct Mode {
  double hz = 0;
  Shape shape = Shape::Bending;
  double share = 0;  // the part of the mode's squared displacement its shape accounts for
  // Bending: the direction the section moves, in degrees from y towards z, in [0, 180).
  double angle_deg = 0;
};

struct Result {
  int n = 0;
  int free_dofs = 0;
  int tetrahedra = 0;
  std::vector<Mode> modes;  // ascending frequency
  double tip = 0;           // mean downward (−z) tip displacement under kTipLoad
};

// The shape of a mode from how its squared displacement splits: along x (axial), the rotation
// about the beam's axis (torsion: u ⟂ (y, z) − centre), and what is left in the section's plane
// (bending, in the direction of the largest (u_y, u_z) second moment).
inline Mode classify(const Eigen::MatrixXd& X, const Eigen::VectorXd& u, double hz) {
  double along[3] = {0, 0, 0}, twist = 0, total = 0, yz = 0;
  for (Eigen::Index v = 0; v < X.cols(); ++v) {
    const Eigen::Vector3d d = u.segment<3>(3 * v);
    for (int c = 0; c < 3; ++c) along[c] += d[c] * d[c];
    yz += d[1] * d[2];
    const Eigen::Vector2d r(X(1, v) - 0.5 * kSide, X(2, v) - 0.5 * kSide);
    if (r.norm() > 1e-12) {
      const double t = (-r[1] * d[1] + r[0] * d[2]) / r.norm();
      twist += t * t;
    }
    total += d.squaredNorm();
  }
  Mode m;
  m.hz = hz;
  const double sx = along[0] / total, sy = along[1] / total, sz = along[2] / total,
               st = twist / total;
  if (sx > 0.5) {
    m.shape = Shape::Axial, m.share = sx;
  } else if (st > 0.5) {
    m.shape = Shape::Torsion, m.share = st;
  } else {
    m.shape = Shape::Bending, m.share = sy + sz;
    // The principal axis of [[Σu_y², Σu_y u_z], [Σu_y u_z, Σu_z²]].
    double a = 0.5 * std::atan2(2.0 * yz, along[1] - along[2]) * 180.0 / std::numbers::pi;
    m.angle_deg = a < 0 ? a + 180.0 : a;
  }
  return m;
}

inline Result compute(const std::string& source_dir, int n) {
  const Problem p = make_problem(beam_scene(source_dir, n));
  Result r;
  r.n = n;
  r.free_dofs = p.fem->num_free();
  r.tetrahedra = p.mesh().num_elements();
  const Modes m = linear_modes(p.fem->rest_stiffness(), p.fem->mass(), kModes);
  const Eigen::VectorXd f = m.frequencies_hz();
  for (int i = 0; i < kModes; ++i)
    r.modes.push_back(classify(p.mesh().vertices, p.fem->dofs().expand(m.vectors.col(i)), f[i]));
  StaticOptions o;
  o.progress = false;
  // As in 2D (bench/convergence_table.cpp): the residual's round-off floor at this small load
  // lies above the default 1e-10.
  o.tolerance = 1e-6;
  const Eigen::VectorXd u =
      solve_static(*p.fem, external_force(p.loads, 0.0, p.mesh().num_dofs()), o).u;
  const std::vector<int>& tip = p.mesh().groups.at("tip");
  for (int v : tip) r.tip -= u[3 * v + 2] / static_cast<double>(tip.size());
  return r;
}

// The k-th (0-based) mode of a shape, or nullptr.
inline const Mode* nth(const Result& r, Shape s, int k) {
  for (const Mode& m : r.modes)
    if (m.shape == s && k-- == 0) return &m;
  return nullptr;
}

// Richardson extrapolation from the two finest meshes for an error of order h².
inline double richardson(double coarse, double fine) { return fine + (fine - coarse) / 3.0; }

}  // namespace stvkc::beam3d
