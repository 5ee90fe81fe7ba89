#pragma once
// A scene as read from scene.toml: what to build. Every key is documented in docs/scene_format.md.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "schema/settings.hpp"

namespace stvkc {

// Every default below is schema/settings.toml's (docs/schema.md), which the renderer reads too.

// Axis-aligned selection box; unset bounds are open. Inclusive, with a tolerance relative to the
// mesh size (see select_vertices).
struct Box {
  std::optional<double> min[3];
  std::optional<double> max[3];
};

// Exactly one of box, vertices, group, file selects a set of mesh vertices.
struct VertexSelector {
  enum class Kind { Box, Vertices, Group, File };
  Kind kind = Kind::Box;
  Box box;
  std::vector<int> vertices;
  std::string group;
  std::filesystem::path file;  // a Vega FEM .bou list, resolved against the scene folder
  int line = 0;  // line of the selecting key in the scene file, for messages (0 where unknown)
};

enum class Plane { Stress, Strain };

struct Material {
  double youngs_modulus = 0.0;  // Pa
  double poisson_ratio = 0.0;
  double density = 0.0;         // kg/m^3
  Plane plane = Plane::Stress;  // the schema's material.plane default (static_assert below)
  double thickness = schema::material_thickness.default_value;  // m, 2D only
  // Where the scene gave plane and thickness (0: not given), to refuse them on a 3D mesh.
  int plane_line = 0;
  int thickness_line = 0;
  // False when the scene has no [material]: the mesh file's materials apply (Vega .veg).
  bool given = true;
};

// [[materials]]: the elements of a mesh element group (a gmsh volume group, a Vega *SET) get
// their own material; later entries win where groups overlap.
struct GroupMaterial {
  std::string group;
  Material material;
  int line = 0;  // of the group key
};

struct Load {
  enum class Kind { Gravity, Traction, Point };
  Kind kind = Kind::Gravity;
  Eigen::VectorXd value;  // acceleration (gravity), traction (force/area) or force (point)
  int value_line = 0;     // of the value's key in the scene file, for messages
  VertexSelector where;   // traction and point loads
  double start = schema::loads_start.default_value;
  double end = std::numeric_limits<double>::infinity();  // never ends
  bool active(double t) const { return t >= start && t <= end; }
};

// How scene files and model files spell each Load::Kind, indexed by it: the schema's
// loads[].kind values, which the scene parser, the model writer and both model readers use.
inline constexpr auto& kLoadKindNames = schema::loads_kind_values;
static_assert(kLoadKindNames.size() == static_cast<std::size_t>(Load::Kind::Point) + 1,
              "a name in schema/settings.toml for every Load::Kind, in its order");
static_assert(schema::material_plane_values[0] == "stress" &&
                  schema::material_plane_values[1] == "strain",
              "Plane's order is the schema's material.plane values");
static_assert(schema::material_plane.default_value == "stress", "Material::plane's default");

constexpr std::string_view load_kind_name(Load::Kind kind) {
  return kLoadKindNames[static_cast<std::size_t>(kind)];
}

// The key of each kind's vector, indexed by it: what the parser reads and messages name.
inline constexpr std::array<std::string_view, 3> kLoadValueKeys = {
    schema::loads_acceleration.leaf, schema::loads_traction.leaf, schema::loads_force.leaf};

constexpr std::string_view load_value_key(Load::Kind kind) {
  return kLoadValueKeys[static_cast<std::size_t>(kind)];
}

constexpr std::optional<Load::Kind> load_kind_from_name(std::string_view name) {
  for (std::size_t k = 0; k < kLoadKindNames.size(); ++k)
    if (kLoadKindNames[k] == name) return static_cast<Load::Kind>(k);
  return std::nullopt;
}

struct Damping {
  double mass = schema::damping_mass.default_value;            // Rayleigh alpha (1/s)
  double stiffness = schema::damping_stiffness.default_value;  // Rayleigh beta (s)
};

struct Integrator {
  double dt = schema::integrator_dt.default_value;
  int steps = schema::integrator_steps.default_value;
  double beta = schema::integrator_beta.default_value;
  double gamma = schema::integrator_gamma.default_value;
  // Reduced solver: the safe step's budget per step.
  int newton_iterations = schema::integrator_newton_iterations.default_value;
  // What the safe step does when its check fails within newton_iterations (stvk::Settings):
  // One of schema::integrator_on_failure_values (stvk::OnFailure says what each does).
  std::string on_failure{schema::integrator_on_failure.default_value};
  int retry_iterations = schema::integrator_retry_iterations.default_value;
  int max_substeps = schema::integrator_max_substeps.default_value;
  // The check: energy at most this × the energy budget.
  double energy_tolerance = schema::integrator_energy_tolerance.default_value;
  // Full-space reference: Newton until the residual falls below tolerance relative to the load
  // scale, at most max_newton_iterations.
  double tolerance = schema::integrator_tolerance.default_value;
  int max_newton_iterations = schema::integrator_max_newton_iterations.default_value;
};

struct BasisSpec {
  // What the basis is made from: linear modes, load-dependent Ritz vectors (each optionally with
  // their modal derivatives) or POD of a training run; one of schema::basis_method_values.
  std::string kind{schema::basis_method.default_value};
  int ritz_vectors = schema::basis_ritz_vectors.default_value;
  // kind "pod": the scene whose full-space run gives the snapshots, resolved against the scene
  // folder. It must be on the same mesh with the same constraints.
  std::optional<std::filesystem::path> training_scene;
  int linear_modes = schema::basis_linear_modes.default_value;
  bool modal_derivatives = schema::basis_modal_derivatives.default_value;
  int size = schema::basis_size.default_value;
  std::optional<std::filesystem::path> file;  // user basis, resolved against the scene folder
  bool orthonormalize = schema::basis_orthonormalize.default_value;
  // Put the static response K0⁻¹ f_k of every scene load into the basis before mass-PCA fills the
  // rest: a scene whose loads are known then has its linear static solution in the span.
  bool load_vectors = schema::basis_load_vectors.default_value;
};

struct Codegen {
  std::string scalar{schema::codegen_scalar.default_value};  // schema::codegen_scalar_values
  std::string form{schema::codegen_form.default_value};      // schema::codegen_form_values
  bool embed_mesh = schema::codegen_embed_mesh.default_value;
};

struct Scene {
  std::string name;
  std::filesystem::path file;       // the scene file as given on the command line
  std::filesystem::path mesh_file;  // resolved against the scene folder
  // [render] file: an OBJ surface drawn in place of the mesh, resolved against the scene folder;
  // 3D only (make_problem refuses it on a triangle mesh).
  std::optional<std::filesystem::path> render_file;
  int render_line = 0;  // of render.file in the scene file, for messages
  Material material;
  std::vector<GroupMaterial> group_materials;
  std::vector<VertexSelector> constraints;
  std::vector<Load> loads;
  Damping damping;
  Integrator integrator;
  BasisSpec basis;
  Codegen codegen;
};

}  // namespace stvkc
