// The cantilever refinement series (examples/cantilever/refine) against beam theory: natural
// frequencies and the static tip deflection converge with refinement, at second order in h, to
// limits that sit where shear and rotary inertia put a beam with h/L = 0.1.
// bench/convergence_table prints the same numbers as tables.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "basis/modes.hpp"
#include "fem/problem.hpp"
#include "fem_test_util.hpp"
#include "sim/static_solve.hpp"

namespace stvkc {
namespace {

// The cantilever of examples/cantilever/scene.toml: 1 m × 0.1 m, plane stress, t = 0.01 m.
constexpr double kLength = 1.0, kHeight = 0.1, kThickness = 0.01;
constexpr double kE = 1.0e7, kNu = 0.3, kRho = 1000.0;
constexpr double kArea = kThickness * kHeight;
constexpr double kInertia = kThickness * kHeight * kHeight * kHeight / 12.0;
// A tip shear giving 1e-4 L of deflection by Euler-Bernoulli: the geometric nonlinearity is of
// relative order (1e-4)², far below every difference looked at here.
constexpr double kTipLoad = 1e-4 * kLength * 3.0 * kE * kInertia / (kLength * kLength * kLength);
constexpr int kModes = 5;  // B1, B2, A1, B3, B4 in the order they come
const char* const kMeshes[] = {"beam_20x2", "beam_40x4", "beam_80x8", "beam_160x16"};
constexpr int kNumMeshes = 4;

double bending_theory(int n) {  // Euler-Bernoulli, n = 1, 2, ...
  static const double beta_l[] = {1.8751040687, 4.6940911330, 7.8547574382, 10.9955407349};
  const double b = beta_l[n - 1];
  return b * b / (2.0 * std::numbers::pi * kLength * kLength) *
         std::sqrt(kE * kInertia / (kRho * kArea));
}

double axial_theory(int n) { return (2.0 * n - 1.0) / (4.0 * kLength) * std::sqrt(kE / kRho); }

double tip_euler_bernoulli() { return kTipLoad * std::pow(kLength, 3) / (3.0 * kE * kInertia); }

double tip_timoshenko() {
  const double G = kE / (2.0 * (1.0 + kNu));
  return tip_euler_bernoulli() + kTipLoad * kLength / (5.0 / 6.0 * G * kArea);
}

Scene beam_scene(const std::string& mesh) {
  Scene s;
  s.name = mesh;
  s.file = mesh + ".toml";
  s.mesh_file = std::string(STVKC_SOURCE_DIR) + "/examples/cantilever/refine/" + mesh + ".msh";
  s.material = {kE, kNu, kRho, Plane::Stress, kThickness};
  VertexSelector clamp;
  clamp.kind = VertexSelector::Kind::Group;
  clamp.group = "clamp";
  s.constraints.push_back(clamp);
  Load tip;
  tip.kind = Load::Kind::Traction;
  tip.where.kind = VertexSelector::Kind::Group;
  tip.where.group = "tip";
  tip.value = testing::vec2(0.0, -kTipLoad / (kHeight * kThickness));
  s.loads.push_back(tip);
  return s;
}

struct MeshResult {
  int free_dofs = 0;
  std::vector<double> freq;        // Hz, ascending
  std::vector<double> axial_part;  // share of the mode's squared displacement along x
  double tip = 0.0;                // mean downward tip displacement under kTipLoad
};

MeshResult compute(const std::string& mesh) {
  const Problem p = make_problem(beam_scene(mesh));
  MeshResult r;
  r.free_dofs = p.fem->num_free();
  const Modes m = linear_modes(p.fem->rest_stiffness(), p.fem->mass(), kModes);
  for (int i = 0; i < kModes; ++i) {
    const Eigen::VectorXd u = p.fem->dofs().expand(m.vectors.col(i));
    const Eigen::Map<const Eigen::MatrixXd> xy(u.data(), 2, u.size() / 2);
    r.freq.push_back(m.frequencies_hz()[i]);
    r.axial_part.push_back(xy.row(0).squaredNorm() / u.squaredNorm());
  }
  StaticOptions o;
  o.progress = false;
  // At this load the residual has a round-off floor of 3e-9 (20x2) to 1e-8 (160x16) relative to
  // the load, above solve_static's default 1e-10, which then fails; 1e-6 is still far below what
  // these comparisons resolve (1e-4 relative).
  o.tolerance = 1e-6;
  const Eigen::VectorXd u =
      solve_static(*p.fem, external_force(p.loads, 0.0, p.mesh().num_dofs()), o).u;
  const std::vector<int>& tip = p.mesh().groups.at("tip");
  for (int v : tip) r.tip -= u[2 * v + 1] / static_cast<double>(tip.size());
  return r;
}

// The whole series, computed once for the suite (about 0.1 s).
const std::vector<MeshResult>& series() {
  static const std::vector<MeshResult> s = [] {
    std::vector<MeshResult> out;
    for (const char* mesh : kMeshes) out.push_back(compute(mesh));
    return out;
  }();
  return s;
}

double relative(double computed, double theory) { return (computed - theory) / theory; }

// Richardson extrapolation from the two finest meshes for an error of order h².
double richardson(double coarse, double fine) { return fine + (fine - coarse) / 3.0; }

// Mode i of the series: its frequency on every mesh.
std::vector<double> mode_series(int i) {
  std::vector<double> f;
  for (const auto& r : series()) f.push_back(r.freq[i]);
  return f;
}

std::vector<double> tip_series() {
  std::vector<double> t;
  for (const auto& r : series()) t.push_back(r.tip);
  return t;
}

// (x_k − x_{k+1}) / (x_{k+1} − x_{k+2}) for the two triples of the series.
std::vector<double> difference_ratios(const std::vector<double>& x) {
  std::vector<double> out;
  for (size_t k = 0; k + 2 < x.size(); ++k)
    out.push_back((x[k] - x[k + 1]) / (x[k + 1] - x[k + 2]));
  return out;
}

TEST(Convergence, SeriesHasTheExpectedSizes) {
  // 21·3, 41·5, 81·9, 161·17 vertices, two DOFs each, less the clamped edge's.
  const int expected[] = {2 * 21 * 3 - 2 * 3, 2 * 41 * 5 - 2 * 5, 2 * 81 * 9 - 2 * 9,
                          2 * 161 * 17 - 2 * 17};
  for (int k = 0; k < kNumMeshes; ++k) EXPECT_EQ(series()[k].free_dofs, expected[k]) << kMeshes[k];
}

// In 2D the first axial mode (25 Hz) falls between the second and third bending modes. The
// shapes separate cleanly: measured x share 0.9997 to 0.9998 for the axial mode and 0.004 to
// 0.12 for the bending ones (the higher the mode, the more rotation of the cross-sections).
TEST(Convergence, ModeShapesAreBendingBendingAxialBendingBending) {
  const bool axial[kModes] = {false, false, true, false, false};
  for (int k = 0; k < kNumMeshes; ++k)
    for (int i = 0; i < kModes; ++i) {
      const double share = series()[k].axial_part[i];
      if (axial[i])
        EXPECT_GT(share, 0.999) << kMeshes[k] << " mode " << i + 1;
      else
        EXPECT_LT(share, 0.15) << kMeshes[k] << " mode " << i + 1;
    }
}

// Linear triangles converge at second order in h for eigenvalues of smooth modes: halving h
// shrinks the change fourfold. Measured ratios (20→40→80, 40→80→160): B1 3.52, 3.82; B2 3.46,
// 3.79; B3 3.38, 3.76; B4 3.29, 3.73, rising toward 4. The axial mode converges more slowly,
// 2.74, 2.70 (order ≈ 1.4: the clamp fully blocks the lateral contraction, a corner singularity).
TEST(Convergence, FrequenciesConvergeAtSecondOrder) {
  for (int i : {0, 1, 3, 4}) {
    const auto r = difference_ratios(mode_series(i));
    EXPECT_GT(r[0], 3.0) << "mode " << i + 1;
    EXPECT_GT(r[1], r[0]) << "mode " << i + 1;  // approaching the asymptotic rate
    EXPECT_LT(r[1], 4.2) << "mode " << i + 1;
  }
  const auto a = difference_ratios(mode_series(2));
  EXPECT_GT(a[0], 2.4);
  EXPECT_GT(a[1], 2.4);
  EXPECT_LT(a[1], 3.2);
}

// Every mode's distance to the extrapolated limit of the series shrinks with refinement, and
// so does its error against theory where the limit is not crossed (B1, A1). The bending modes
// B2..B4 start above Euler-Bernoulli (shear locking of linear triangles stiffens coarse meshes)
// and converge to a limit below it, so their error against theory passes through zero.
TEST(Convergence, FrequencyErrorsShrinkWithRefinement) {
  for (int i = 0; i < kModes; ++i) {
    const auto f = mode_series(i);
    const double limit = richardson(f[kNumMeshes - 2], f[kNumMeshes - 1]);
    for (int k = 0; k + 1 < kNumMeshes; ++k)
      EXPECT_LT(std::abs(f[k + 1] - limit), std::abs(f[k] - limit)) << "mode " << i + 1;
  }
  // Measured errors of B1: +25.6%, +6.6%, +1.2%, −0.18%; of A1: +0.28%, +0.18%, +0.14%, +0.12%.
  for (int i : {0, 2}) {
    const double theory = i == 0 ? bending_theory(1) : axial_theory(1);
    const auto f = mode_series(i);
    for (int k = 0; k + 1 < kNumMeshes; ++k)
      EXPECT_LT(std::abs(relative(f[k + 1], theory)), std::abs(relative(f[k], theory)))
          << "mode " << i + 1 << " from " << kMeshes[k];
  }
}

// The finest mesh and the extrapolated limit against theory. Euler-Bernoulli leaves out shear
// and rotary inertia, which lower the bending frequencies of a beam with h/L = 0.1 by
// ≈ ½ (β_n r)² (1 + E/(κG)), r² = h²/12, to first order: −0.6% for B1, −3.8% for B2, −11% for
// B3 (the first-order estimate overshoots for B4). Measured on beam_160x16 / extrapolated:
// B1 −0.18% / −0.66%, B2 −4.46% / −4.90%, B3 −10.12% / −10.54%, B4 −16.65% / −17.04%. The axial
// mode: +0.12% / +0.12% (the clamp's lateral restraint stiffens the root a little).
TEST(Convergence, FrequenciesSitWhereShearAndRotaryInertiaPutThem) {
  struct Expect {
    int mode;  // index among the computed modes
    double theory;
    double finest_lo, finest_hi;  // relative error of beam_160x16
    double limit_lo, limit_hi;    // relative error of the extrapolated limit
  };
  const Expect expect[] = {
      {0, bending_theory(1), -0.0030, -0.0005, -0.0080, -0.0050},
      {1, bending_theory(2), -0.050, -0.040, -0.054, -0.044},
      {2, axial_theory(1), 0.0008, 0.0016, 0.0008, 0.0016},
      {3, bending_theory(3), -0.107, -0.095, -0.111, -0.100},
      {4, bending_theory(4), -0.175, -0.158, -0.178, -0.162},
  };
  for (const Expect& e : expect) {
    const auto f = mode_series(e.mode);
    const double finest = relative(f[kNumMeshes - 1], e.theory);
    const double limit = relative(richardson(f[kNumMeshes - 2], f[kNumMeshes - 1]), e.theory);
    EXPECT_GT(finest, e.finest_lo) << "mode " << e.mode + 1;
    EXPECT_LT(finest, e.finest_hi) << "mode " << e.mode + 1;
    EXPECT_GT(limit, e.limit_lo) << "mode " << e.mode + 1;
    EXPECT_LT(limit, e.limit_hi) << "mode " << e.mode + 1;
  }
}

// Tip deflection: linear triangles lock in bending, so coarse meshes are far too stiff and the
// deflection rises toward the limit. Measured against P L³/(3EI): −37.2%, −12.7%, −3.1%, −0.37%;
// against Timoshenko (with P L/(κGA), κ = 5/6): −37.7%, −13.4%, −3.9%, −1.14%; ratios of
// successive differences 2.56, 3.47 (approaching 4); extrapolated limit +0.55% against
// Euler-Bernoulli and −0.23% against Timoshenko: the 2D solid is a Timoshenko beam to within the
// clamp's end effect.
TEST(Convergence, TipDeflectionConvergesToTimoshenko) {
  const auto t = tip_series();
  const double eb = tip_euler_bernoulli(), timo = tip_timoshenko();
  for (int k = 0; k + 1 < kNumMeshes; ++k) {
    EXPECT_LT(t[k], t[k + 1]) << kMeshes[k];
    EXPECT_LT(std::abs(relative(t[k + 1], eb)), std::abs(relative(t[k], eb))) << kMeshes[k];
    EXPECT_LT(std::abs(relative(t[k + 1], timo)), std::abs(relative(t[k], timo))) << kMeshes[k];
  }
  const auto r = difference_ratios(t);
  EXPECT_GT(r[0], 2.2);
  EXPECT_GT(r[1], r[0]);
  EXPECT_LT(r[1], 4.2);
  const double finest = t[kNumMeshes - 1];
  EXPECT_NEAR(relative(finest, eb), -0.0037, 0.0010);
  EXPECT_NEAR(relative(finest, timo), -0.0114, 0.0010);
  const double limit = richardson(t[kNumMeshes - 2], finest);
  EXPECT_NEAR(relative(limit, timo), -0.0023, 0.0020);
  EXPECT_LT(std::abs(relative(limit, timo)), std::abs(relative(limit, eb)));
}

// The load is small enough for the linear regime: doubling it doubles the transverse
// displacement to within 3.6e-6 (measured), far below the 1e-3 differences the tests above
// resolve. It is first order in δ/L = 6e-5 with a small factor: the triangulation's diagonals
// break the y → −y symmetry that would make y(P) odd. The axial displacements are not linear at
// first order (bending shortens the beam by O(δ²/L)), so the whole vector is off by 3.5e-5.
TEST(Convergence, TipLoadIsInTheLinearRegime) {
  const Problem p = make_problem(beam_scene("beam_20x2"));
  const Eigen::VectorXd f = external_force(p.loads, 0.0, p.mesh().num_dofs());
  StaticOptions o;
  o.progress = false;
  o.tolerance = 1e-6;  // the round-off floor, as in compute()
  const Eigen::VectorXd u1 = solve_static(*p.fem, f, o).u;
  const Eigen::VectorXd u2 = solve_static(*p.fem, 2.0 * f, o).u;
  const auto y1 = u1.reshaped(2, u1.size() / 2).row(1), y2 = u2.reshaped(2, u2.size() / 2).row(1);
  EXPECT_LT((y2 - 2.0 * y1).norm() / y2.norm(), 1e-5);
  // The traction sums to the intended tip shear.
  EXPECT_NEAR(f.reshaped(2, f.size() / 2).row(1).sum(), -kTipLoad, 1e-15);
}

}  // namespace
}  // namespace stvkc
