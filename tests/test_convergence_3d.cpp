// The 3D cantilever refinement series (examples/cantilever_3d/refine, n = 2, 4, 8 cells across)
// against beam theory, at the numbers bench/convergence_table_3d measured (docs/testing.md has the
// table): every bending frequency falls with refinement towards its limit at an order between
// one and two in h (linear tetrahedra lock in bending, so these meshes are pre-asymptotic), the
// axial and torsion modes too, and the tip deflection rises towards Euler-Bernoulli/Timoshenko.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cantilever_3d_series.hpp"

namespace stvkc::beam3d {
namespace {

const std::vector<Result>& series() {
  static const std::vector<Result> s = [] {
    std::vector<Result> out;
    for (int n : refinements()) out.push_back(compute(STVKC_SOURCE_DIR, n));
    return out;
  }();
  return s;
}

double relative(double computed, double theory) { return (computed - theory) / theory; }

std::vector<double> frequencies(Shape shape, int k) {
  std::vector<double> f;
  for (const Result& r : series()) {
    const Mode* m = nth(r, shape, k);
    EXPECT_NE(m, nullptr) << shape_name(shape) << " " << k + 1 << ", n = " << r.n;
    f.push_back(m ? m->hz : 0.0);
  }
  return f;
}

double ratio(const std::vector<double>& x) { return (x[0] - x[1]) / (x[1] - x[2]); }

void series_has_the_expected_sizes() {
  // (10n + 1)(n + 1)² vertices less the (n + 1)² clamped, three DOFs each; 60 n³ tetrahedra.
  const int dofs[] = {540, 3000, 19440}, tets[] = {480, 3840, 30720};
  ASSERT_EQ(series().size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(series()[k].free_dofs, dofs[k]);
    EXPECT_EQ(series()[k].tetrahedra, tets[k]);
  }
}

// The shape accounts for at least 0.88 of every mode below 60 Hz (measured; the least clean is B4
// on the coarsest mesh).
void modes_are_clean_bending_torsion_or_axial_shapes() {
  for (const Result& r : series())
    for (const Mode& m : r.modes)
      if (m.hz < 60.0) {
        EXPECT_GT(m.share, 0.85) << shape_name(m.shape) << " at " << m.hz << " Hz";
      }
}

void bending_pairs_split_along_the_diagonals() {
  // Every cross-section triangle has the same diagonal: the lower mode of a pair bends at
  // 51.3° to 54.2° from y towards z, the upper one at 90° more (measured).
  for (const Result& r : series())
    for (int k = 0; k < kBendingOrders; ++k) {
      const Mode *lower = nth(r, Shape::Bending, 2 * k), *upper = nth(r, Shape::Bending, 2 * k + 1);
      ASSERT_TRUE(lower && upper) << "n = " << r.n << ", B" << k + 1;
      EXPECT_NEAR(lower->angle_deg, 52.7, 2.5) << "n = " << r.n << ", B" << k + 1;
      EXPECT_NEAR(upper->angle_deg - lower->angle_deg, 90.0, 0.5)
          << "n = " << r.n << ", B" << k + 1;
    }
}

void bending_frequencies_fall_with_refinement_at_order_one_to_two() {
  for (Shape shape : {Shape::Bending})
    for (int k = 0; k < 2 * kBendingOrders; ++k) {
      const std::vector<double> f = frequencies(shape, k);
      EXPECT_LT(f[1], f[0]) << shape_name(shape) << " " << k + 1;
      EXPECT_LT(f[2], f[1]) << shape_name(shape) << " " << k + 1;
      // Measured 2.42 to 3.35; 4 would be second order.
      EXPECT_GT(ratio(f), 2.3) << shape_name(shape) << " " << k + 1;
      EXPECT_LT(ratio(f), 3.5) << shape_name(shape) << " " << k + 1;
    }
}

void finest_frequencies_sit_where_measured() {
  // n = 8 against Euler-Bernoulli, each pair's lower and upper mode: B1 +1.90 % and +5.21 %, still
  // locking-stiff; B4 −15.0 % and −12.8 %, where shear and rotary inertia lower a beam of
  // h/L = 0.1 below Euler-Bernoulli.
  struct Expect {
    Shape shape;
    int k;
    double theory, relative_error;
  };
  const Expect expected[] = {{Shape::Bending, 0, bending_theory(1), 0.0190},
                             {Shape::Bending, 1, bending_theory(1), 0.0521},
                             {Shape::Bending, 2, bending_theory(2), -0.0252},
                             {Shape::Bending, 3, bending_theory(2), 0.0047},
                             {Shape::Bending, 6, bending_theory(4), -0.1499},
                             {Shape::Bending, 7, bending_theory(4), -0.1279},
                             {Shape::Torsion, 0, torsion_theory(1), 0.1023},
                             {Shape::Axial, 0, axial_theory(1), 0.0037}};
  for (const Expect& e : expected) {
    const Mode* m = nth(series().back(), e.shape, e.k);
    ASSERT_NE(m, nullptr) << shape_name(e.shape) << " " << e.k + 1;
    EXPECT_NEAR(relative(m->hz, e.theory), e.relative_error, 5e-4)
        << shape_name(e.shape) << " " << e.k + 1;
  }
  // Torsion and axial modes fall with refinement too.
  for (Shape shape : {Shape::Torsion, Shape::Axial}) {
    const std::vector<double> f = frequencies(shape, 0);
    EXPECT_LT(f[1], f[0]) << shape_name(shape);
    EXPECT_LT(f[2], f[1]) << shape_name(shape);
  }
}

void tip_deflection_rises_towards_beam_theory() {
  std::vector<double> t;
  for (const Result& r : series()) t.push_back(r.tip);
  EXPECT_LT(t[0], t[1]);
  EXPECT_LT(t[1], t[2]);
  EXPECT_LT(t[2], tip_euler_bernoulli());
  // Measured: 1.99 (first order in h), n = 8 at −6.28 % of P L³/(3EI) and −7.00 % of Timoshenko.
  EXPECT_NEAR(ratio(t), 1.99, 0.02);
  EXPECT_NEAR(relative(t[2], tip_euler_bernoulli()), -0.0628, 5e-4);
  EXPECT_NEAR(relative(t[2], tip_timoshenko()), -0.0700, 5e-4);
}

// One test, so that the series (5 s, 30 s under ASan) is computed once: CTest runs every test
// in a process of its own.
TEST(Convergence3d, SeriesAgainstBeamTheory) {
  {
    SCOPED_TRACE("series_has_the_expected_sizes");
    series_has_the_expected_sizes();
  }
  {
    SCOPED_TRACE("modes_are_clean_bending_torsion_or_axial_shapes");
    modes_are_clean_bending_torsion_or_axial_shapes();
  }
  {
    SCOPED_TRACE("bending_pairs_split_along_the_diagonals");
    bending_pairs_split_along_the_diagonals();
  }
  {
    SCOPED_TRACE("bending_frequencies_fall_with_refinement_at_order_one_to_two");
    bending_frequencies_fall_with_refinement_at_order_one_to_two();
  }
  {
    SCOPED_TRACE("finest_frequencies_sit_where_measured");
    finest_frequencies_sit_where_measured();
  }
  {
    SCOPED_TRACE("tip_deflection_rises_towards_beam_theory");
    tip_deflection_rises_towards_beam_theory();
  }
}

}  // namespace
}  // namespace stvkc::beam3d
