// The runtime's steppers on small hand-written models: energy behaviour, status codes, the
// fallback solve, divergence handling, and no heap allocation inside a step.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <stvk/central_difference.hpp>
#include <stvk/newmark.hpp>
#include <stvk/safe_newmark.hpp>

// Counts heap allocations made while `counting` is set (this test binary's operator new).
namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (counting) ++allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// The nothrow forms too: the library's own (std::stable_sort's buffer, for one) would otherwise
// pair the default nothrow new with the free below, which AddressSanitizer reports as a
// new/free mismatch (it did, in Surface's tests in the same binary).
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  if (counting) ++allocations;
  return std::malloc(n ? n : 1);
}
// g++ 12 at -O1 (the asan preset) inlines these into gtest's factories and then takes the free of
// what its operator new returned for a mismatch; every new above is malloc, so the pairing holds.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {

// Uncoupled springs with a hardening cubic term: f_i = k_i q_i + c q_i³, W = Σ ½ k q² + ¼ c q⁴.
template <int R, typename S = double>
struct Springs {
  using Scalar = S;
  static constexpr int r = R;
  static constexpr int size() { return R; }
  static inline S cubic = 0;
  static inline S k_first = 100;
  static inline stvk::Settings<S> s{};
  static stvk::Settings<S> settings() { return s; }
  static S k(int i) { return i == 0 ? k_first : S(100 * (i + 1)); }
  static void internal_force(const S* q, S* f, S* energy = nullptr) {
    S W = 0;
    for (int i = 0; i < R; ++i) {
      f[i] = k(i) * q[i] + cubic * q[i] * q[i] * q[i];
      W += S(0.5) * k(i) * q[i] * q[i] + S(0.25) * cubic * q[i] * q[i] * q[i] * q[i];
    }
    if (energy) *energy = W;
  }
  static void stiffness(const S* q, S* K) {
    for (int i = 0; i < R * R; ++i) K[i] = 0;
    for (int i = 0; i < R; ++i) K[i * R + i] = k(i) + 3 * cubic * q[i] * q[i];
  }
  static void internal_force_and_stiffness(const S* q, S* f, S* K, S* energy = nullptr) {
    internal_force(q, f, energy);
    stiffness(q, K);
  }
  static S energy(const S* q) {
    S f[R], W;
    internal_force(q, f, &W);
    return W;
  }
};

using Linear3 = Springs<3>;

void reset_springs() {
  Linear3::cubic = 0;
  Linear3::k_first = 100;
  Linear3::s = stvk::Settings<double>{};
  Linear3::s.dt = 1e-2;
}

TEST(RuntimeNewmark, LinearUndampedConservesEnergyExactly) {
  reset_springs();
  stvk::NewmarkStepper<Linear3> stepper;
  const double q0[3] = {0.1, -0.05, 0.02};
  stepper.reset_to(q0, nullptr);
  const double E0 = stepper.energy();
  double worst = 0;
  for (int n = 0; n < 2000; ++n) {
    ASSERT_EQ(stepper.step(), stvk::Status::ok);
    const double E = 0.5 * Eigen::Map<const Eigen::Vector3d>(stepper.qdot()).squaredNorm() +
                     Linear3::energy(stepper.q());
    worst = std::max(worst, std::abs(E - E0) / E0);
  }
  // The trapezoidal rule conserves a linear system's energy exactly: round-off only (1e-15).
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(stepper.time(), 20.0, 1e-9);
}

TEST(RuntimeNewmark, NewtonIterationsConvergeOnTheNonlinearStep) {
  reset_springs();
  Linear3::cubic = 1e4;
  Linear3::s.newton_iterations = 8;
  stvk::NewmarkStepper<Linear3> many;
  const double q0[3] = {0.2, 0.1, -0.1};
  many.reset_to(q0, nullptr);
  for (int n = 0; n < 50; ++n) ASSERT_EQ(many.step(), stvk::Status::ok);
  const Eigen::Vector3d q8 = Eigen::Map<const Eigen::Vector3d>(many.q());
  Linear3::s.newton_iterations = 12;
  stvk::NewmarkStepper<Linear3> more;
  more.reset_to(q0, nullptr);
  for (int n = 0; n < 50; ++n) ASSERT_EQ(more.step(), stvk::Status::ok);
  // Converged Newton: more iterations change nothing but round-off.
  EXPECT_LT((q8 - Eigen::Map<const Eigen::Vector3d>(more.q())).norm(), 1e-12);
}

TEST(RuntimeNewmark, DampedRunLosesEnergyMonotonically) {
  reset_springs();
  Linear3::cubic = 1e3;
  Linear3::s.damping_mass = 0.5;
  Linear3::s.damping_stiffness = 1e-3;
  stvk::NewmarkStepper<Linear3> stepper;
  const double q0[3] = {0.2, 0.1, -0.1};
  stepper.reset_to(q0, nullptr);
  double previous = stepper.energy();
  for (int n = 0; n < 500; ++n) {
    ASSERT_EQ(stepper.step(), stvk::Status::ok);
    const double E = 0.5 * Eigen::Map<const Eigen::Vector3d>(stepper.qdot()).squaredNorm() +
                     Linear3::energy(stepper.q());
    EXPECT_LE(E, previous * (1 + 1e-12)) << "step " << n;
    previous = E;
  }
}

TEST(RuntimeNewmark, IndefiniteSystemUsesTheFallback) {
  reset_springs();
  Linear3::k_first = -1e6;  // a negative stiffness far beyond the inertia term a1 = 4/dt²
  stvk::NewmarkStepper<Linear3> stepper;
  const double q0[3] = {1e-9, 0, 0};
  stepper.reset_to(q0, nullptr);
  EXPECT_EQ(stepper.step(), stvk::Status::fallback);
  EXPECT_EQ(stepper.fallback_count(), 1);
  EXPECT_TRUE(std::isfinite(stepper.q()[0]));
}

TEST(RuntimeCentralDifference, UnstableStepIsReportedAndTheStateKept) {
  reset_springs();
  Linear3::s.beta = 0;
  Linear3::s.dt = 0.5;  // ω_max = √300 ≈ 17: dt far above 2/ω, so the scheme blows up
  stvk::CentralDifferenceStepper<Linear3> stepper;
  const double q0[3] = {0.1, 0.1, 0.1};
  stepper.reset_to(q0, nullptr);
  stvk::Status s = stvk::Status::ok;
  int n = 0;
  double last_good[3];
  for (; n < 1000 && s != stvk::Status::diverged; ++n) {
    std::copy(stepper.q(), stepper.q() + 3, last_good);
    s = stepper.step();
  }
  ASSERT_EQ(s, stvk::Status::diverged) << "after " << n << " steps";
  EXPECT_LT(n, 20) << "energy growth past 10× the budget is caught early";
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isfinite(stepper.q()[i]));
    EXPECT_EQ(stepper.q()[i], last_good[i]) << "the last good state is kept";
  }
  EXPECT_EQ(stepper.step(), stvk::Status::diverged) << "diverged sticks until reset";
  stepper.reset();
  Linear3::s.dt = 1e-3;
  stepper.set_settings(Linear3::s);
  EXPECT_EQ(stepper.step(), stvk::Status::ok);
}

// A model that returns NaN past |q| = 1: the step reports divergence instead of passing it on.
struct NanPastOne : Springs<2> {
  static void internal_force(const double* q, double* f, double* energy = nullptr) {
    Springs<2>::internal_force(q, f, energy);
    if (std::abs(q[0]) > 1) f[0] = std::nan("");
    if (std::abs(q[0]) > 1 && energy) *energy = std::nan("");
  }
  static void internal_force_and_stiffness(const double* q, double* f, double* K,
                                           double* energy = nullptr) {
    internal_force(q, f, energy);
    stiffness(q, K);
  }
};

TEST(RuntimeNewmark, NonFiniteForceIsReportedAsDivergence) {
  Springs<2>::s = stvk::Settings<double>{};
  Springs<2>::s.dt = 1e-2;
  stvk::NewmarkStepper<NanPastOne> stepper;
  const double push[2] = {500.0, 0.0};
  stepper.set_user_force(push);  // drives q0 past 1 within a few dozen steps
  stvk::Status s = stvk::Status::ok;
  int n = 0;
  for (; n < 10000 && s != stvk::Status::diverged; ++n) s = stepper.step();
  ASSERT_EQ(s, stvk::Status::diverged);
  EXPECT_TRUE(std::isfinite(stepper.q()[0]));
  EXPECT_LE(std::abs(stepper.q()[0]), 1.0 + 1e-12) << "the NaN state was not kept";
}

TEST(RuntimeNewmark, StepAllocatesNothing) {
  reset_springs();
  Linear3::cubic = 1e3;
  Linear3::s.newton_iterations = 3;
  Linear3::s.damping_stiffness = 1e-3;
  stvk::NewmarkStepper<Linear3> stepper;
  const double push[3] = {1, 2, 3};
  stepper.set_user_force(push);
  allocations = 0;
  counting = true;
  for (int n = 0; n < 100; ++n) stepper.step();
  Linear3::k_first = -1e6;  // the fallback path too
  stepper.step();
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_GE(stepper.fallback_count(), 1);
}

TEST(RuntimeCentralDifference, StepAllocatesNothingAndMatchesNewmarkAtSmallDt) {
  reset_springs();
  Linear3::cubic = 1e3;
  Linear3::s.dt = 1e-4;
  stvk::NewmarkStepper<Linear3> implicit;
  Linear3::s.beta = 0;
  stvk::CentralDifferenceStepper<Linear3> explicit_;
  const double q0[3] = {0.05, 0.02, -0.01};
  implicit.reset_to(q0, nullptr);
  explicit_.reset_to(q0, nullptr);
  allocations = 0;
  counting = true;
  for (int n = 0; n < 2000; ++n) {
    implicit.step();
    ASSERT_EQ(explicit_.step(), stvk::Status::ok);
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  const Eigen::Map<const Eigen::Vector3d> a(implicit.q()), b(explicit_.q());
  // Both second order: at dt = 1e-4 over 0.2 s they agree to about 1e-5 of the amplitude.
  EXPECT_LT((a - b).norm() / Eigen::Map<const Eigen::Vector3d>(q0).norm(), 1e-4);
}

}  // namespace

namespace {

// A force set at rest acts from the first step, for both schemes, and is kept across reset().
TEST(RuntimeSteppers, UserForceSetAtRestActsFromTheFirstStep) {
  reset_springs();
  Linear3::s.dt = 1e-3;
  const double push[3] = {1.0, 0.0, 0.0};
  stvk::NewmarkStepper<Linear3> implicit;
  implicit.set_user_force(push);
  EXPECT_EQ(implicit.qddot()[0], 1.0) << "M q̈ = f_user at rest";
  EXPECT_EQ(implicit.step(), stvk::Status::ok);
  EXPECT_GT(implicit.q()[0], 0.0);
  Linear3::s.beta = 0;
  stvk::CentralDifferenceStepper<Linear3> explicit_;
  explicit_.set_user_force(push);
  for (int n = 0; n < 100; ++n) ASSERT_EQ(explicit_.step(), stvk::Status::ok) << n;
  EXPECT_GT(explicit_.q()[0], 0.0);
  explicit_.reset();
  EXPECT_EQ(explicit_.qddot()[0], 1.0) << "the user force survives reset()";
}

}  // namespace

namespace {

double springs_energy(const double* q, const double* v) {
  return 0.5 * Eigen::Map<const Eigen::Vector3d>(v).squaredNorm() + Linear3::energy(q);
}

// With the first Newton iteration accepted, the safe step is NewmarkStepper's step (the same
// linearization at q_n, the same solve) at the same cost: one force-and-stiffness evaluation per
// step, the one at the state it returns, reused by the next step.
TEST(RuntimeSafeNewmark, AcceptedFirstIterationIsTodaysStepAtOneEvaluation) {
  reset_springs();
  Linear3::cubic = 1e3;
  Linear3::s.damping_mass = 0.2;
  Linear3::s.damping_stiffness = 1e-4;
  stvk::NewmarkStepper<Linear3> old;
  stvk::SafeNewmarkStepper<Linear3> safe;
  const double q0[3] = {0.2, 0.1, -0.1};
  old.reset_to(q0, nullptr);
  safe.reset_to(q0, nullptr);
  for (int n = 0; n < 500; ++n) {
    ASSERT_EQ(old.step(), stvk::Status::ok);
    ASSERT_EQ(safe.step(), stvk::Status::ok) << "step " << n;
  }
  const Eigen::Map<const Eigen::Vector3d> a(old.q()), b(safe.q());
  // The same arithmetic in another order: round-off only, over 500 steps.
  EXPECT_LT((a - b).norm() / a.norm(), 1e-12);
  EXPECT_EQ(safe.newton_iterations_used(), 500);
  EXPECT_EQ(safe.evaluations_used(), 501);  // the first step evaluates q_0 too
}

// A hardening spring pulled far out at a large step: one linearization overshoots and the state
// gains energy. NewmarkStepper returns it as ok; the safe step never hands it out.
TEST(RuntimeSafeNewmark, EnergyGainIsNeverReturnedAsOk) {
  reset_springs();
  Linear3::cubic = 1e7;
  Linear3::s.dt = 5e-2;
  const double q0[3] = {0.3, -0.2, 0.1};
  stvk::NewmarkStepper<Linear3> old;
  old.reset_to(q0, nullptr);
  int old_bad_ok = 0;
  for (int n = 0; n < 200; ++n) {
    const stvk::Status s = old.step();
    if (s == stvk::Status::diverged) break;
    if (springs_energy(old.q(), old.qdot()) > 1.5 * old.budget()) ++old_bad_ok;
  }
  ASSERT_GT(old_bad_ok, 0) << "the case no longer shows today's silent energy gain";

  for (stvk::OnFailure policy :
       {stvk::OnFailure::keep, stvk::OnFailure::retry, stvk::OnFailure::substep}) {
    Linear3::s.on_failure = policy;
    stvk::SafeNewmarkStepper<Linear3> safe;
    safe.reset_to(q0, nullptr);
    int over = 0;
    for (int n = 0; n < 200; ++n) {
      const Eigen::Vector3d before = Eigen::Map<const Eigen::Vector3d>(safe.q());
      const double t_before = safe.time();
      const stvk::Status s = safe.step();
      const double E = springs_energy(safe.q(), safe.qdot());
      ASSERT_TRUE(std::isfinite(E));
      ASSERT_LE(E, 1.5 * safe.budget() * (1 + 1e-12)) << "step " << n << ": " << to_string(s);
      if (s == stvk::Status::over_budget) ++over;
      if (s == stvk::Status::over_budget && policy == stvk::OnFailure::keep) {
        EXPECT_EQ((Eigen::Map<const Eigen::Vector3d>(safe.q()) - before).norm(), 0.0);
        EXPECT_EQ(safe.time(), t_before);
        break;  // the app would change something (dt, the policy); stepping on repeats it
      }
      if (s == stvk::Status::diverged) break;
    }
    EXPECT_GT(over, 0) << "policy " << static_cast<int>(policy);
  }
}

// A negative stiffness far beyond the inertia term: the tangent is indefinite, the modified
// LDLᵀ gives a descent direction, and the step says fallback.
TEST(RuntimeSafeNewmark, IndefiniteTangentIsModifiedNotSolvedUphill) {
  reset_springs();
  Linear3::k_first = -1e6;
  stvk::SafeNewmarkStepper<Linear3> stepper;
  const double q0[3] = {1e-9, 0, 0};
  stepper.reset_to(q0, nullptr);
  const stvk::Status s = stepper.step();
  EXPECT_TRUE(s == stvk::Status::fallback || s == stvk::Status::over_budget) << to_string(s);
  EXPECT_EQ(stepper.fallback_count(), 1);
  EXPECT_TRUE(std::isfinite(stepper.q()[0]));
  // Downhill on Φ: the unstable coordinate moves away from 0 in its own direction.
  EXPECT_GT(stepper.q()[0], 1e-9);
}

TEST(RuntimeSafeNewmark, EveryPathAllocatesNothing) {
  reset_springs();
  Linear3::cubic = 1e3;
  Linear3::s.newton_iterations = 3;
  Linear3::s.damping_stiffness = 1e-3;
  const double push[3] = {1, 2, 3};
  for (stvk::OnFailure policy :
       {stvk::OnFailure::keep, stvk::OnFailure::retry, stvk::OnFailure::substep}) {
    Linear3::cubic = 1e3;
    Linear3::k_first = 100;
    Linear3::s.dt = 1e-2;
    Linear3::s.on_failure = policy;
    stvk::SafeNewmarkStepper<Linear3> stepper;
    stepper.set_user_force(push);
    const double q0[3] = {0.3, -0.2, 0.1};
    stepper.reset_to(q0, nullptr);
    allocations = 0;
    counting = true;
    for (int n = 0; n < 100; ++n) stepper.step();
    Linear3::cubic = 1e7;  // the over-budget paths (as in EnergyGainIsNeverReturnedAsOk)
    Linear3::s.dt = 5e-2;
    stepper.set_settings(Linear3::s);
    for (int n = 0; n < 50; ++n) stepper.step();
    Linear3::k_first = -1e6;  // the modified factorization
    stepper.step();
    counting = false;
    EXPECT_EQ(allocations.load(), 0);
    EXPECT_GT(stepper.over_budget_count(), 0);
  }
}

}  // namespace
