#pragma once
// stvk::BatchStepper<Model, N>: N independent instances of one model (a crowd of deformable
// objects is one model times N), each with its own state, user force, settings and status,
// stepped together. Each instance is a SafeNewmarkStepper; a step runs every instance up to its
// first trial evaluation (SafeNewmarkStepper::prepare_step, which returns the pending step and
// the q it wants evaluated), evaluates the model at all those q in one pass over the coefficient
// tables where the model offers it (internal_force_and_stiffness_batch, the table form), and
// finishes every instance's pending step with its own result (finish_step). Whatever else a step
// needs (line-search halvings, further Newton iterations, retries, substeps) the instance evaluates
// alone.
//
// An instance's trajectory is bit for bit the one a single SafeNewmarkStepper of the same model
// and settings gives it: the batch evaluation gives each instance the bits of a single call
// (stvk/table_kernel.hpp), and the step's two halves are step() split in two. So an instance that
// fails its check or diverges leaves every other one untouched. Nothing allocates in a step; the
// instances live on the heap (set up once in the constructor), since N of them at large r are
// megabytes.
#include <memory>
#include <utility>
#include <vector>

#include "stvk/safe_newmark.hpp"

namespace stvk {

// A model that evaluates many instances in one pass (the table form emits it): instance n has
// q[n], f[n], K[n], energy[n] and its scratch[n] (Model::BatchScratch).
template <class M>
concept HasBatchEvaluation = requires(const M& m, int count, const typename M::Scalar* const* q,
                                      typename M::Scalar* const* f, typename M::Scalar* const* K,
                                      typename M::Scalar* energy,
                                      typename M::BatchScratch* scratch) {
  m.internal_force_and_stiffness_batch(count, q, f, K, energy, scratch);
};

namespace detail {
// The scratch a batch evaluation needs per instance: none (a char) without one.
template <class M, bool = HasBatchEvaluation<M>>
struct BatchScratchOf {
  using type = char;
};
template <class M>
struct BatchScratchOf<M, true> {
  using type = typename M::BatchScratch;
};
}  // namespace detail

template <class Model, int N>
class BatchStepper {
  static_assert(N >= 1, "a batch has at least one instance");
  static_assert(Model::r != kDynamicSize, "BatchStepper needs a model of fixed size");

 public:
  using Scalar = typename Model::Scalar;
  using Stepper = SafeNewmarkStepper<Model>;
  static constexpr int R = Model::r;
  static constexpr int size() { return N; }

  BatchStepper() : BatchStepper(Model{}) {}
  explicit BatchStepper(Model model) : BatchStepper(model, model.settings()) {}
  BatchStepper(Model model, const Settings<Scalar>& s) : model_(model), slots_(new Slot[N]) {
    steppers_.reserve(N);
    for (int i = 0; i < N; ++i) {
      steppers_.emplace_back(model, s);
      status_[i] = Status::ok;
    }
    if constexpr (HasBatchEvaluation<Model>) scratch_.reset(new Scratch[N]);
  }

  // Instance i: its state (q(), qdot(), energy(), time()), reset_to, set_settings and the
  // counters. Stepping it alone with step() is allowed and is what the batch does for it.
  Stepper& operator[](int i) { return steppers_[i]; }
  const Stepper& operator[](int i) const { return steppers_[i]; }

  // Instance i's extra reduced force from the app (r values, or null for none). False, with no
  // instance touched, when i is outside [0, N), as point_force refuses a vertex outside the mesh
  // (it used to write past the batch's heap block).
  bool set_user_force(int i, const Scalar* fq) {
    if (i < 0 || i >= N) return false;
    steppers_[i].set_user_force(fq);
    return true;
  }

  // One dt for every instance. Returns the number of instances whose step returned ok; status(i)
  // says what instance i's did.
  int step() {
    int count = 0;
    for (int i = 0; i < N; ++i) {
      pending_[i] = steppers_[i].prepare_step();
      const Scalar* q = pending_[i].q();
      if (!q) continue;
      index_[count] = i;
      q_[count] = q;
      f_[count] = slots_[i].f;
      K_[count] = slots_[i].K;
      ++count;
    }
    if constexpr (HasBatchEvaluation<Model>) {
      if (count > 0)
        model_.internal_force_and_stiffness_batch(count, q_, f_, K_, W_, scratch_.get());
    } else {
      for (int n = 0; n < count; ++n)
        model_.internal_force_and_stiffness(q_[n], f_[n], K_[n], &W_[n]);
    }
    for (int n = 0; n < count; ++n) slots_[index_[n]].W = W_[n];
    for (int n = 0, i = 0; i < N; ++i) {
      const bool evaluated = n < count && index_[n] == i;
      status_[i] =
          evaluated ? steppers_[i].finish_step(std::move(pending_[i]), slots_[i].f, slots_[i].K,
                                               slots_[i].W)
                    : steppers_[i].finish_step(std::move(pending_[i]), nullptr, nullptr, Scalar(0));
      if (evaluated) ++n;
    }
    int ok = 0;
    for (int i = 0; i < N; ++i) ok += status_[i] == Status::ok;
    return ok;
  }

  // What instance i's last step returned (ok before the first).
  Status status(int i) const { return status_[i]; }

 private:
  // One instance's evaluation at its first trial q: where the batch writes it.
  struct Slot {
    alignas(64) Scalar f[R];
    alignas(64) Scalar K[R * R];
    Scalar W;
  };

  Model model_;
  std::vector<Stepper> steppers_;
  std::unique_ptr<Slot[]> slots_;
  using Scratch = typename detail::BatchScratchOf<Model>::type;
  std::unique_ptr<Scratch[]> scratch_;        // null unless the model evaluates batches
  typename Stepper::PendingStep pending_[N];  // between the two halves of a step
  Status status_[N];
  int index_[N];
  const Scalar* q_[N];
  Scalar* f_[N];
  Scalar* K_[N];
  Scalar W_[N];
};

}  // namespace stvk
