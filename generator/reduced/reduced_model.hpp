#pragma once
// A reduced model: the cubic polynomial of the reduced internal force and everything a stepper and
// the code generator need. It is what the model file holds (docs/model_format.md).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "basis/basis_info.hpp"
#include "common/inputs_read.hpp"
#include "scene/scene.hpp"

namespace stvkc {

struct ReducedLoad {
  Load::Kind kind = Load::Kind::Gravity;
  double start = 0.0;
  double end = 0.0;       // +inf: never ends
  Eigen::VectorXd force;  // Uᵀ f, r
};

struct Provenance {
  std::string scene;  // the scene file as given
  std::string scene_sha256;
  std::string mesh_file;  // relative to the scene
  std::string mesh_sha256;
  std::string tool_version;
  // Every file that shaped the model (the scene, mesh, .bou, .veg includes, .ele, basis file),
  // relative to the scene's folder, with its SHA-256 as read; empty in a model of format < 3.
  std::vector<InputRecord> inputs;
};

struct ReducedModel {
  std::string name;
  int dim = 2;
  int r = 0;
  Eigen::MatrixXd K0;  // r × r
  Eigen::MatrixXd C3;  // P × r: row p(i, j), column k
  Eigen::VectorXd C4;  // packed P × P lower triangle, row-major
  bool mass_identity = true;
  Eigen::MatrixXd M;  // r × r, only when !mass_identity
  std::vector<ReducedLoad> loads;
  Damping damping;
  Integrator integrator;
  Codegen codegen;
  BasisInfo basis;
  Provenance provenance;
  Eigen::MatrixXd U;               // all DOFs × r, constrained rows zero
  Eigen::MatrixXd rest_positions;  // dim × num_vertices
  Eigen::MatrixXi elements;        // (dim + 1) × num_elements
  std::vector<int> fixed_dofs;
  // The scene's [render] surface (all three empty without one): U_render = W U, 3 n_render × r,
  // vertex-major like U; its rest positions and triangles.
  Eigen::MatrixXd U_render;
  Eigen::Matrix3Xd render_rest_positions;
  Eigen::Matrix3Xi render_triangles;

  bool has_render() const { return render_rest_positions.cols() > 0; }

  int num_pairs() const { return r * (r + 1) / 2; }
};

// The model restricted to the first r' coordinates: leading blocks of every table, first r'
// columns of U. Equal to precomputing at r' with the same first r' basis vectors.
ReducedModel truncate(const ReducedModel& model, int r_new);

}  // namespace stvkc
