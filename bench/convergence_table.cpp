// The cantilever refinement series against beam theory, as Markdown tables: the first natural
// frequencies (bending modes against Euler-Bernoulli, the axial mode against rod theory) and the
// static tip deflection under a small tip shear against P L³ / (3 E I) with and without
// Timoshenko's shear term. Every number is computed here; tests/test_convergence.cpp asserts them.
//
//   ./build/bench/convergence_table [SOURCE_DIR]
#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "basis/modes.hpp"
#include "common/error.hpp"
#include "fem/problem.hpp"
#include "sim/static_solve.hpp"

namespace {

using namespace stvkc;

// The cantilever of examples/cantilever/scene.toml: 1 m × 0.1 m, plane stress, t = 0.01 m.
constexpr double kLength = 1.0, kHeight = 0.1, kThickness = 0.01;
constexpr double kE = 1.0e7, kNu = 0.3, kRho = 1000.0;
constexpr double kArea = kThickness * kHeight;
constexpr double kInertia = kThickness * kHeight * kHeight * kHeight / 12.0;
// A tip shear giving a deflection of 1e-4 L by Euler-Bernoulli: the linear regime.
constexpr double kTipLoad = 1e-4 * kLength * 3.0 * kE * kInertia / (kLength * kLength * kLength);
constexpr int kBendingModes = 4;
constexpr int kModes = 6;  // enough to hold four bending modes and the first axial one

const char* const kMeshes[] = {"beam_20x2", "beam_40x4", "beam_80x8", "beam_160x16"};

double bending_theory(int n) {  // Euler-Bernoulli, n = 1, 2, ...
  static const double beta_l[] = {1.8751040687, 4.6940911330, 7.8547574382, 10.9955407349};
  const double b = beta_l[n - 1];
  return b * b / (2.0 * std::numbers::pi * kLength * kLength) *
         std::sqrt(kE * kInertia / (kRho * kArea));
}

double axial_theory(int n) {  // a clamped-free rod
  return (2.0 * n - 1.0) / (4.0 * kLength) * std::sqrt(kE / kRho);
}

Scene beam_scene(const std::string& source_dir, const std::string& mesh) {
  Scene s;
  s.name = mesh;
  s.file = mesh + ".toml";
  s.mesh_file = source_dir + "/examples/cantilever/refine/" + mesh + ".msh";
  s.material = {kE, kNu, kRho, Plane::Stress, kThickness};
  VertexSelector clamp;
  clamp.kind = VertexSelector::Kind::Group;
  clamp.group = "clamp";
  s.constraints.push_back(clamp);
  Load tip;
  tip.kind = Load::Kind::Traction;
  tip.where.kind = VertexSelector::Kind::Group;
  tip.where.group = "tip";
  tip.value.resize(2);  // (assigning a Vector2d here trips g++ 12's -Warray-bounds in Eigen)
  tip.value << 0.0, -kTipLoad / (kHeight * kThickness);
  s.loads.push_back(tip);
  return s;
}

struct Row {
  std::string mesh;
  int dofs = 0;
  std::vector<double> freq;
  std::vector<bool> axial;
  double tip = 0.0;
};

Row compute(const std::string& source_dir, const std::string& mesh) {
  const Problem p = make_problem(beam_scene(source_dir, mesh));
  Row r;
  r.mesh = mesh;
  r.dofs = p.fem->num_free();
  const Modes m = linear_modes(p.fem->rest_stiffness(), p.fem->mass(), kModes);
  const Eigen::VectorXd f = m.frequencies_hz();
  for (int i = 0; i < kModes; ++i) {
    const Eigen::VectorXd u = p.fem->dofs().expand(m.vectors.col(i));
    const Eigen::Map<const Eigen::MatrixXd> xy(u.data(), 2, u.size() / 2);
    r.freq.push_back(f[i]);
    r.axial.push_back(xy.row(0).squaredNorm() > xy.row(1).squaredNorm());
  }
  StaticOptions o;
  o.progress = false;
  // At this load the residual has a round-off floor of 3e-9 (20x2) to 1e-8 (160x16) relative to
  // the load, above the default 1e-10: the Green strain ½(FᵀF − I) cancels at strains of 1e-5.
  o.tolerance = 1e-6;
  const Eigen::VectorXd load = external_force(p.loads, 0.0, p.mesh().num_dofs());
  const Eigen::VectorXd u = solve_static(*p.fem, load, o).u;
  const std::vector<int>& tip = p.mesh().groups.at("tip");
  for (int v : tip) r.tip -= u[2 * v + 1] / static_cast<double>(tip.size());
  return r;
}

double percent(double computed, double theory) { return 100.0 * (computed - theory) / theory; }

// Richardson extrapolation from the two finest meshes, for an error of order h²: the halving
// of h shrinks it fourfold.
double richardson(double coarse, double fine) { return fine + (fine - coarse) / 3.0; }

}  // namespace

int main(int argc, char** argv) {
  const std::string source_dir = argc > 1 ? argv[1] : STVKC_SOURCE_DIR;
  try {
    std::vector<Row> rows;
    for (const char* mesh : kMeshes) rows.push_back(compute(source_dir, mesh));
    const Row& coarse = rows[rows.size() - 2];
    const Row& fine = rows.back();

    // The columns are the first kShown computed modes, labelled by their shape from the finest
    // mesh (every mesh of the series orders them alike; tests/test_convergence.cpp checks it).
    constexpr int kShown = kModes - 1;
    std::vector<double> theory(kShown);
    std::vector<std::string> label(kShown);
    for (int i = 0, bending = 0, axial = 0; i < kShown; ++i) {
      const bool is_axial = fine.axial[i];
      const int n = is_axial ? ++axial : ++bending;
      theory[i] = is_axial ? axial_theory(n) : bending_theory(n);
      label[i] = fmt::format("{}{}", is_axial ? 'A' : 'B', n);
    }

    fmt::print(
        "Natural frequencies (Hz), computed vs theory (% error): bending modes B1..B{} "
        "against Euler-Bernoulli, the axial mode A1 against a clamped-free rod.\n\n",
        kBendingModes);
    fmt::print("| mesh | DOFs |");
    for (int i = 0; i < kShown; ++i) fmt::print(" mode {} ({}) |", i + 1, label[i]);
    fmt::print("\n| --- | ---: |");
    for (int i = 0; i < kShown; ++i) fmt::print(" ---: |");
    fmt::print("\n| theory | |");
    for (int i = 0; i < kShown; ++i) fmt::print(" {:.4f} |", theory[i]);
    fmt::print("\n");
    for (const Row& r : rows) {
      fmt::print("| {} | {} |", r.mesh, r.dofs);
      for (int i = 0; i < kShown; ++i) {
        const std::string mismatch = r.axial[i] == fine.axial[i] ? "" : " (other shape!)";
        fmt::print(" {:.4f} ({:+.2f}%){} |", r.freq[i], percent(r.freq[i], theory[i]), mismatch);
      }
      fmt::print("\n");
    }
    fmt::print("| Richardson (h²) | |");
    for (int i = 0; i < kShown; ++i) {
      const double x = richardson(coarse.freq[i], fine.freq[i]);
      fmt::print(" {:.4f} ({:+.2f}%) |", x, percent(x, theory[i]));
    }
    fmt::print("\n");

    const double G = kE / (2.0 * (1.0 + kNu));
    const double eb = kTipLoad * std::pow(kLength, 3) / (3.0 * kE * kInertia);
    const double timo = eb + kTipLoad * kLength / (5.0 / 6.0 * G * kArea);
    fmt::print(
        "\nTip deflection (mean over the tip edge) under a tip shear P = {:.4g} N: "
        "P L³/(3EI) = {:.6e} m; with the shear term P L/(κ G A), κ = 5/6: {:.6e} m.\n\n",
        kTipLoad, eb, timo);
    fmt::print("| mesh | DOFs | tip deflection (m) | vs P L³/(3EI) | vs Timoshenko |\n");
    fmt::print("| --- | ---: | ---: | ---: | ---: |\n");
    for (const Row& r : rows)
      fmt::print("| {} | {} | {:.6e} | {:+.2f}% | {:+.2f}% |\n", r.mesh, r.dofs, r.tip,
                 percent(r.tip, eb), percent(r.tip, timo));
    const double tip = richardson(coarse.tip, fine.tip);
    fmt::print("| Richardson (h²) | | {:.6e} | {:+.2f}% | {:+.2f}% |\n", tip, percent(tip, eb),
               percent(tip, timo));

    // (x_k − x_{k+1}) / (x_{k+1} − x_{k+2}): 4 for convergence of order h².
    fmt::print("\nRatio of successive differences (4 means second order in h):\n\n| meshes |");
    for (int i = 0; i < kShown; ++i) fmt::print(" {} |", label[i]);
    fmt::print(" tip |\n| --- |");
    for (int i = 0; i <= kShown; ++i) fmt::print(" ---: |");
    fmt::print("\n");
    for (size_t k = 0; k + 2 < rows.size(); ++k) {
      const Row &a = rows[k], &b = rows[k + 1], &c = rows[k + 2];
      fmt::print("| {} / {} / {} |", a.mesh, b.mesh, c.mesh);
      for (int i = 0; i < kShown; ++i)
        fmt::print(" {:.2f} |", (a.freq[i] - b.freq[i]) / (b.freq[i] - c.freq[i]));
      fmt::print(" {:.2f} |\n", (a.tip - b.tip) / (b.tip - c.tip));
    }
  } catch (const stvkc::Error& e) {
    fmt::print(stderr, "convergence_table: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
