#include "mesh/mesh_gmsh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "common/error.hpp"
#include "mesh/mesh_io.hpp"

namespace stvkc {
namespace {

constexpr int kPoint = 15, kLine = 1, kTriangle = 2, kTetrahedron = 4;

bool supported(int type) {
  return type == kPoint || type == kLine || type == kTriangle || type == kTetrahedron;
}
int nodes_per_element(int type) {
  return type == kPoint ? 1 : type == kLine ? 2 : type == kTriangle ? 3 : 4;
}
int element_dim(int type) {
  return type == kPoint ? 0 : type == kLine ? 1 : type == kTriangle ? 2 : 3;
}
// The volume types besides the 4-node tetrahedron: hexahedra, prisms, pyramids and the higher
// orders of all four (gmsh's numbering).
bool other_volume_type(int type) {
  static constexpr int kVolumes[] = {5, 6, 7, 11, 12, 13, 14, 17, 18, 19, 29, 30, 31, 92, 93};
  return std::find(std::begin(kVolumes), std::end(kVolumes), type) != std::end(kVolumes);
}

std::string type_name(int type) {
  static const std::map<int, std::string> names = {{3, "4-node quadrangle"},
                                                   {4, "4-node tetrahedron"},
                                                   {5, "8-node hexahedron"},
                                                   {6, "6-node prism"},
                                                   {7, "5-node pyramid"},
                                                   {8, "3-node second-order line"},
                                                   {9, "6-node second-order triangle"},
                                                   {10, "9-node second-order quadrangle"},
                                                   {11, "10-node second-order tetrahedron"},
                                                   {12, "27-node second-order hexahedron"},
                                                   {13, "18-node second-order prism"},
                                                   {14, "14-node second-order pyramid"},
                                                   {17, "20-node second-order hexahedron"},
                                                   {18, "15-node second-order prism"},
                                                   {19, "13-node second-order pyramid"},
                                                   {29, "20-node third-order tetrahedron"},
                                                   {16, "8-node second-order quadrangle"},
                                                   {20, "9-node third-order incomplete triangle"},
                                                   {21, "10-node third-order triangle"},
                                                   {26, "4-node third-order line"},
                                                   {27, "5-node fourth-order line"}};
  const auto it = names.find(type);
  return it == names.end() ? std::string("not a type stvkc knows") : it->second;
}

// Whitespace-separated tokens with the line each one is on; "a quoted name" is one token.
class Tokens {
 public:
  Tokens(std::string text, const std::string& name) : text_(std::move(text)), name_(name) {}

  const std::string& name() const { return name_; }
  int line() const { return token_line_; }
  // Whether the last token was the first one on its line.
  bool first_on_line() const { return first_on_line_; }
  void set_section(std::string section) {
    section_ = std::move(section);
    section_line_ = token_line_;
  }
  // The counts of a section are on its header line, the line of the last token read.
  int mark_header() { return section_line_ = token_line_; }

  std::optional<std::string_view> try_next() {
    first_on_line_ = pos_ == 0;
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') {
        ++line_;
        first_on_line_ = true;
      }
      ++pos_;
    }
    if (pos_ >= text_.size()) return std::nullopt;
    token_line_ = line_;
    const size_t begin = pos_;
    if (text_[pos_] == '"') {
      const size_t close = text_.find_first_of("\"\n", pos_ + 1);
      if (close == std::string::npos || text_[close] != '"')
        error(token_line_, "unterminated quoted name; close it with '\"'");
      pos_ = close + 1;
      return std::string_view(text_).substr(begin + 1, close - begin - 1);
    }
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return std::string_view(text_).substr(begin, pos_ - begin);
  }

  std::string_view next(std::string_view what) {
    const auto token = try_next();
    if (!token)
      error(token_line_, fmt::format("the file ends inside {} while reading {}; the file is "
                                     "truncated "
                                     "(re-save it from gmsh)",
                                     section_, what));
    return *token;
  }

  long long next_int(std::string_view what) {
    const std::string_view token = next(what);
    long long value = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size())
      error(token_line_, bad_token(what, "an integer", token));
    return value;
  }

  // A count or size: a non-negative integer that fits an int.
  int next_count(std::string_view what) {
    const long long value = next_int(what);
    if (value < 0 || value > 2'000'000'000)
      error(token_line_, fmt::format("{} in {} is {}, which is not a valid count; fix the file",
                                     what, section_, value));
    return static_cast<int>(value);
  }

  double next_double(std::string_view what) {
    std::string_view token = next(what);
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    double value = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size())
      error(token_line_, bad_token(what, "a number", token));
    return value;
  }

  // Reads the section's end marker; anything else means the counts in its header are wrong.
  void expect_end(std::string_view section, int header_line) {
    const std::string end = fmt::format("$End{}", section.substr(1));
    const auto token = try_next();
    if (!token)
      error(token_line_,
            fmt::format("the file ends before {}; the file is truncated (re-save it from "
                        "gmsh)",
                        end));
    if (*token != end)
      error(token_line_, fmt::format("expected {}, found '{}': the counts in the {} header "
                                     "(line {}) do not match what follows; fix the counts or "
                                     "re-save the file from gmsh",
                                     end, *token, section, header_line));
  }

  // Skips a section whose header was just read, up to its end marker line.
  void skip_section(std::string_view section) {
    const std::string end = fmt::format("$End{}", section.substr(1));
    const int header_line = token_line_;
    while (pos_ < text_.size()) {
      size_t eol = text_.find('\n', pos_);
      if (eol == std::string::npos) eol = text_.size();
      std::string_view line = std::string_view(text_).substr(pos_, eol - pos_);
      while (!line.empty() && is_space(line.back())) line.remove_suffix(1);
      while (!line.empty() && is_space(line.front())) line.remove_prefix(1);
      const bool found = line == end;
      if (found) token_line_ = line_;
      pos_ = eol;
      if (found) return;
      if (pos_ < text_.size()) {
        ++pos_;
        ++line_;
      }
    }
    error(header_line, fmt::format("section {} has no {}; the file is truncated (re-save it "
                                   "from gmsh)",
                                   section, end));
  }

  [[noreturn]] void error(int line, const std::string& message) const {
    fail("{}:{}: {}", name_, line, message);
  }

 private:
  std::string bad_token(std::string_view what, std::string_view kind,
                        std::string_view token) const {
    if (!token.empty() && token.front() == '$')
      return fmt::format(
          "{} ends at '{}' where {} was expected: the counts in its header (line "
          "{}) are larger than what follows; fix the counts or re-save the file "
          "from gmsh",
          section_, token, what, section_line_);
    return fmt::format("expected {} ({}) in {}, found '{}'", what, kind, section_, token);
  }

  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
  }

  std::string text_;
  std::string name_;
  std::string section_ = "the file";
  int section_line_ = 1;
  size_t pos_ = 0;
  int line_ = 1;
  int token_line_ = 1;
  bool first_on_line_ = true;
};

using GroupKey = std::pair<int, int>;   // (dimension, physical tag)
using EntityKey = std::pair<int, int>;  // (dimension, entity tag)

class GmshReader {
 public:
  GmshReader(std::string text, const std::string& name) : in_(std::move(text), name) {}

  Mesh read() {
    read_format();
    bool have_nodes = false, have_elements = false;
    while (const auto token = in_.try_next()) {
      const std::string section(*token);
      const int header_line = in_.line();
      if (section.empty() || section.front() != '$')
        in_.error(header_line, fmt::format("expected a section header such as $Nodes, found "
                                           "'{}'; the file is damaged (re-save it from gmsh)",
                                           section));
      in_.set_section(section);
      if (section == "$PhysicalNames") {
        read_physical_names();
      } else if (section == "$Entities" && version_ == 4) {
        read_entities();
        have_entities_ = true;
      } else if (section == "$PartitionedEntities") {
        in_.error(header_line,
                  "the mesh is partitioned, and stvkc reads whole meshes only: save the mesh "
                  "from gmsh before partitioning it");
      } else if (section == "$Nodes") {
        if (have_nodes)
          in_.error(header_line,
                    "the file has a second $Nodes section; stvkc reads one mesh "
                    "per file");
        version_ == 4 ? read_nodes_41() : read_nodes_22();
        have_nodes = true;
      } else if (section == "$Elements") {
        if (!have_nodes)
          in_.error(header_line, "$Elements comes before $Nodes; re-save the file from gmsh");
        if (have_elements)
          in_.error(header_line,
                    "the file has a second $Elements section; stvkc reads one mesh "
                    "per file");
        version_ == 4 ? read_elements_41() : read_elements_22();
        have_elements = true;
      } else {
        in_.skip_section(section);
      }
      in_.set_section("the file");
    }
    if (!have_nodes || !have_elements)
      fail("{}: the file has no {} section; save the mesh (not only the geometry) from gmsh",
           in_.name(), have_nodes ? "$Elements" : "$Nodes");
    if (version_ == 4 && !physical_names_.empty() && !have_entities_)
      fail(
          "{}: the file has $PhysicalNames but no $Entities, so its physical groups cannot be "
          "mapped to elements; re-save it from gmsh",
          in_.name());
    return finish();
  }

 private:
  void read_format() {
    const auto first = in_.try_next();
    if (!first) fail("{}: the file is empty; save the mesh from gmsh", in_.name());
    if (*first != "$MeshFormat")
      in_.error(in_.line(), fmt::format("the file starts with '{}', not $MeshFormat: it is not a "
                                        "gmsh file of format 2.2 or 4.1; re-save it from gmsh "
                                        "(File > Export, format msh 4.1 ASCII)",
                                        *first));
    in_.set_section("$MeshFormat");
    const std::string version(in_.next("the format version"));
    const int line = in_.line();
    const long long file_type = in_.next_int("the file type");
    if (file_type != 0)
      in_.error(line, fmt::format("the file is a binary gmsh file (file type {}); stvkc reads "
                                  "ASCII only: re-save it with Mesh.Binary = 0 (gmsh -bin 0)",
                                  file_type));
    in_.next_int("the data size");
    if (version == "4.1") {
      version_ = 4;
    } else if (version == "2.2" || version == "2.1" || version == "2" || version == "2.0") {
      version_ = 2;
    } else {
      in_.error(line, fmt::format("gmsh format {} is not supported; stvkc reads formats 2.2 and "
                                  "4.1: re-save the mesh with Mesh.MshFileVersion = 4.1",
                                  version));
    }
    in_.expect_end("$MeshFormat", line);
  }

  void read_physical_names() {
    const int count = in_.next_count("the number of physical names");
    const int header_line = in_.mark_header();
    for (int i = 0; i < count; ++i) {
      const int dim = static_cast<int>(in_.next_int("the physical group's dimension"));
      const int tag = static_cast<int>(in_.next_int("the physical tag"));
      const std::string name(in_.next("the physical group's name"));
      // The scene selects a group by name, over every dimension: a volume and a surface of one
      // name were merged into one vertex set (the whole volume clamped for a face's name).
      const int line = in_.line();
      const auto [first, fresh] = name_dims_.try_emplace(name, dim, line);
      if (!fresh && first->second.first != dim)
        in_.error(line, fmt::format("the physical group '{}' of dimension {} has the name of the "
                                    "dimension-{} group on line {}; the scene selects groups by "
                                    "name, so the two would be merged: give them different "
                                    "names in the .geo",
                                    name, dim, first->second.first, first->second.second));
      physical_names_[{dim, tag}] = name;
    }
    in_.expect_end("$PhysicalNames", header_line);
  }

  void read_entities() {
    int counts[4];
    const int header_line = in_.mark_header();
    for (int dim = 0; dim < 4; ++dim) counts[dim] = in_.next_count("the number of entities");
    for (int dim = 0; dim < 4; ++dim)
      for (int i = 0; i < counts[dim]; ++i) {
        const int tag = static_cast<int>(in_.next_int("the entity tag"));
        // A point has its position, other entities their bounding box.
        for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) in_.next_double("the entity's coordinates");
        const int num_physicals = in_.next_count("the number of physical tags");
        auto& physicals = entity_physicals_[{dim, tag}];
        for (int p = 0; p < num_physicals; ++p)
          physicals.push_back(static_cast<int>(in_.next_int("a physical tag")));
        if (dim > 0) {
          const int num_bounding = in_.next_count("the number of bounding entities");
          for (int b = 0; b < num_bounding; ++b) in_.next_int("a bounding entity tag");
        }
      }
    in_.expect_end("$Entities", header_line);
  }

  void add_node(long long tag, double x, double y, double z, int line) {
    const auto [it, inserted] = node_index_.emplace(tag, static_cast<int>(x_.size()));
    if (!inserted)
      in_.error(line, fmt::format("node {} appears twice (first on line {}); node tags must be "
                                  "unique: re-save the file from gmsh",
                                  tag, node_lines_[it->second]));
    for (double c : {x, y, z})
      if (!std::isfinite(c))
        in_.error(line,
                  fmt::format("node {} has a non-finite coordinate ({}); fix the mesh", tag, c));
    x_.push_back(x);
    y_.push_back(y);
    z_.push_back(z);
    node_lines_.push_back(line);
    node_tags_.push_back(tag);
  }

  void read_nodes_22() {
    const int count = in_.next_count("the number of nodes");
    const int header_line = in_.mark_header();
    for (int i = 0; i < count; ++i) {
      const long long tag = in_.next_int("a node tag");
      const int line = in_.line();
      const double x = in_.next_double("the node's x");
      const double y = in_.next_double("the node's y");
      const double z = in_.next_double("the node's z");
      add_node(tag, x, y, z, line);
    }
    in_.expect_end("$Nodes", header_line);
  }

  void read_nodes_41() {
    const int num_blocks = in_.next_count("the number of node blocks");
    const int header_line = in_.mark_header();
    const int num_nodes = in_.next_count("the number of nodes");
    in_.next_int("the smallest node tag");
    in_.next_int("the largest node tag");
    long long total = 0;
    for (int b = 0; b < num_blocks; ++b) {
      const int dim = static_cast<int>(in_.next_int("the node block's entity dimension"));
      const int block_line = in_.line();
      const int entity = static_cast<int>(in_.next_int("the node block's entity tag"));
      const long long parametric = in_.next_int("the node block's parametric flag");
      const int count = in_.next_count("the number of nodes in the block");
      total += count;
      if (total > num_nodes)
        in_.error(block_line, fmt::format("the node blocks hold more nodes than the {} the $Nodes "
                                          "header (line {}) announces; fix the counts or re-save "
                                          "the file from gmsh",
                                          num_nodes, header_line));
      // Grown tag by tag, not sized from the count: a damaged count must not allocate gigabytes.
      std::vector<long long> tags;
      for (int i = 0; i < count; ++i) tags.push_back(in_.next_int("a node tag"));
      const int extra = parametric != 0 ? std::min(dim, 3) : 0;  // u, v, w
      auto& block_nodes = entity_nodes_[{dim, entity}];
      for (int i = 0; i < count; ++i) {
        const double x = in_.next_double("the node's x");
        const int line = in_.line();
        const double y = in_.next_double("the node's y");
        const double z = in_.next_double("the node's z");
        for (int k = 0; k < extra; ++k) in_.next_double("the node's parametric coordinate");
        add_node(tags[i], x, y, z, line);
        block_nodes.push_back(static_cast<int>(x_.size()) - 1);
      }
    }
    if (total != num_nodes)
      in_.error(header_line, fmt::format("the $Nodes header announces {} nodes but its blocks "
                                         "hold {}; fix the counts or re-save the file from gmsh",
                                         num_nodes, total));
    in_.expect_end("$Nodes", header_line);
  }

  // Whether the nodes read so far span a volume (not one plane z = const): the mesh is 3D then,
  // whatever element types its surfaces have.
  bool nodes_span_a_volume() const {
    if (z_.empty()) return false;
    const auto [zmin, zmax] = std::minmax_element(z_.begin(), z_.end());
    const auto [xmin, xmax] = std::minmax_element(x_.begin(), x_.end());
    const auto [ymin, ymax] = std::minmax_element(y_.begin(), y_.end());
    const double extent = std::hypot(*xmax - *xmin, *ymax - *ymin);
    return *zmax - *zmin > 1e-12 * std::max({extent, std::abs(*zmin), std::abs(*zmax)});
  }

  // The advice follows the mesh's dimension (a quadrangle or 6-node triangle on the surface of a
  // tetrahedral mesh got the 2D advice), told by the element type or the nodes (read first).
  [[noreturn]] void unsupported_type(int line, int type, const std::string& which) {
    if (other_volume_type(type) || nodes_span_a_volume())
      in_.error(line, fmt::format("{} has gmsh type {} ({}); in 3D stvkc reads 4-node tetrahedra "
                                  "(type 4), with triangles (2), lines (1) and points (15) for "
                                  "physical groups: remesh the volume with first-order tetrahedra "
                                  "only (Mesh.ElementOrder = 1, no Recombine of its "
                                  "surfaces, no Recombine3DAll, no transfinite or extruded "
                                  "hexahedra and prisms)",
                                  which, type, type_name(type)));
    in_.error(line, fmt::format("{} has gmsh type {} ({}); stvkc reads 3-node triangles (type 2), "
                                "with lines (type 1) and points (type 15) for physical groups: "
                                "remesh with first-order triangles (Mesh.ElementOrder = 1, no "
                                "Recombine) in 2D",
                                which, type, type_name(type)));
  }

  // Reads the node tags of one element that started on this line, as mesh vertex indices.
  std::vector<int> read_element_nodes(long long element_tag, int type, int line) {
    const int n = nodes_per_element(type);
    std::vector<int> nodes(n);
    for (int a = 0; a < n; ++a) {
      const long long tag = in_.next_int("an element's node tag");
      if (in_.line() != line)
        in_.error(line, fmt::format("element {} has fewer than the {} node tags of gmsh type {}; "
                                    "fix the file or re-save it from gmsh",
                                    element_tag, n, type));
      const auto it = node_index_.find(tag);
      if (it == node_index_.end())
        in_.error(line, fmt::format("element {} refers to node {}, which is not in $Nodes; the "
                                    "file is inconsistent: re-save it from gmsh",
                                    element_tag, tag));
      nodes[a] = it->second;
    }
    return nodes;
  }

  // An element's first token must start a line: otherwise the previous element had too many.
  void check_element_starts_line(int line) {
    if (!in_.first_on_line())
      in_.error(line,
                "an element has more node tags than its type allows (or two elements share "
                "a line); fix the file or re-save it from gmsh");
  }

  // Keeps a triangle or tetrahedron (which of them are the elements is known once all are read);
  // returns its index among those of its type.
  int add_simplex(int type, const std::vector<int>& nodes, int line) {
    const bool tet = type == kTetrahedron;
    auto& simplices = tet ? tetrahedra_ : triangles_;
    simplices.push_back({nodes[0], nodes[1], nodes[2], tet ? nodes[3] : -1});
    (tet ? tetrahedron_lines_ : triangle_lines_).push_back(line);
    return static_cast<int>(simplices.size()) - 1;
  }

  void read_elements_22() {
    const int count = in_.next_count("the number of elements");
    const int header_line = in_.mark_header();
    // gmsh 2.2 repeats an element once per physical group it belongs to.
    struct Seen {
      int physical, index;
    };
    std::map<std::pair<std::array<int, 4>, int>, Seen> seen;  // (nodes, elementary) -> first
    for (int i = 0; i < count; ++i) {
      const long long tag = in_.next_int("an element tag");
      const int line = in_.line();
      check_element_starts_line(line);
      const int type = static_cast<int>(in_.next_int("the element type"));
      if (!supported(type)) unsupported_type(line, type, fmt::format("element {}", tag));
      const int num_tags = in_.next_count("the number of element tags");
      std::vector<long long> tags;  // grown, not sized from a possibly damaged count
      for (int t = 0; t < num_tags; ++t) tags.push_back(in_.next_int("an element tag"));
      const int physical = num_tags >= 1 ? static_cast<int>(tags[0]) : 0;
      const int elementary = num_tags >= 2 ? static_cast<int>(tags[1]) : 0;
      const auto nodes = read_element_nodes(tag, type, line);
      if (physical != 0) {
        auto& group = group_nodes_[{element_dim(type), physical}];
        group.insert(group.end(), nodes.begin(), nodes.end());
      }
      if (type != kTriangle && type != kTetrahedron) continue;
      const auto key = std::make_pair(
          std::array<int, 4>{nodes[0], nodes[1], nodes[2], type == kTetrahedron ? nodes[3] : -1},
          elementary);
      const auto [it, inserted] = seen.emplace(key, Seen{physical, 0});
      if (inserted || it->second.physical == physical)
        it->second.index = add_simplex(type, nodes, line);
      if (physical != 0)
        group_simplices_[{element_dim(type), physical}].push_back(it->second.index);
    }
    in_.expect_end("$Elements", header_line);
  }

  void read_elements_41() {
    const int num_blocks = in_.next_count("the number of element blocks");
    const int header_line = in_.mark_header();
    const int num_elements = in_.next_count("the number of elements");
    in_.next_int("the smallest element tag");
    in_.next_int("the largest element tag");
    long long total = 0;
    for (int b = 0; b < num_blocks; ++b) {
      const int dim = static_cast<int>(in_.next_int("the element block's entity dimension"));
      const int block_line = in_.line();
      const int entity = static_cast<int>(in_.next_int("the element block's entity tag"));
      const int type = static_cast<int>(in_.next_int("the element type"));
      const int count = in_.next_count("the number of elements in the block");
      if (!supported(type))
        unsupported_type(block_line, type, fmt::format("the element block of entity {}", entity));
      total += count;
      if (total > num_elements)
        in_.error(block_line, fmt::format("the element blocks hold more elements than the {} the "
                                          "$Elements header (line {}) announces; fix the counts "
                                          "or re-save the file from gmsh",
                                          num_elements, header_line));
      auto& block_nodes = entity_nodes_[{dim, entity}];
      auto& block_simplices = entity_simplices_[{dim, entity}];
      for (int i = 0; i < count; ++i) {
        const long long tag = in_.next_int("an element tag");
        const int line = in_.line();
        check_element_starts_line(line);
        const auto nodes = read_element_nodes(tag, type, line);
        block_nodes.insert(block_nodes.end(), nodes.begin(), nodes.end());
        if (type == kTriangle || type == kTetrahedron)
          block_simplices.push_back(add_simplex(type, nodes, line));
      }
    }
    if (total != num_elements)
      in_.error(header_line, fmt::format("the $Elements header announces {} elements but its "
                                         "blocks hold {}; fix the counts or re-save the file from "
                                         "gmsh",
                                         num_elements, total));
    in_.expect_end("$Elements", header_line);
  }

  // The nodes must lie in one plane z = const; returns nothing, fails otherwise.
  void check_planar() const {
    if (x_.empty()) return;
    double extent = 0, zmax = 0;
    const auto [xmin, xmax] = std::minmax_element(x_.begin(), x_.end());
    const auto [ymin, ymax] = std::minmax_element(y_.begin(), y_.end());
    extent = std::hypot(*xmax - *xmin, *ymax - *ymin);
    for (double z : z_) zmax = std::max(zmax, std::abs(z));
    const double tolerance = 1e-12 * std::max(extent, zmax);
    for (size_t i = 0; i < z_.size(); ++i)
      if (std::abs(z_[i] - z_[0]) > tolerance)
        in_.error(node_lines_[i],
                  fmt::format("node {} has z = {} but node {} (line {}) has z = {}; a mesh of "
                              "triangles is 2D, so every node must lie in one plane z = const: "
                              "mesh the geometry in the xy plane (or, for a 3D body, its volume "
                              "with tetrahedra)",
                              node_tags_[i], z_[i], node_tags_[0], node_lines_[0], z_[0]));
  }

  // Any tetrahedron makes the mesh 3D: its elements are the tetrahedra, and triangles, like
  // lines and points, only bring their vertices to physical groups.
  Mesh finish() {
    Mesh mesh;
    mesh.dim = tetrahedra_.empty() ? 2 : 3;
    const int dim = mesh.dim;
    if (dim == 2) check_planar();
    mesh.source = in_.name();
    const int nv = static_cast<int>(x_.size());
    mesh.vertices.resize(dim, nv);
    for (int v = 0; v < nv; ++v) {
      mesh.vertices(0, v) = x_[v];
      mesh.vertices(1, v) = y_[v];
      if (dim == 3) mesh.vertices(2, v) = z_[v];
    }
    const auto& simplices = dim == 3 ? tetrahedra_ : triangles_;
    const int ne = static_cast<int>(simplices.size());
    mesh.elements.resize(dim + 1, ne);
    for (int e = 0; e < ne; ++e)
      for (int a = 0; a <= dim; ++a) mesh.elements(a, e) = simplices[e][a];
    mesh.element_lines = dim == 3 ? tetrahedron_lines_ : triangle_lines_;

    // In 4.1 the elements carry their entity; entities carry the physical tags.
    for (const auto& [entity, physicals] : entity_physicals_) {
      const auto nodes = entity_nodes_.find(entity);
      const auto simplices = entity_simplices_.find(entity);
      for (int physical : physicals) {
        auto& group = group_nodes_[{entity.first, physical}];
        if (nodes != entity_nodes_.end())
          group.insert(group.end(), nodes->second.begin(), nodes->second.end());
        if (simplices != entity_simplices_.end()) {
          auto& elements = group_simplices_[{entity.first, physical}];
          elements.insert(elements.end(), simplices->second.begin(), simplices->second.end());
        }
      }
    }
    for (const auto& [key, name] : physical_names_) group_nodes_[key];

    std::map<int, std::set<int>> dims_of_tag;
    for (const auto& [key, nodes] : group_nodes_) dims_of_tag[key.second].insert(key.first);
    const auto group_name = [&](const GroupKey& key) {
      const auto named = physical_names_.find(key);
      return named != physical_names_.end() ? named->second
             : dims_of_tag[key.second].size() > 1
                 ? fmt::format("physical_{}_dim{}", key.second, key.first)
                 : fmt::format("physical_{}", key.second);
    };
    for (auto& [key, nodes] : group_nodes_) {
      auto& group = mesh.groups[group_name(key)];
      group.insert(group.end(), nodes.begin(), nodes.end());
      // Groups of the mesh's own dimension are element sets too (a named one may be empty).
      if (key.first == dim) {
        auto& elements = mesh.element_groups[group_name(key)];
        const auto simplices = group_simplices_.find(key);
        if (simplices != group_simplices_.end())
          elements.insert(elements.end(), simplices->second.begin(), simplices->second.end());
      }
    }
    for (auto* groups : {&mesh.groups, &mesh.element_groups})
      for (auto& [name, group] : *groups) {
        std::sort(group.begin(), group.end());
        group.erase(std::unique(group.begin(), group.end()), group.end());
      }
    return mesh;
  }

  Tokens in_;
  int version_ = 4;
  bool have_entities_ = false;
  std::map<GroupKey, std::string> physical_names_;
  std::map<std::string, std::pair<int, int>> name_dims_;  // name → (dimension, line) first seen
  std::map<EntityKey, std::vector<int>> entity_physicals_;
  std::map<EntityKey, std::vector<int>> entity_nodes_;  // 4.1: nodes of the entity's blocks
  std::map<GroupKey, std::vector<int>> group_nodes_;
  // Indices among the triangles or tetrahedra: of each 4.1 entity's blocks, of each group.
  std::map<EntityKey, std::vector<int>> entity_simplices_;
  std::map<GroupKey, std::vector<int>> group_simplices_;
  std::unordered_map<long long, int> node_index_;
  std::vector<double> x_, y_, z_;
  std::vector<int> node_lines_;
  std::vector<long long> node_tags_;
  std::vector<std::array<int, 4>> triangles_, tetrahedra_;  // a triangle's 4th vertex is -1
  std::vector<int> triangle_lines_, tetrahedron_lines_;
};

}  // namespace

Mesh read_gmsh(const std::filesystem::path& file, const std::string& display_name) {
  return parse_gmsh(read_mesh_text(file, display_name), display_name);
}

Mesh parse_gmsh(std::string text, const std::string& display_name) {
  return GmshReader(std::move(text), display_name).read();
}

}  // namespace stvkc
