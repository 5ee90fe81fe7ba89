// stvk::BatchStepper on generated models: every instance follows, bit for bit, the trajectory a
// single SafeNewmarkStepper gives it, and an instance that fails its check or diverges leaves the
// others as they would be without it. Also the batch evaluation of the table kernel against its
// single call.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "cantilever/cantilever.hpp"  // golden: table (packed C4 triangle), double, r = 20
#include "cantilever6_table.hpp"      // table (full C4), double, r = 6
#include "cantilever6_table_float.hpp"
#include "cantilever6_unrolled.hpp"  // no batch evaluation: the batch evaluates one by one
#include "cantilever_float.hpp"
#include "cantilever_portable.hpp"
#include "cantilever_symmetric.hpp"  // table (distinct C4 entries), double, r = 20
#include "cantilever_symmetric_float.hpp"
#include "lbracket/lbracket.hpp"  // golden: table, double, r = 16
#include "stvk/batch_stepper.hpp"

namespace {

template <class S>
bool same_bits(const S* a, const S* b, int n) {
  return std::memcmp(a, b, sizeof(S) * n) == 0;
}

// Reduced user forces of realistic size, a different one per instance: multiples of a fixed
// random direction scaled to the size of the scene's gravity load, so instances move apart.
template <class Model>
std::vector<std::vector<typename Model::Scalar>> user_forces(int count) {
  using S = typename Model::Scalar;
  constexpr int r = Model::r;
  S gravity[r];
  Model::external_force(S(0), gravity);
  double norm = 0;
  for (S g : gravity) norm += double(g) * double(g);
  std::mt19937 rng(14);
  std::normal_distribution<double> normal;
  std::vector<double> dir(r);
  double dnorm = 0;
  for (double& d : dir) {
    d = normal(rng);
    dnorm += d * d;
  }
  std::vector<std::vector<S>> forces(count, std::vector<S>(r));
  for (int i = 0; i < count; ++i) {
    for (int k = 0; k < r; ++k)
      forces[i][k] = static_cast<S>((i - count / 2) * 0.5 * std::sqrt(norm / dnorm) * dir[k]);
  }
  return forces;
}

// Steps a batch of N instances and N single steppers side by side with the same forces and
// compares q, q̇, the status and the energy bit for bit after every step. Returns how many
// (instance, step) pairs had a status other than ok.
template <class Model, int N>
int expect_batch_equals_singles(const std::vector<std::vector<typename Model::Scalar>>& forces,
                                int steps) {
  using S = typename Model::Scalar;
  constexpr int r = Model::r;
  stvk::BatchStepper<Model, N> batch;
  std::vector<stvk::SafeNewmarkStepper<Model>> singles(N);
  for (int i = 0; i < N; ++i) {
    batch.set_user_force(i, forces[i].data());
    singles[i].set_user_force(forces[i].data());
  }
  int not_ok = 0;
  for (int n = 0; n < steps; ++n) {
    batch.step();
    for (int i = 0; i < N; ++i) {
      const stvk::Status s = singles[i].step();
      EXPECT_EQ(batch.status(i), s) << "instance " << i << ", step " << n;
      not_ok += s != stvk::Status::ok;
      const bool same = same_bits(batch[i].q(), singles[i].q(), r) &&
                        same_bits(batch[i].qdot(), singles[i].qdot(), r) &&
                        same_bits(batch[i].qddot(), singles[i].qddot(), r);
      const S e1 = batch[i].energy(), e2 = singles[i].energy();
      EXPECT_TRUE(same && same_bits(&e1, &e2, 1)) << "instance " << i << ", step " << n;
      if (!same) return not_ok;
    }
  }
  for (int i = 0; i < N; ++i) {
    EXPECT_EQ(batch[i].evaluations_used(), singles[i].evaluations_used()) << "instance " << i;
    EXPECT_EQ(batch[i].time(), singles[i].time()) << "instance " << i;
  }
  return not_ok;
}

// 1,000 steps of the scenes' own settings (dt = 1 ms, one Newton iteration, damping), gravity
// and a user force per instance.
constexpr int kSteps = 1000;

TEST(BatchStepper, EveryInstanceGetsTheBitsOfASingleStepper) {
  using Packed = stvk::models::cantilever::Model;
  EXPECT_EQ((expect_batch_equals_singles<Packed, 5>(user_forces<Packed>(5), kSteps)), 0);
  using Lbracket = stvk::models::lbracket::Model;
  EXPECT_EQ((expect_batch_equals_singles<Lbracket, 3>(user_forces<Lbracket>(3), kSteps)), 0);
  using Symmetric = stvk::models::cantilever_symmetric::Model;
  EXPECT_EQ((expect_batch_equals_singles<Symmetric, 4>(user_forces<Symmetric>(4), kSteps)), 0);
  using SymmetricFloat = stvk::models::cantilever_symmetric_float::Model;
  expect_batch_equals_singles<SymmetricFloat, 3>(user_forces<SymmetricFloat>(3), kSteps);
}

TEST(BatchStepper, FullTableFloatPortableAndUnrolledModels) {
  using Full = stvk::models::cantilever6_table::Model;
  expect_batch_equals_singles<Full, 4>(user_forces<Full>(4), kSteps);
  using FullFloat = stvk::models::cantilever6_table_float::Model;
  expect_batch_equals_singles<FullFloat, 4>(user_forces<FullFloat>(4), kSteps);
  using Float = stvk::models::cantilever_float::Model;
  expect_batch_equals_singles<Float, 3>(user_forces<Float>(3), kSteps);
  using Portable = stvk::models::cantilever_portable::Model;
  expect_batch_equals_singles<Portable, 2>(user_forces<Portable>(2), 200);
  using Unrolled = stvk::models::cantilever6_unrolled::Model;
  static_assert(!stvk::HasBatchEvaluation<Unrolled>);
  expect_batch_equals_singles<Unrolled, 3>(user_forces<Unrolled>(3), kSteps);
}

// A force far beyond anything the model represents (1e7 times the others) makes instance 1 fail
// its check; a NaN force makes instance 3 diverge at once. Both still follow their own single
// steppers, and the others are unmoved by them: the same bits as a batch without the faults.
TEST(BatchStepper, AFaultInOneInstanceLeavesTheOthersUntouched) {
  using Model = stvk::models::cantilever::Model;
  constexpr int N = 5;
  auto forces = user_forces<Model>(N);
  const auto healthy = forces;
  for (double& f : forces[1]) f *= 1e7;
  for (double& f : forces[3]) f = std::numeric_limits<double>::quiet_NaN();
  EXPECT_GT((expect_batch_equals_singles<Model, N>(forces, kSteps)), 0);

  stvk::BatchStepper<Model, N> faulty, clean;
  for (int i = 0; i < N; ++i) {
    faulty.set_user_force(i, forces[i].data());
    clean.set_user_force(i, healthy[i].data());
  }
  bool failed_check = false, diverged = false;
  for (int n = 0; n < kSteps; ++n) {
    faulty.step();
    clean.step();
    failed_check |= faulty.status(1) != stvk::Status::ok;
    diverged |= faulty.status(3) == stvk::Status::diverged;
    for (int i : {0, 2, 4}) {
      ASSERT_EQ(faulty.status(i), clean.status(i)) << "instance " << i << ", step " << n;
      ASSERT_TRUE(same_bits(faulty[i].q(), clean[i].q(), Model::r) &&
                  same_bits(faulty[i].qdot(), clean[i].qdot(), Model::r))
          << "instance " << i << ", step " << n;
    }
  }
  EXPECT_TRUE(failed_check);
  EXPECT_TRUE(diverged);
  EXPECT_EQ(faulty.status(3), stvk::Status::diverged);  // until reset()
  for (int k = 0; k < Model::r; ++k) EXPECT_TRUE(std::isfinite(faulty[3].q()[k]));
}

// An instance index outside the batch is refused, as point_force refuses a vertex outside the
// mesh: set_user_force(7, …) on N = 4 used to write past the steppers' heap block. Nothing
// moves: the batch steps as one that was never given the force.
TEST(BatchStepper, AnInstanceOutsideTheBatchIsRefused) {
  using Model = stvk::models::cantilever::Model;
  constexpr int N = 4;
  const auto forces = user_forces<Model>(1);
  stvk::BatchStepper<Model, N> refused, untouched;
  EXPECT_FALSE(refused.set_user_force(7, forces[0].data()));
  EXPECT_FALSE(refused.set_user_force(N, forces[0].data()));
  EXPECT_FALSE(refused.set_user_force(-1, forces[0].data()));
  EXPECT_TRUE(refused.set_user_force(N - 1, nullptr));
  for (int n = 0; n < 5; ++n) {
    refused.step();
    untouched.step();
  }
  for (int i = 0; i < N; ++i)
    EXPECT_TRUE(same_bits(refused[i].q(), untouched[i].q(), Model::r)) << "instance " << i;
}

// The table kernel's batch evaluation gives each q the bits of the single call, whatever the
// other q of the batch are (a NaN among them included).
template <class Model>
void expect_batch_evaluation_is_single() {
  using S = typename Model::Scalar;
  constexpr int r = Model::r, N = 7;
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  std::vector<S> q(N * r), f(N * r), K(N * r * r), W(N), f1(r), K1(r * r);
  for (int i = 0; i < N * r; ++i) q[i] = static_cast<S>(0.05 * normal(rng));
  q[2 * r + 1] = std::numeric_limits<S>::quiet_NaN();
  std::vector<typename Model::BatchScratch> scratch(N);
  const S* qs[N];
  S *fs[N], *Ks[N];
  for (int n = 0; n < N; ++n) {
    qs[n] = &q[n * r];
    fs[n] = &f[n * r];
    Ks[n] = &K[n * r * r];
  }
  Model::internal_force_and_stiffness_batch(N, qs, fs, Ks, W.data(), scratch.data());
  for (int n = 0; n < N; ++n) {
    S W1 = 0;
    Model::internal_force_and_stiffness(qs[n], f1.data(), K1.data(), &W1);
    if (n == 2) continue;  // NaN in, NaN out
    EXPECT_TRUE(same_bits(f1.data(), fs[n], r) && same_bits(K1.data(), Ks[n], r * r) &&
                same_bits(&W1, &W[n], 1))
        << "instance " << n;
  }
}

TEST(BatchStepper, BatchEvaluationIsTheSingleCall) {
  expect_batch_evaluation_is_single<stvk::models::cantilever::Model>();
  expect_batch_evaluation_is_single<stvk::models::cantilever_float::Model>();
  expect_batch_evaluation_is_single<stvk::models::cantilever6_table::Model>();
  expect_batch_evaluation_is_single<stvk::models::cantilever6_table_float::Model>();
  expect_batch_evaluation_is_single<stvk::models::lbracket::Model>();
  expect_batch_evaluation_is_single<stvk::models::cantilever_symmetric::Model>();
  expect_batch_evaluation_is_single<stvk::models::cantilever_symmetric_float::Model>();
}

}  // namespace
