#pragma once
// One compiled model as the app sees it: a stepper with its state, the drag spring, and what the
// panel shows. AppModel hides the model's scalar and size behind virtual calls made once per
// frame or per step batch; inside a batch everything is the generated code's own.
#include <Eigen/Dense>
#include <chrono>
#include <memory>
#include <string>
#include <stvk/status.hpp>
#include <stvk/surface.hpp>
#include <vector>

struct Drag {
  bool active = false;
  int vertex = -1;
  double target[2] = {0, 0};  // world coordinates (m)
};

struct StepReport {
  int steps = 0;
  double seconds = 0;  // wall time spent in the steps
  const char* status = "ok";
};

class AppModel {
 public:
  virtual ~AppModel() = default;
  virtual std::string name() const = 0;
  virtual int r() const = 0;
  virtual const char* scalar() const = 0;
  virtual int num_vertices() const = 0;
  virtual const std::vector<int>& triangles() const = 0;  // 3 per triangle
  virtual const std::vector<double>& rest() const = 0;    // 2 per vertex
  virtual const stvk::Surface<2>& surface() const = 0;
  virtual double dt() const = 0;
  virtual double time() const = 0;
  virtual double energy() const = 0;
  virtual int diverged_count() const = 0;
  virtual int fallback_count() const = 0;
  // `steps` steps; the drag's spring force is re-evaluated from the current state before each.
  virtual StepReport step(int steps, const Drag& drag) = 0;
  // x = X + u for every vertex, 2 per vertex.
  virtual void positions(std::vector<float>& x) const = 0;
  virtual void vertex_position(int vertex, double* x) const = 0;
  virtual void reset() = 0;
};

// The spring to the cursor pulls with k (target − x_v): k is 8 × the point's own stiffness
// (1 / its mean compliance C = B K0⁻¹ Bᵀ, B the vertex's rows of U), so a quasi-static drag
// brings the point most of the way to the cursor on every model without tuning per scene, while
// a locked basis (linear modes) visibly lags. Treated explicitly, the spring must stay soft
// against the step: 8 k_point keeps its frequency a few times that of the first mode.
template <class Model>
class CompiledModel final : public AppModel {
  using Scalar = typename Model::Scalar;
  static constexpr int R = Model::r;

 public:
  explicit CompiledModel(std::string label) : label_(std::move(label)) {
    const int* t = Model::triangles();
    tris_.assign(t, t + 3 * Model::kNumTriangles);
    const Scalar* X = Model::rest_positions();
    rest_.assign(X, X + 2 * Model::kNumVertices);
    surface_ = stvk::boundary_surface<2>(tris_.data(), Model::kNumTriangles);
    Scalar q0[R] = {}, f[R], K[R * R];
    Model::internal_force_and_stiffness(q0, f, K);
    K0_ldlt_.compute(
        Eigen::Map<const Eigen::Matrix<Scalar, R, R, Eigen::RowMajor>>(K).template cast<double>());
  }
  std::string name() const override { return label_; }
  int r() const override { return R; }
  const char* scalar() const override { return sizeof(Scalar) == 4 ? "float" : "double"; }
  int num_vertices() const override { return Model::kNumVertices; }
  const std::vector<int>& triangles() const override { return tris_; }
  const std::vector<double>& rest() const override { return rest_; }
  const stvk::Surface<2>& surface() const override { return surface_; }
  double dt() const override { return stepper_.settings().dt; }
  double time() const override { return stepper_.time(); }
  double energy() const override { return stepper_.energy(); }
  int diverged_count() const override { return diverged_; }
  int fallback_count() const override { return stepper_.fallback_count(); }

  StepReport step(int steps, const Drag& drag) override {
    StepReport rep;
    if (drag.vertex != spring_vertex_) spring_k_ = drag.active ? point_stiffness(drag.vertex) : 0;
    spring_vertex_ = drag.active ? drag.vertex : -1;
    const auto t0 = std::chrono::steady_clock::now();
    for (int n = 0; n < steps; ++n) {
      if (drag.active) {
        Scalar u[2], F[2];
        Model::vertex_displacements(&drag.vertex, 1, stepper_.q(), u);
        const Scalar* X = Model::rest_positions() + 2 * drag.vertex;
        for (int d = 0; d < 2; ++d)
          F[d] = static_cast<Scalar>(spring_k_ * (drag.target[d] - (X[d] + u[d])));
        Model::point_force(drag.vertex, F, user_);
        stepper_.set_user_force(user_);
      } else {
        stepper_.set_user_force(nullptr);
      }
      const stvk::Status s = stepper_.step();
      rep.status = stvk::to_string(s);
      ++rep.steps;
      if (s == stvk::Status::diverged) {
        ++diverged_;
        break;
      }
    }
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return rep;
  }

  void positions(std::vector<float>& x) const override {
    x.resize(2 * Model::kNumVertices);
    Model::displacement(stepper_.q(), u_all_.data());
    const Scalar* X = Model::rest_positions();
    for (int i = 0; i < 2 * Model::kNumVertices; ++i) x[i] = static_cast<float>(X[i] + u_all_[i]);
  }
  void vertex_position(int vertex, double* x) const override {
    Scalar u[2];
    Model::vertex_displacements(&vertex, 1, stepper_.q(), u);
    for (int d = 0; d < 2; ++d) x[d] = Model::rest_positions()[2 * vertex + d] + u[d];
  }
  void reset() override {
    stepper_.reset();
    diverged_ = 0;
  }

 private:
  double point_stiffness(int vertex) const {
    Eigen::Matrix<double, 2, R> B;
    for (int d = 0; d < 2; ++d) {
      Scalar F[2] = {0, 0}, f[R];
      F[d] = 1;
      Model::point_force(vertex, F, f);
      for (int k = 0; k < R; ++k) B(d, k) = f[k];
    }
    const Eigen::Matrix2d C = B * K0_ldlt_.solve(B.transpose());
    return 8.0 * 2.0 / C.trace();
  }

  std::string label_;
  std::vector<int> tris_;
  std::vector<double> rest_;
  stvk::Surface<2> surface_;
  Eigen::LDLT<Eigen::Matrix<double, R, R>> K0_ldlt_;
  typename Model::Stepper stepper_;
  Scalar user_[R] = {};
  mutable std::vector<Scalar> u_all_ = std::vector<Scalar>(2 * Model::kNumVertices);
  double spring_k_ = 0;
  int spring_vertex_ = -1;
  int diverged_ = 0;
};

// models.cpp: every model compiled into the app, in the order of the panel's list.
std::vector<std::unique_ptr<AppModel>> make_models();
