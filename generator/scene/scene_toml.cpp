#include "scene/scene_toml.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/cxx_name.hpp"
#include "common/error.hpp"
#include "common/input_file.hpp"
#include "scene/toml_text_check.hpp"
#include "schema/settings.hpp"

namespace stvkc {
namespace {

// The parser does not read the mesh: a vector may have 2 or 3 components and a box z bounds, and
// make_problem checks them against the mesh's dimension (check_scene_dimension).
// Allowed keys or values, in the order messages list them.
using Keys = std::vector<std::string_view>;

template <std::size_t N>
Keys keys_of(const std::array<std::string_view, N>& keys) {
  return Keys(keys.begin(), keys.end());
}

const Keys& root_keys() {
  static const Keys keys = keys_of(schema::scene_keys::root);
  return keys;
}

// A value read from the file with where it came from, so that a later range check can name both.
template <typename T>
struct Field {
  T value;
  int line = 0;
  std::string path;
};

std::string join_path(std::string_view parent, std::string_view key) {
  return parent.empty() ? std::string(key) : fmt::format("{}.{}", parent, key);
}

std::string index_path(std::string_view parent, std::size_t index) {
  return fmt::format("{}[{}]", parent, index);
}

int line_of(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

std::string_view type_name(toml::node_type type) {
  switch (type) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

std::string in_quotes(std::string_view s) { return fmt::format("\"{}\"", s); }

// Values as they would be written in the file, for `path = value` in messages.
std::string show(double v) { return fmt::format("{}", v); }
std::string show(int v) { return fmt::format("{}", v); }
std::string show(const std::string& v) { return in_quotes(v); }

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// The allowed key a misspelt one most likely meant: a prefix of it or one it prefixes
// (`youngs` for `youngs_modulus`), else the nearest within a few edits.
std::optional<std::string_view> suggestion(std::string_view key, const Keys& allowed) {
  for (std::string_view candidate : allowed) {
    if (key.size() >= 3 && (candidate.starts_with(key) || key.starts_with(candidate))) {
      return candidate;
    }
  }
  std::optional<std::string_view> best;
  std::size_t best_distance = std::max<std::size_t>(2, key.size() / 3) + 1;
  for (std::string_view candidate : allowed) {
    const std::size_t d = edit_distance(key, candidate);
    if (d < best_distance) {
      best = candidate;
      best_distance = d;
    }
  }
  return best;
}

// Reads one parsed scene table. Every accessor checks the type and names file, line and key path.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  Scene read(const toml::table& root, const std::filesystem::path& scene_path) const;

 private:
  template <typename... Args>
  [[noreturn]] void fail_at(int line, fmt::format_string<Args...> format, Args&&... args) const {
    fail("{}:{}: {}", file_, line, fmt::format(format, std::forward<Args>(args)...));
  }

  template <typename T, typename... Args>
  void check(const Field<T>& field, bool ok, fmt::format_string<Args...> why,
             Args&&... args) const {
    if (!ok) {
      fail_at(field.line, "{} = {}: {}", field.path, show(field.value),
              fmt::format(why, std::forward<Args>(args)...));
    }
  }

  // Unknown keys are reported by the first one in the file (a table iterates in key order).
  void check_keys(const toml::table& table, std::string_view path, const Keys& allowed,
                  std::string_view lead = "expected one of") const {
    std::optional<std::pair<int, std::string>> first;
    for (auto&& [key, node] : table) {
      static_cast<void>(node);
      if (std::find(allowed.begin(), allowed.end(), key.str()) != allowed.end()) continue;
      const int line = static_cast<int>(key.source().begin.line);
      if (!first || line < first->first) first.emplace(line, std::string(key.str()));
    }
    if (!first) return;
    std::string hint;
    if (auto s = suggestion(first->second, allowed)) {
      hint = fmt::format("; did you mean '{}'?", *s);
    } else if (!path.empty() && std::find(root_keys().begin(), root_keys().end(), first->second) !=
                                    root_keys().end()) {
      hint = "; top-level keys go before the first [table] header";
    }
    fail_at(first->first, "unknown key '{}' ({}: {}){}", join_path(path, first->second), lead,
            fmt::join(allowed, ", "), hint);
  }

  [[noreturn]] void wrong_type(const toml::node& node, const std::string& path,
                               std::string_view expected, std::string_view advice = {}) const {
    fail_at(line_of(node), "{}: expected {}, found {}{}", path, expected, type_name(node.type()),
            advice);
  }

  template <typename T>
  T require(std::optional<T> field, const toml::table& table, std::string_view path,
            std::string_view key, std::string_view example) const {
    if (!field) {
      fail_at(line_of(table), "missing required key '{}' (add it, e.g. {})", join_path(path, key),
              example);
    }
    return std::move(*field);
  }

  Field<double> number_node(const toml::node& node, std::string path,
                            bool allow_infinity = false) const {
    double v = 0.0;
    if (const auto* i = node.as_integer()) {
      v = static_cast<double>(i->get());
    } else if (const auto* f = node.as_floating_point()) {
      v = f->get();
    } else {
      wrong_type(node, path, "a number");
    }
    Field<double> field{v, line_of(node), std::move(path)};
    check(field, !std::isnan(v) && (allow_infinity || std::isfinite(v)), "must be a finite number");
    return field;
  }

  std::optional<Field<double>> number(const toml::table& table, std::string_view path,
                                      std::string_view key, bool allow_infinity = false) const {
    const toml::node* node = table.get(key);
    if (!node) return std::nullopt;
    return number_node(*node, join_path(path, key), allow_infinity);
  }

  Field<int> integer_node(const toml::node& node, std::string path) const {
    const auto* i = node.as_integer();
    if (!i) {
      if (node.is_floating_point()) {
        wrong_type(node, path, "an integer", " (write it without a decimal point or exponent)");
      }
      wrong_type(node, path, "an integer");
    }
    const std::int64_t v = i->get();
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
      fail_at(line_of(node), "{} = {}: out of range for an integer (at most {})", path, v,
              std::numeric_limits<int>::max());
    }
    return Field<int>{static_cast<int>(v), line_of(node), std::move(path)};
  }

  std::optional<Field<int>> integer(const toml::table& table, std::string_view path,
                                    std::string_view key) const {
    const toml::node* node = table.get(key);
    if (!node) return std::nullopt;
    return integer_node(*node, join_path(path, key));
  }

  std::optional<Field<bool>> boolean(const toml::table& table, std::string_view path,
                                     std::string_view key) const {
    const toml::node* node = table.get(key);
    if (!node) return std::nullopt;
    std::string p = join_path(path, key);
    const auto* b = node->as_boolean();
    if (!b) wrong_type(*node, p, "a boolean (true or false)");
    return Field<bool>{b->get(), line_of(*node), std::move(p)};
  }

  std::optional<Field<std::string>> string(const toml::table& table, std::string_view path,
                                           std::string_view key) const {
    const toml::node* node = table.get(key);
    if (!node) return std::nullopt;
    std::string p = join_path(path, key);
    const auto* s = node->as_string();
    if (!s) wrong_type(*node, p, "a string", " (put it in quotes)");
    return Field<std::string>{s->get(), line_of(*node), std::move(p)};
  }

  // A string that must be one of `allowed`.
  std::optional<Field<std::string>> choice(const toml::table& table, std::string_view path,
                                           std::string_view key, const Keys& allowed) const {
    auto field = string(table, path, key);
    if (field) {
      check(*field, std::find(allowed.begin(), allowed.end(), field->value) != allowed.end(),
            "expected one of: {}", fmt::join(allowed, ", "));
    }
    return field;
  }

  // A setting of schema/settings.toml, of its type and in its range: "must be <range> (<why>)".
  template <typename T>
  std::optional<Field<T>> setting(const toml::table& table, std::string_view path,
                                  const schema::Setting<T>& s) const {
    std::optional<Field<T>> field;
    if constexpr (std::is_same_v<T, bool>) {
      field = boolean(table, path, s.leaf);
    } else if constexpr (std::is_same_v<T, int>) {
      field = integer(table, path, s.leaf);
    } else {
      static_assert(std::is_same_v<T, double>,
                    "a choice is read by choice(), a string by string()");
      field = number(table, path, s.leaf);
    }
    if constexpr (!std::is_same_v<T, bool>) {
      if (field) {
        check(*field, s.admits(static_cast<double>(field->value)), "must be {}{}", s.expected,
              s.why.empty() ? std::string() : fmt::format(" ({})", s.why));
      }
    }
    return field;
  }

  // A choice of schema/settings.toml: one of its values.
  std::optional<Field<std::string>> choice(const toml::table& table, std::string_view path,
                                           const schema::Setting<std::string_view>& s) const {
    return choice(table, path, s.leaf, Keys(s.values.begin(), s.values.end()));
  }

  const toml::table* table(const toml::table& parent, std::string_view path,
                           std::string_view key) const {
    const toml::node* node = parent.get(key);
    if (!node) return nullptr;
    const auto* t = node->as_table();
    if (!t)
      wrong_type(*node, join_path(path, key), "a table",
                 fmt::format(" (write it as a [{}] section)", join_path(path, key)));
    return t;
  }

  // An array of tables: [[key]] blocks or key = [{...}, ...].
  std::vector<std::pair<const toml::table*, std::string>> tables(const toml::table& parent,
                                                                 std::string_view key) const {
    std::vector<std::pair<const toml::table*, std::string>> result;
    const toml::node* node = parent.get(key);
    if (!node) return result;
    const auto* array = node->as_array();
    if (!array) {
      wrong_type(*node, std::string(key), "an array of tables",
                 fmt::format(" (write each one as a [[{}]] block)", key));
    }
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::node& element = *array->get(i);
      std::string p = index_path(key, i);
      const auto* t = element.as_table();
      if (!t) wrong_type(element, p, "a table", fmt::format(" (write it as a [[{}]] block)", key));
      result.emplace_back(t, std::move(p));
    }
    return result;
  }

  // A vector of 2 or 3 finite components (2D or 3D).
  std::optional<Field<Eigen::VectorXd>> vector(const toml::table& table, std::string_view path,
                                               std::string_view key) const {
    const toml::node* node = table.get(key);
    if (!node) return std::nullopt;
    std::string p = join_path(path, key);
    const auto* array = node->as_array();
    if (!array) {
      wrong_type(*node, p, "an array of 2 or 3 numbers, e.g. [0.0, -1.0] or [0.0, 0.0, -1.0]");
    }
    const int n = static_cast<int>(array->size());
    if (n != 2 && n != 3) {
      fail_at(line_of(*node), "{}: expected 2 components [x, y] (2D) or 3 [x, y, z] (3D), found {}",
              p, array->size());
    }
    Eigen::VectorXd v(n);
    for (int c = 0; c < n; ++c) {
      v[c] = number_node(*array->get(static_cast<std::size_t>(c)),
                         index_path(p, static_cast<std::size_t>(c)))
                 .value;
    }
    return Field<Eigen::VectorXd>{std::move(v), line_of(*node), std::move(p)};
  }

  std::string read_name(const toml::table& root) const;
  std::filesystem::path read_mesh(const toml::table& root,
                                  const std::filesystem::path& scene_path) const;
  Material read_material(const toml::table& root) const;
  // Young's modulus, Poisson's ratio and density, all required.
  Material read_elastic(const toml::table& t, std::string_view path) const;
  GroupMaterial read_group_material(const toml::table& t, const std::string& path) const;
  // scene_path resolves a file selector; empty where the caller takes no file (loads).
  VertexSelector read_selector(const toml::table& table, const std::string& path,
                               const std::filesystem::path& scene_path) const;
  Box read_box(const toml::table& box, const std::string& path) const;
  std::vector<int> read_vertex_list(const toml::node& node, const std::string& path) const;
  Load read_load(const toml::table& table, const std::string& path) const;
  Damping read_damping(const toml::table& root) const;
  Integrator read_integrator(const toml::table& root) const;
  BasisSpec read_basis(const toml::table& root, const std::filesystem::path& scene_path,
                       std::size_t num_loads) const;
  Codegen read_codegen(const toml::table& root) const;
  void read_render(const toml::table& root, const std::filesystem::path& scene_path,
                   Scene& scene) const;

  std::string file_;
};

std::string Reader::read_name(const toml::table& root) const {
  auto name = require(string(root, "", "name"), root, "", "name", "name = \"cantilever\"");
  const NameProblem problem = check_cxx_name(name.value);
  check(name, problem != NameProblem::NotIdentifier,
        "must be a C++ identifier (letters, digits and _, not starting with a digit); it names "
        "the generated model");
  check(name, problem != NameProblem::Keyword, "is a C++ keyword; choose another name");
  check(name, problem != NameProblem::Reserved,
        "is reserved in C++ (contains __ or starts with _ and a capital); choose another name");
  check(name, problem == NameProblem::None, "{}; choose another name", name_problem_text(problem));
  return name.value;
}

std::filesystem::path Reader::read_mesh(const toml::table& root,
                                        const std::filesystem::path& scene_path) const {
  const toml::table* mesh = table(root, "", "mesh");
  if (!mesh) {
    fail_at(line_of(root),
            "missing required table [mesh] (add it, e.g. [mesh] file = \"beam.msh\")");
  }
  check_keys(*mesh, "mesh", keys_of(schema::scene_keys::mesh));
  auto file = require(string(*mesh, "mesh", "file"), *mesh, "mesh", "file", "file = \"beam.msh\"");
  check(file, !file.value.empty(), "must name a mesh file");
  return scene_path.parent_path() / file.value;
}

void Reader::read_render(const toml::table& root, const std::filesystem::path& scene_path,
                         Scene& scene) const {
  const toml::table* t = table(root, "", "render");
  if (!t) return;
  check_keys(*t, "render", keys_of(schema::scene_keys::render));
  auto file = require(string(*t, "render", "file"), *t, "render", "file", "file = \"bear.obj\"");
  check(file, !file.value.empty(), "must name an OBJ surface file");
  scene.render_file = scene_path.parent_path() / file.value;
  scene.render_line = file.line;
}

Material Reader::read_material(const toml::table& root) const {
  const toml::table* t = table(root, "", "material");
  if (!t) {
    // A mesh file may define the materials (Vega .veg); make_problem refuses the scene when its
    // mesh has none.
    Material m;
    m.given = false;
    return m;
  }
  const std::string_view p = "material";
  check_keys(*t, p, keys_of(schema::scene_keys::material));
  Material m = read_elastic(*t, p);
  if (auto plane = choice(*t, p, schema::material_plane)) {
    // Plane's enumerators are in the order of the schema's values (scene.hpp asserts it).
    m.plane = plane->value == schema::material_plane_values[0] ? Plane::Stress : Plane::Strain;
    m.plane_line = plane->line;
  }
  if (auto thickness = setting(*t, p, schema::material_thickness)) {
    m.thickness = thickness->value;
    m.thickness_line = thickness->line;
  }
  return m;
}

GroupMaterial Reader::read_group_material(const toml::table& t, const std::string& path) const {
  check_keys(t, path,
             {schema::materials_group.leaf, schema::material_youngs_modulus.leaf,
              schema::material_poisson_ratio.leaf, schema::material_density.leaf});
  GroupMaterial g;
  auto group = require(string(t, path, "group"), t, path, "group", "group = \"tip\"");
  check(group, !group.value.empty(), "must name an element group (volume group) of the mesh");
  g.group = group.value;
  g.line = group.line;
  g.material = read_elastic(t, path);
  return g;
}

Material Reader::read_elastic(const toml::table& t, std::string_view p) const {
  Material m;
  m.youngs_modulus = require(setting(t, p, schema::material_youngs_modulus), t, p, "youngs_modulus",
                             "youngs_modulus = 1.0e6")
                         .value;
  m.poisson_ratio = require(setting(t, p, schema::material_poisson_ratio), t, p, "poisson_ratio",
                            "poisson_ratio = 0.3")
                        .value;
  m.density =
      require(setting(t, p, schema::material_density), t, p, "density", "density = 1000.0").value;
  return m;
}

Box Reader::read_box(const toml::table& t, const std::string& path) const {
  check_keys(t, path, {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"});
  Box box;
  bool any = false;
  for (int axis = 0; axis < 3; ++axis) {
    const char name = "xyz"[axis];
    const std::string min_key = fmt::format("{}_min", name);
    const std::string max_key = fmt::format("{}_max", name);
    auto lo = number(t, path, min_key);
    auto hi = number(t, path, max_key);
    if (lo && hi) check(*hi, hi->value >= lo->value, "must be >= {} ({})", min_key, lo->value);
    if (lo) box.min[axis] = lo->value;
    if (hi) box.max[axis] = hi->value;
    any = any || lo || hi;
  }
  if (!any) {
    fail_at(
        line_of(t),
        "{}: an empty box; give at least one of x_min, x_max, y_min, y_max (z_min, z_max in 3D)",
        path);
  }
  return box;
}

std::vector<int> Reader::read_vertex_list(const toml::node& node, const std::string& path) const {
  const auto* array = node.as_array();
  if (!array) wrong_type(node, path, "an array of vertex indices, e.g. [0, 5, 9]");
  if (array->empty()) {
    fail_at(line_of(node), "{}: an empty list selects no vertex; list at least one index", path);
  }
  std::vector<int> vertices;
  vertices.reserve(array->size());
  for (std::size_t i = 0; i < array->size(); ++i) {
    auto v = integer_node(*array->get(i), index_path(path, i));
    check(v, v.value >= 0, "a vertex index must be >= 0 (indices are zero-based)");
    vertices.push_back(v.value);
  }
  return vertices;
}

VertexSelector Reader::read_selector(const toml::table& t, const std::string& path,
                                     const std::filesystem::path& scene_path) const {
  const bool files = !scene_path.empty();
  const Keys keys =
      files ? Keys{"box", "vertices", "group", "file"} : Keys{"box", "vertices", "group"};
  const std::string one_of = fmt::format("{}", fmt::join(keys, ", "));
  std::vector<std::pair<int, std::string_view>> given;  // (line, key)
  for (std::string_view key : keys) {
    if (const toml::node* node = t.get(key)) given.emplace_back(line_of(*node), key);
  }
  if (given.empty()) {
    fail_at(line_of(t), "{}: missing selector; give exactly one of {}", path, one_of);
  }
  std::sort(given.begin(), given.end());
  if (given.size() > 1) {
    fail_at(given[1].first, "{}: give exactly one of {} (found {} and {})", path, one_of,
            given[0].second, given[1].second);
  }
  VertexSelector sel;
  sel.line = given[0].first;
  const std::string_view key = given[0].second;
  const std::string p = join_path(path, key);
  if (key == "box") {
    sel.kind = VertexSelector::Kind::Box;
    sel.box = read_box(*table(t, path, "box"), p);
  } else if (key == "vertices") {
    sel.kind = VertexSelector::Kind::Vertices;
    sel.vertices = read_vertex_list(*t.get("vertices"), p);
  } else if (key == "file") {
    sel.kind = VertexSelector::Kind::File;
    auto file = *string(t, path, "file");
    check(file, !file.value.empty(), "must name a vertex list file (Vega FEM .bou)");
    check(file, std::filesystem::path(file.value).extension() == ".bou",
          "must be a Vega FEM .bou file (1-based vertex indices); other list formats are not "
          "read");
    sel.file = scene_path.parent_path() / file.value;
  } else {
    sel.kind = VertexSelector::Kind::Group;
    auto group = *string(t, path, "group");
    check(group, !group.value.empty(), "must name a physical group of the mesh");
    sel.group = group.value;
  }
  return sel;
}

Load Reader::read_load(const toml::table& t, const std::string& path) const {
  auto kind =
      require(choice(t, path, schema::loads_kind), t, path, "kind",
              fmt::format("kind = \"{}\" (or \"{}\")", kLoadKindNames[0],
                          fmt::join(kLoadKindNames.begin() + 1, kLoadKindNames.end(), "\", \"")));
  Load load;
  load.kind = *load_kind_from_name(kind.value);  // choice() admitted only the table's names
  const std::string_view value_key = load_value_key(load.kind);
  const std::string_view kind_key = schema::loads_kind.leaf;
  const std::string_view start_key = schema::loads_start.leaf, end_key = schema::loads_end.leaf;
  switch (load.kind) {
    case Load::Kind::Gravity:
      check_keys(t, path, {kind_key, value_key, start_key, end_key}, "a gravity load takes");
      break;
    case Load::Kind::Traction:
      check_keys(t, path, {kind_key, value_key, "box", "vertices", "group", start_key, end_key},
                 "a traction load takes");
      break;
    case Load::Kind::Point:
      check_keys(t, path, {kind_key, value_key, "box", "vertices", "group", start_key, end_key},
                 "a point load takes");
      break;
  }
  auto value = require(vector(t, path, value_key), t, path, value_key,
                       fmt::format("{} = [0.0, -1.0]", value_key));
  load.value = std::move(value.value);
  load.value_line = value.line;
  if (load.kind != Load::Kind::Gravity) load.where = read_selector(t, path, {});
  if (auto start = setting(t, path, schema::loads_start)) load.start = start->value;
  // end may be inf (never ends), so it is not admits()'s finite number.
  if (auto end = number(t, path, end_key, /*allow_infinity=*/true)) {
    check(*end, end->value >= load.start, "must be {} ({}); {}", schema::loads_end.expected,
          load.start, schema::loads_end.why);
    load.end = end->value;
  }
  return load;
}

Damping Reader::read_damping(const toml::table& root) const {
  Damping d;
  const toml::table* t = table(root, "", "damping");
  if (!t) return d;
  const std::string_view p = "damping";
  check_keys(*t, p, keys_of(schema::scene_keys::damping));
  if (auto mass = setting(*t, p, schema::damping_mass)) d.mass = mass->value;
  if (auto stiffness = setting(*t, p, schema::damping_stiffness)) d.stiffness = stiffness->value;
  return d;
}

Integrator Reader::read_integrator(const toml::table& root) const {
  Integrator in;
  const toml::table* t = table(root, "", "integrator");
  if (!t) return in;
  const std::string_view p = "integrator";
  check_keys(*t, p, keys_of(schema::scene_keys::integrator));
  const auto read = [&](const auto& s, auto& to) {
    if (auto field = setting(*t, p, s)) to = field->value;
  };
  const auto dt = setting(*t, p, schema::integrator_dt);
  if (dt) in.dt = dt->value;
  read(schema::integrator_steps, in.steps);
  read(schema::integrator_beta, in.beta);
  // Newmark's coefficients hold 1/(β dt²) (dt² for central differences): below the smallest
  // normal double it is infinite or zero, and every step ends as "diverged ... reduce dt".
  if (dt) {
    const double scale = (in.beta > 0.0 ? in.beta : 1.0) * in.dt * in.dt;
    check(*dt, scale >= std::numeric_limits<double>::min(),
          "too small for double precision: Newmark's {} = {:g} underflows (the smallest "
          "normal double is {:g}), so no step could move the body; use a dt above {:.1g} s",
          in.beta > 0.0 ? "beta dt^2" : "dt^2", scale, std::numeric_limits<double>::min(),
          std::sqrt(std::numeric_limits<double>::min() / (in.beta > 0.0 ? in.beta : 1.0)) * 10);
  }
  read(schema::integrator_gamma, in.gamma);
  read(schema::integrator_newton_iterations, in.newton_iterations);
  read(schema::integrator_tolerance, in.tolerance);
  read(schema::integrator_max_newton_iterations, in.max_newton_iterations);
  if (auto policy = choice(*t, p, schema::integrator_on_failure)) in.on_failure = policy->value;
  read(schema::integrator_retry_iterations, in.retry_iterations);
  read(schema::integrator_max_substeps, in.max_substeps);
  read(schema::integrator_energy_tolerance, in.energy_tolerance);
  return in;
}

BasisSpec Reader::read_basis(const toml::table& root, const std::filesystem::path& scene_path,
                             std::size_t num_loads) const {
  BasisSpec b;
  const toml::table* t = table(root, "", "basis");
  if (!t) return b;
  const std::string_view p = "basis";
  check_keys(*t, p, keys_of(schema::scene_keys::basis));
  auto modes = setting(*t, p, schema::basis_linear_modes);
  auto derivatives = setting(*t, p, schema::basis_modal_derivatives);
  auto size = setting(*t, p, schema::basis_size);
  auto load_vectors = setting(*t, p, schema::basis_load_vectors);
  auto kind = choice(*t, p, schema::basis_method);
  auto ritz = setting(*t, p, schema::basis_ritz_vectors);
  auto training = string(*t, p, schema::basis_training_scene.leaf);
  if (kind) b.kind = kind->value;
  if (auto file = string(*t, p, schema::basis_file.leaf)) {
    check(*file, !file->value.empty(), "must name a basis file");
    // A user basis replaces the generated one, so the keys that shape the generated one clash.
    std::vector<std::pair<int, std::string>> clashes;
    if (modes) clashes.emplace_back(modes->line, modes->path);
    if (derivatives) clashes.emplace_back(derivatives->line, derivatives->path);
    if (size) clashes.emplace_back(size->line, size->path);
    if (load_vectors) clashes.emplace_back(load_vectors->line, load_vectors->path);
    if (kind) clashes.emplace_back(kind->line, kind->path);
    if (ritz) clashes.emplace_back(ritz->line, ritz->path);
    if (training) clashes.emplace_back(training->line, training->path);
    if (!clashes.empty()) {
      std::sort(clashes.begin(), clashes.end());
      fail_at(clashes[0].first,
              "{}: not allowed together with basis.file (a user basis replaces the generated one "
              "and its columns give the size); remove one of them",
              clashes[0].second);
    }
    b.file = scene_path.parent_path() / file->value;
  }
  if (modes) b.linear_modes = modes->value;
  if (derivatives) b.modal_derivatives = derivatives->value;
  if (load_vectors) b.load_vectors = load_vectors->value;
  if (size) b.size = size->value;
  if (ritz) b.ritz_vectors = ritz->value;
  // Each kind's own keys, refused with another kind, which would ignore them.
  if (modes && b.kind != "modes")
    fail_at(modes->line, "{}: only for kind = \"modes\" (this basis is \"{}\"){}", modes->path,
            b.kind, b.kind == "ritz" ? "; the Ritz vectors' count is basis.ritz_vectors" : "");
  if (ritz && b.kind != "ritz")
    fail_at(ritz->line, "{}: only for kind = \"ritz\" (this basis is \"{}\"); remove it",
            ritz->path, b.kind);
  if (training) {
    check(*training, !training->value.empty(), "must name a scene file");
    if (b.kind != "pod")
      fail_at(training->line, "{}: only for kind = \"pod\" (this basis is \"{}\"); remove it",
              training->path, b.kind);
    b.training_scene = scene_path.parent_path() / training->value;
  } else if (b.kind == "pod" && !b.file) {
    fail_at(kind->line,
            "basis.kind = \"pod\" needs basis.training_scene, the scene whose full-space run "
            "gives the snapshots (another load or time window than this one); add it");
  }
  if (b.kind == "ritz" && load_vectors && load_vectors->value)
    fail_at(load_vectors->line,
            "{}: Ritz vectors start from the loads' static responses already; remove it",
            load_vectors->path);
  if (b.kind == "pod" && derivatives)
    fail_at(derivatives->line,
            "{}: a POD basis has no modal derivatives; remove it or use kind = \"modes\" or "
            "\"ritz\"",
            derivatives->path);
  if (b.kind == "ritz" && !b.file) {
    const long k = b.ritz_vectors;
    const long available = b.modal_derivatives ? k + k * (k + 1) / 2 : k;
    if (b.size > available) {
      const int line = size ? size->line : (ritz ? ritz->line : line_of(*t));
      fail_at(line,
              "basis.size = {}: more than the {} vectors that ritz_vectors = {} {} provides; "
              "lower size or raise ritz_vectors",
              b.size, available, k,
              b.modal_derivatives ? "with modal derivatives" : "without modal derivatives");
    }
  }
  if (b.kind == "modes" && !b.file) {
    // The basis is reduced from the linear modes and, optionally, their pairwise derivatives.
    const long m = b.linear_modes;
    const long loads = b.load_vectors ? static_cast<long>(num_loads) : 0;
    // With derivatives, each load vector brings its derivatives along the m modes too.
    const long available = b.modal_derivatives ? m + m * (m + 1) / 2 + loads * (1 + m) : m + loads;
    if (b.size > available) {
      const int line = size ? size->line : (modes ? modes->line : line_of(*t));
      fail_at(line,
              "basis.size = {}: more than the {} vectors that linear_modes = {} {}{} provides; "
              "lower size{}",
              b.size, available, m,
              b.modal_derivatives ? "with modal derivatives" : "without modal derivatives",
              loads > 0 ? fmt::format(" and {} load vector{}{}", loads, loads == 1 ? "" : "s",
                                      b.modal_derivatives ? " with their derivatives" : "")
                        : "",
              b.modal_derivatives ? " or raise linear_modes"
                                  : ", raise linear_modes or set modal_derivatives = true");
    }
  }
  if (auto ortho = setting(*t, p, schema::basis_orthonormalize)) b.orthonormalize = ortho->value;
  return b;
}

Codegen Reader::read_codegen(const toml::table& root) const {
  Codegen c;
  const toml::table* t = table(root, "", "codegen");
  if (!t) return c;
  const std::string_view p = "codegen";
  check_keys(*t, p, keys_of(schema::scene_keys::codegen));
  if (auto scalar = choice(*t, p, schema::codegen_scalar)) c.scalar = scalar->value;
  if (auto form = choice(*t, p, schema::codegen_form)) c.form = form->value;
  if (auto embed = setting(*t, p, schema::codegen_embed_mesh)) c.embed_mesh = embed->value;
  return c;
}

Scene Reader::read(const toml::table& root, const std::filesystem::path& scene_path) const {
  check_keys(root, "", root_keys());
  Scene scene;
  scene.file = scene_path;
  scene.name = read_name(root);
  scene.mesh_file = read_mesh(root, scene_path);
  read_render(root, scene_path, scene);
  scene.material = read_material(root);
  for (const auto& [t, path] : tables(root, "materials"))
    scene.group_materials.push_back(read_group_material(*t, path));
  for (const auto& [t, path] : tables(root, "constraints")) {
    check_keys(*t, path, {"box", "vertices", "group", "file"}, "a constraint takes one of");
    scene.constraints.push_back(read_selector(*t, path, scene_path));
  }
  for (const auto& [t, path] : tables(root, "loads")) scene.loads.push_back(read_load(*t, path));
  scene.damping = read_damping(root);
  scene.integrator = read_integrator(root);
  scene.basis = read_basis(root, scene_path, scene.loads.size());
  scene.codegen = read_codegen(root);
  return scene;
}

}  // namespace

Scene parse_scene(std::string_view text, const std::filesystem::path& file_for_messages) {
  const std::string file = file_for_messages.string();
  const std::string safe_text = toml_text_for_parser(text, file);
  toml::table root;
  try {
    root = toml::parse(safe_text, std::string_view{file});
  } catch (const toml::parse_error& e) {
    fail("{}:{}: malformed TOML: {} (column {}); see docs/scene_format.md", file,
         e.source().begin.line, e.description(), e.source().begin.column);
  }
  return Reader(file).read(root, file_for_messages);
}

Scene read_scene(const std::filesystem::path& file) {
  std::error_code ec;
  InputFile in;
  in.path = file;
  in.display = file.string();
  in.what = "scene file";
  in.fix = "pass the path of a scene.toml";
  in.limit = kMaxSceneBytes;
  in.text = true;
  in.looked_at = fmt::format("(looked for {})", std::filesystem::absolute(file, ec).string());
  return parse_scene(read_input_file(in), file);
}

}  // namespace stvkc
