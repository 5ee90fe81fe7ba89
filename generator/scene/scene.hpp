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

namespace stvkc {

// Defaults the renderer's build-time plan reads too (scene_defaults.inc says why).
namespace scene_defaults {
#define STVKC_SCENE_DEFAULT(type, name, value) inline constexpr type name = value;
#include "scene/scene_defaults.inc"
#undef STVKC_SCENE_DEFAULT
}  // namespace scene_defaults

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
  double density = 0.0;  // kg/m^3
  Plane plane = Plane::Stress;
  double thickness = 1.0;  // m, 2D only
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
  double start = 0.0;
  double end = std::numeric_limits<double>::infinity();
  bool active(double t) const { return t >= start && t <= end; }
};

// How scene files and model files spell each Load::Kind, indexed by it: the one table that the
// scene parser, the model writer and the model reader use, so that a kind has one spelling.
inline constexpr std::array<std::string_view, 3> kLoadKindNames = {"gravity", "traction", "point"};
static_assert(kLoadKindNames.size() == static_cast<std::size_t>(Load::Kind::Point) + 1,
              "a name for every Load::Kind");

constexpr std::string_view load_kind_name(Load::Kind kind) {
  return kLoadKindNames[static_cast<std::size_t>(kind)];
}

// The key of each kind's vector, indexed by it: what the parser reads and messages name.
inline constexpr std::array<std::string_view, 3> kLoadValueKeys = {"acceleration", "traction",
                                                                   "force"};

constexpr std::string_view load_value_key(Load::Kind kind) {
  return kLoadValueKeys[static_cast<std::size_t>(kind)];
}

constexpr std::optional<Load::Kind> load_kind_from_name(std::string_view name) {
  for (std::size_t k = 0; k < kLoadKindNames.size(); ++k)
    if (kLoadKindNames[k] == name) return static_cast<Load::Kind>(k);
  return std::nullopt;
}

struct Damping {
  double mass = 0.0;       // Rayleigh alpha (1/s)
  double stiffness = 0.0;  // Rayleigh beta (s)
};

struct Integrator {
  double dt = 1e-3;
  int steps = 1000;
  double beta = 0.25;
  double gamma = 0.5;
  int newton_iterations = 1;  // reduced solver: the safe step's budget per step
  // What the safe step does when its check fails within newton_iterations (stvk::Settings):
  // "keep", "retry" (up to retry_iterations) or "substep" (retry, then up to max_substeps).
  std::string on_failure = "substep";
  int retry_iterations = 10;
  int max_substeps = 8;
  double energy_tolerance = 1.5;  // the check: energy at most this × the energy budget
  // Full-space reference: Newton until the residual falls below tolerance relative to the load
  // scale, at most max_newton_iterations.
  double tolerance = 1e-10;
  int max_newton_iterations = 50;
};

struct BasisSpec {
  int linear_modes = 10;
  bool modal_derivatives = true;
  int size = scene_defaults::basis_size;
  std::optional<std::filesystem::path> file;  // user basis, resolved against the scene folder
  bool orthonormalize = true;
  // Put the static response K0⁻¹ f_k of every scene load into the basis before mass-PCA fills the
  // rest: a scene whose loads are known then has its linear static solution in the span.
  bool load_vectors = false;
};

struct Codegen {
  std::string scalar{scene_defaults::codegen_scalar};  // "double" or "float"
  std::string form{scene_defaults::codegen_form};      // "auto", "unrolled" or "table"
  bool embed_mesh = scene_defaults::codegen_embed_mesh;
};

struct Scene {
  std::string name;
  std::filesystem::path file;       // the scene file as given on the command line
  std::filesystem::path mesh_file;  // resolved against the scene folder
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
