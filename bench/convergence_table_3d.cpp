// The 3D cantilever refinement series against beam theory, as Markdown tables: the first four
// bending frequencies in both directions against Euler-Bernoulli (torsion and axial against
// Saint-Venant and rod theory), and the static tip deflection under a small tip shear against
// P L³/(3EI) with and without Timoshenko's shear term. Every number is computed here.
//
//   ./build/bench/convergence_table_3d [SOURCE_DIR]
#include <fmt/format.h>

#include <string>
#include <vector>

#include "cantilever_3d_series.hpp"
#include "common/error.hpp"

namespace {

using namespace stvkc::beam3d;

double percent(double computed, double theory) { return 100.0 * (computed - theory) / theory; }

struct Column {
  std::string label;
  Shape shape;
  int k;  // the k-th mode of that shape
  double theory;
};

}  // namespace

int main(int argc, char** argv) {
  const std::string source_dir = argc > 1 ? argv[1] : STVKC_SOURCE_DIR;
  try {
    std::vector<Result> rows;
    for (int n : refinements()) rows.push_back(compute(source_dir, n));
    std::vector<Column> columns;
    for (int k = 0; k < kBendingOrders; ++k) {
      columns.push_back(
          {fmt::format("B{} lower", k + 1), Shape::Bending, 2 * k, bending_theory(k + 1)});
      columns.push_back(
          {fmt::format("B{} upper", k + 1), Shape::Bending, 2 * k + 1, bending_theory(k + 1)});
    }
    columns.push_back({"T1", Shape::Torsion, 0, torsion_theory(1)});
    columns.push_back({"A1", Shape::Axial, 0, axial_theory(1)});

    fmt::print(
        "Natural frequencies (Hz) of the 3D cantilever (linear tetrahedra), computed vs theory "
        "(% error): the two modes of each bending pair (lower, upper) against Euler-Bernoulli, "
        "torsion T1 against Saint-Venant (J = 0.1406 a⁴), axial A1 against a clamped-free rod. "
        "A mode's shape is read from its displacement; '—' where the first {} modes hold none of "
        "that shape.\n\n",
        kModes);
    fmt::print("| cells across | tetrahedra | DOFs |");
    for (const Column& c : columns) fmt::print(" {} |", c.label);
    fmt::print("\n| ---: | ---: | ---: |");
    for (size_t i = 0; i < columns.size(); ++i) fmt::print(" ---: |");
    fmt::print("\n| theory | | |");
    for (const Column& c : columns) fmt::print(" {:.4f} |", c.theory);
    fmt::print("\n");
    for (const Result& r : rows) {
      fmt::print("| {} | {} | {} |", r.n, r.tetrahedra, r.free_dofs);
      for (const Column& c : columns) {
        const Mode* m = nth(r, c.shape, c.k);
        if (m)
          fmt::print(" {:.4f} ({:+.2f}%) |", m->hz, percent(m->hz, c.theory));
        else
          fmt::print(" — |");
      }
      fmt::print("\n");
    }
    const Result &coarse = rows[rows.size() - 2], &fine = rows.back();
    fmt::print("| Richardson (h²) | | |");
    for (const Column& c : columns) {
      const Mode *a = nth(coarse, c.shape, c.k), *b = nth(fine, c.shape, c.k);
      if (a && b) {
        const double x = richardson(a->hz, b->hz);
        fmt::print(" {:.4f} ({:+.2f}%) |", x, percent(x, c.theory));
      } else {
        fmt::print(" — |");
      }
    }
    fmt::print("\n");
    fmt::print(
        "\nBending directions (degrees from y towards z) of the lower and upper mode of each "
        "pair; the section is square, so theory has no preferred direction:\n\n"
        "| cells across |");
    for (int k = 0; k < kBendingOrders; ++k) fmt::print(" B{} lower | B{} upper |", k + 1, k + 1);
    fmt::print("\n| ---: |");
    for (int k = 0; k < 2 * kBendingOrders; ++k) fmt::print(" ---: |");
    fmt::print("\n");
    for (const Result& r : rows) {
      fmt::print("| {} |", r.n);
      for (int k = 0; k < 2 * kBendingOrders; ++k) {
        const Mode* m = nth(r, Shape::Bending, k);
        if (m)
          fmt::print(" {:.1f} |", m->angle_deg);
        else
          fmt::print(" — |");
      }
      fmt::print("\n");
    }
    fmt::print("\nRatio of successive differences (4 means second order in h):\n\n| meshes |");
    for (const Column& c : columns) fmt::print(" {} |", c.label);
    fmt::print(" tip |\n| --- |");
    for (size_t i = 0; i <= columns.size(); ++i) fmt::print(" ---: |");
    fmt::print("\n");
    for (size_t k = 0; k + 2 < rows.size(); ++k) {
      fmt::print("| n = {} / {} / {} |", rows[k].n, rows[k + 1].n, rows[k + 2].n);
      for (const Column& c : columns) {
        const Mode *a = nth(rows[k], c.shape, c.k), *b = nth(rows[k + 1], c.shape, c.k),
                   *d = nth(rows[k + 2], c.shape, c.k);
        if (a && b && d)
          fmt::print(" {:.2f} |", (a->hz - b->hz) / (b->hz - d->hz));
        else
          fmt::print(" — |");
      }
      fmt::print(" {:.2f} |\n",
                 (rows[k].tip - rows[k + 1].tip) / (rows[k + 1].tip - rows[k + 2].tip));
    }

    const double eb = tip_euler_bernoulli(), timo = tip_timoshenko();
    fmt::print(
        "\nTip deflection (mean over the tip face) under a tip shear P = {:.4g} N along −z: "
        "P L³/(3EI) = {:.6e} m; with the shear term P L/(κ G A), κ = 5/6: {:.6e} m.\n\n",
        kTipLoad, eb, timo);
    fmt::print("| cells across | DOFs | tip deflection (m) | vs P L³/(3EI) | vs Timoshenko |\n");
    fmt::print("| ---: | ---: | ---: | ---: | ---: |\n");
    for (const Result& r : rows)
      fmt::print("| {} | {} | {:.6e} | {:+.2f}% | {:+.2f}% |\n", r.n, r.free_dofs, r.tip,
                 percent(r.tip, eb), percent(r.tip, timo));
    const double tip = richardson(coarse.tip, fine.tip);
    fmt::print("| Richardson (h²) | | {:.6e} | {:+.2f}% | {:+.2f}% |\n", tip, percent(tip, eb),
               percent(tip, timo));
  } catch (const stvkc::Error& e) {
    fmt::print(stderr, "convergence_table_3d: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
