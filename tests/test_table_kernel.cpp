// stvk::TableKernel (runtime/stvk/table_kernel.hpp) on its own: tables laid out from a model file
// by the precompiler's writer (the one the renderer's tables come from, on stvk/table_layout.hpp),
// the kernel's force, stiffness and energy against the reference evaluator, in the three C4
// layouts and both scalars. The generated models test the same
// kernel through the renderer's tables (test_generated_models.cpp); this test needs no renderer,
// so the kernel is checked by the sanitizer build like any other runtime code.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "common/pairs.hpp"
#include "model/laid_out_tables.hpp"
#include "model/model_file.hpp"
#include "reduced/reference_evaluator.hpp"
#include "stvk/table_kernel.hpp"

namespace {

using stvkc::ReducedModel;

const ReducedModel& cantilever() {
  static const ReducedModel m = stvkc::read_model(std::string(STVKC_SOURCE_DIR) +
                                                  "/generated/cantilever/model/cantilever.json");
  return m;
}

// A model of r coordinates with random tables of the StVK shape (K0 positive definite, C3 and C4
// fully symmetric) and one constant load: the generated models stop at r = 20, the kernel's
// rows of more than four Packs start above 24.
ReducedModel random_model(int r, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  ReducedModel m;
  m.name = "random";
  m.r = r;
  const Eigen::MatrixXd a = Eigen::MatrixXd::NullaryExpr(r, r, [&] { return uniform(rng); });
  m.K0 = a * a.transpose() + r * Eigen::MatrixXd::Identity(r, r);
  const int P = m.num_pairs();
  std::vector<int> first(P), second(P);
  for (int j = 0; j < r; ++j)
    for (int i = 0; i <= j; ++i)
      first[stvkc::pair_index(i, j)] = i, second[stvkc::pair_index(i, j)] = j;
  std::vector<double> cubic(static_cast<size_t>(r) * r * r),
      quartic(static_cast<size_t>(r) * r * r * r);
  for (double& x : cubic) x = uniform(rng);
  for (double& x : quartic) x = uniform(rng);
  const auto sorted = [](std::vector<int> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  const auto cubic_at = [&](int i, int j, int k) {
    const std::vector<int> s = sorted({i, j, k});
    return cubic[(s[0] * r + s[1]) * r + s[2]];
  };
  const auto quartic_at = [&](int i, int j, int k, int l) {
    const std::vector<int> s = sorted({i, j, k, l});
    return quartic[((s[0] * r + s[1]) * r + s[2]) * r + s[3]];
  };
  m.C3.resize(P, r);
  for (int p = 0; p < P; ++p)
    for (int k = 0; k < r; ++k) m.C3(p, k) = cubic_at(first[p], second[p], k);
  m.C4.resize(static_cast<Eigen::Index>(P) * (P + 1) / 2);
  for (int p = 0; p < P; ++p)
    for (int s = 0; s <= p; ++s)
      m.C4[stvkc::packed_index(p, s)] = quartic_at(first[p], second[p], first[s], second[s]);
  stvkc::ReducedLoad load;
  load.end = std::numeric_limits<double>::infinity();
  load.force = Eigen::VectorXd::NullaryExpr(r, [&] { return uniform(rng); });
  m.loads.push_back(load);
  return m;
}

// The tables of one model as the precompiler lays them out for the renderer (stvkc::lay_out_tables,
// on stvk/table_layout.hpp), rounded to Scalar as the generated literals are.
template <class Scalar, int R, stvk::C4Layout Layout>
struct LaidOut {
  std::vector<Scalar, Eigen::aligned_allocator<Scalar>> k0, c3t, c4;

  explicit LaidOut(const ReducedModel& m) {
    const stvkc::LaidOutTables t = stvkc::lay_out_tables(m, sizeof(Scalar), Layout);
    const auto rounded = [](const std::vector<double>& v) {
      return std::vector<Scalar, Eigen::aligned_allocator<Scalar>>(v.begin(), v.end());
    };
    k0 = rounded(t.k0.numbers);
    c3t = rounded(t.c3t.numbers);
    c4 = rounded(t.c4.numbers);
  }
  stvk::Tables<Scalar> tables() const { return {k0.data(), c3t.data(), c4.data()}; }
};

struct TestUnit;

template <class Scalar, int R, stvk::C4Layout Layout>
void expect_kernel_matches_reference(double tol, const ReducedModel& source = cantilever()) {
  using Kernel = stvk::TableKernel<Scalar, R, Layout, TestUnit>;
  const ReducedModel m = stvkc::truncate(source, R);
  const LaidOut<Scalar, R, Layout> laid(m);
  ASSERT_EQ(static_cast<long>(laid.c4.size()), Kernel::kC4Size);
  const stvk::Tables<Scalar> t = laid.tables();
  // Points of the size of the static response to the scene's loads, and ten times it.
  const Eigen::VectorXd q_lin = m.K0.ldlt().solve(stvkc::reference_external_force(m, 0.0));
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  for (double scale : {1.0, 10.0}) {
    Eigen::VectorXd noise(R);
    for (int i = 0; i < R; ++i) noise[i] = normal(rng);
    const Eigen::VectorXd q = scale * (q_lin + q_lin.norm() / noise.norm() * noise);
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> qs = q.cast<Scalar>();
    const Eigen::VectorXd qd = qs.template cast<double>();
    Eigen::VectorXd f_ref(R);
    Eigen::MatrixXd K_ref(R, R);
    double W_ref = 0;
    stvkc::reference_evaluate(m, qd.data(), f_ref.data(), K_ref.data(), &W_ref);

    // Dynamic sizes: g++ 12 warns (-Warray-bounds) on Eigen's vector loads of small fixed ones.
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> f(R), f2(R);
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> K(R, R), K2(R, R);
    Scalar W = 0, W2 = 0;
    Kernel::internal_force_and_stiffness(t, qs.data(), f.data(), K.data(), &W);
    Kernel::internal_force(t, qs.data(), f2.data(), &W2);
    Kernel::stiffness(t, qs.data(), K2.data());
    const Scalar W3 = Kernel::energy(t, qs.data());
    EXPECT_LE((f.template cast<double>() - f_ref).norm(), tol * f_ref.norm()) << "r = " << R;
    EXPECT_LE((K.template cast<double>() - K_ref).norm(), tol * K_ref.norm()) << "r = " << R;
    EXPECT_NEAR(double(W), W_ref, tol * std::abs(W_ref)) << "r = " << R;
    // One evaluation of the pair terms serves all four entry points, bit for bit.
    EXPECT_EQ(f, f2);
    EXPECT_EQ(K, K2);
    EXPECT_EQ(W, W2);
    EXPECT_EQ(W, W3);
  }
}

// The bounds of the generated models' test (test_generated_models.cpp). Double: the tables hold
// the model's numbers exactly, only the summation order differs from the reference. Float: the
// tables and q are rounded to float and the sums run in float.
constexpr double kDoubleTol = 1e-12;
constexpr double kFloatTol = 1e-5;

TEST(TableKernel, FullLayoutMatchesReference) {
  expect_kernel_matches_reference<double, 1, stvk::C4Layout::full>(kDoubleTol);
  expect_kernel_matches_reference<double, 5, stvk::C4Layout::full>(kDoubleTol);
  expect_kernel_matches_reference<double, 11, stvk::C4Layout::full>(kDoubleTol);
  expect_kernel_matches_reference<float, 5, stvk::C4Layout::full>(kFloatTol);
  expect_kernel_matches_reference<float, 11, stvk::C4Layout::full>(kFloatTol);
}

TEST(TableKernel, PackedTriangleMatchesReference) {
  // 6, 78 and 210 pairs: each leaves two rows after the groups of four.
  expect_kernel_matches_reference<double, 3, stvk::C4Layout::packed_triangle>(kDoubleTol);
  expect_kernel_matches_reference<double, 12, stvk::C4Layout::packed_triangle>(kDoubleTol);
  expect_kernel_matches_reference<double, 20, stvk::C4Layout::packed_triangle>(kDoubleTol);
  expect_kernel_matches_reference<float, 12, stvk::C4Layout::packed_triangle>(kFloatTol);
  expect_kernel_matches_reference<float, 20, stvk::C4Layout::packed_triangle>(kFloatTol);
}

TEST(TableKernel, SymmetricLayoutMatchesReference) {
  // r = 1 (one entry), 8 and 9 (the last row of a cache line and the first of the next in
  // double), 16 and 17 (the same in float), 20; on random tables 33 (five Packs a row in double)
  // and 40, where the packed triangle is checked too.
  using stvk::C4Layout;
  expect_kernel_matches_reference<double, 1, C4Layout::symmetric>(kDoubleTol);
  expect_kernel_matches_reference<double, 8, C4Layout::symmetric>(kDoubleTol);
  expect_kernel_matches_reference<double, 9, C4Layout::symmetric>(kDoubleTol);
  expect_kernel_matches_reference<double, 20, C4Layout::symmetric>(kDoubleTol);
  expect_kernel_matches_reference<float, 5, C4Layout::symmetric>(kFloatTol);
  expect_kernel_matches_reference<float, 16, C4Layout::symmetric>(kFloatTol);
  expect_kernel_matches_reference<float, 17, C4Layout::symmetric>(kFloatTol);
  expect_kernel_matches_reference<float, 20, C4Layout::symmetric>(kFloatTol);
  const ReducedModel random = random_model(40, 5);
  expect_kernel_matches_reference<double, 33, C4Layout::symmetric>(kDoubleTol, random);
  expect_kernel_matches_reference<double, 40, C4Layout::symmetric>(kDoubleTol, random);
  expect_kernel_matches_reference<double, 40, C4Layout::packed_triangle>(kDoubleTol, random);
  expect_kernel_matches_reference<float, 33, C4Layout::symmetric>(kFloatTol, random);
}

// A batch in the symmetric layout runs in groups of instances (SymmetricC4::kBatchGroup, 8 at
// r = 40 in double); ten instances span two, and each gets the bits of its single call.
TEST(TableKernel, SymmetricBatchIsTheSingleCallAcrossGroups) {
  constexpr int R = 40, N = 10;
  using Kernel = stvk::TableKernel<double, R, stvk::C4Layout::symmetric, TestUnit>;
  static_assert(stvk::detail::SymmetricC4<double, R, TestUnit>::kBatchGroup < N);
  const LaidOut<double, R, stvk::C4Layout::symmetric> laid(random_model(R, 9));
  const stvk::Tables<double> t = laid.tables();
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  std::vector<std::vector<double>> q(N, std::vector<double>(R)), f(N, std::vector<double>(R)),
      K(N, std::vector<double>(R * R));
  std::vector<const double*> qp;
  std::vector<double*> fp, Kp;
  for (int n = 0; n < N; ++n) {
    for (double& x : q[n]) x = 0.1 * normal(rng);
    qp.push_back(q[n].data()), fp.push_back(f[n].data()), Kp.push_back(K[n].data());
  }
  std::vector<double> W(N);
  std::vector<Kernel::Terms> scratch(N);
  Kernel::internal_force_and_stiffness_batch(t, N, qp.data(), fp.data(), Kp.data(), W.data(),
                                             scratch.data());
  for (int n = 0; n < N; ++n) {
    std::vector<double> f1(R), K1(R * R);
    double W1 = 0;
    Kernel::internal_force_and_stiffness(t, q[n].data(), f1.data(), K1.data(), &W1);
    EXPECT_EQ(f1, f[n]) << "instance " << n;
    EXPECT_EQ(K1, K[n]) << "instance " << n;
    EXPECT_EQ(W1, W[n]) << "instance " << n;
  }
}

// The tags a generated .cpp carries beside its rows (templates/tables.j2) pass the check it
// static_asserts as the writer lays them out, and fail it with any two rows swapped: a table in
// another order does not compile (render_compile renders and compiles such a .cpp).
TEST(TableLayout, RowTagsRejectTwoSwappedRows) {
  using stvk::C4Layout;
  const ReducedModel m = stvkc::truncate(cantilever(), 6);
  const auto tags = [](const stvkc::LaidOutTable& t) {
    std::vector<stvk::RowTag> out;
    for (const stvk::Row& row : t.rows) out.push_back(row.tag);
    return out;
  };
  for (C4Layout layout : {C4Layout::full, C4Layout::packed_triangle, C4Layout::symmetric}) {
    const stvkc::LaidOutTables t = stvkc::lay_out_tables(m, sizeof(double), layout);
    std::vector<stvk::RowTag> c3t = tags(t.c3t), c4 = tags(t.c4);
    const auto pass = [&] {
      return t.shape.rows_are(layout, c3t.data(), c3t.size(), c4.data(), c4.size());
    };
    EXPECT_TRUE(pass()) << stvk::c4_layout_name(layout);
    std::swap(c4[1], c4[4]);
    EXPECT_FALSE(pass()) << stvk::c4_layout_name(layout);
    std::swap(c4[1], c4[4]);
    std::swap(c3t[0], c3t[5]);
    EXPECT_FALSE(pass()) << stvk::c4_layout_name(layout);
    std::swap(c3t[0], c3t[5]);
    c4.pop_back();
    EXPECT_FALSE(pass()) << stvk::c4_layout_name(layout) << ": a row short";
  }
}

// The laid-out numbers in the order the kernel reads: two C4 rows swapped give another
// stiffness, which is why the order is checked at compile time rather than trusted.
TEST(TableLayout, SwappedRowsChangeTheKernelsNumbers) {
  constexpr int R = 6;
  using Kernel = stvk::TableKernel<double, R, stvk::C4Layout::full, TestUnit>;
  const ReducedModel m = stvkc::truncate(cantilever(), R);
  LaidOut<double, R, stvk::C4Layout::full> laid(m);
  std::vector<double> q(R, 0.01), K(R * R), K_swapped(R * R);
  Kernel::stiffness(laid.tables(), q.data(), K.data());
  const int padded = Kernel::kPairsPadded;
  std::swap_ranges(laid.c4.begin() + 1 * padded, laid.c4.begin() + 2 * padded,
                   laid.c4.begin() + 4 * padded);
  Kernel::stiffness(laid.tables(), q.data(), K_swapped.data());
  EXPECT_NE(K, K_swapped);
}

TEST(TableKernel, LayoutSizes) {
  // r = 20 in double: 210 pairs padded to 216; the packed rows are 8, 16, ..., 216 long.
  using L = stvk::TableLayout<double, 20>;
  static_assert(L::kPairs == 210 && L::kPairsPadded == 216);
  long expected = 0;
  for (int p = 0; p < 210; ++p) expected += (p / 8 + 1) * 8;
  EXPECT_EQ(L::c4_size(stvk::C4Layout::packed_triangle), expected);
  EXPECT_EQ(L::c4_size(stvk::C4Layout::full), 210L * 216);
  static_assert(stvk::TableLayout<float, 20>::kPairsPadded == 224);
  // The symmetric layout: for each pair (c, d) the rows b <= c, b + 1 numbers padded to lines.
  long symmetric = 0;
  for (int c = 0; c < 20; ++c)
    for (int d = c; d < 20; ++d)
      for (int b = 0; b <= c; ++b) symmetric += (b / 8 + 1) * 8;
  EXPECT_EQ(L::c4_size(stvk::C4Layout::symmetric), symmetric);
  // T's rows (j, k) in pair order.
  int offset = 0;
  for (int k = 0; k < 20; ++k) {
    for (int j = 0; j <= k; ++j) {
      EXPECT_EQ(L::t3_offset(j, k), offset) << j << ", " << k;
      offset += L::row_length(j);
    }
  }
  EXPECT_EQ(L::kT3Size, offset);
}

}  // namespace
