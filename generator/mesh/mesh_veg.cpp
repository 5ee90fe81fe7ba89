#include "mesh/mesh_veg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/error.hpp"
#include "common/input_file.hpp"
#include "common/warning.hpp"
#include "common/work_limits.hpp"
#include "mesh/text_lines.hpp"

namespace stvkc {
namespace {

constexpr std::string_view kAllElements = "allElements";

// One data line of the .veg text with its includes in place, and the file it is in.
struct VegLine {
  const TextLines* file;
  const TextLine* line;
  size_t size() const { return line->tokens.size(); }
  std::string_view operator[](size_t k) const { return line->tokens[k]; }
  [[noreturn]] void error(const std::string& message) const { file->error(line->number, message); }
  std::string where() const { return fmt::format("{}:{}", file->name(), line->number); }
};

std::string upper(std::string_view token) {
  std::string s(token);
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// The text of a .veg file and of everything it includes, as one sequence of lines.
class VegText {
 public:
  VegText(const std::filesystem::path& file, const std::string& display_name) {
    load(file, display_name, nullptr);
  }

  const std::vector<VegLine>& lines() const { return lines_; }
  const std::vector<std::filesystem::path>& paths() const { return paths_; }
  const std::string& root_name() const { return files_.front()->name(); }

 private:
  void load(const std::filesystem::path& file, const std::string& name, const VegLine* from) {
    std::error_code ec;
    const auto canonical = std::filesystem::weakly_canonical(file, ec);
    const auto key = ec ? file.lexically_normal() : canonical;
    if (from) {
      if (std::find(chain_.begin(), chain_.end(), key) != chain_.end())
        from->error(
            fmt::format("*INCLUDE {} includes a file that is already being read (the "
                        "includes form a cycle, which never ends); remove the *INCLUDE",
                        (*from)[1]));
      if (static_cast<int>(chain_.size()) > kMaxIncludeDepth)
        from->error(
            fmt::format("*INCLUDE nests deeper than {} files; include the files from "
                        "fewer levels",
                        kMaxIncludeDepth));
    }
    try {
      files_.push_back(std::make_unique<TextLines>(file, name, /*commas=*/true));
    } catch (const Error& e) {
      if (!from) throw;
      fail("{} (included at {})", e.what(), from->where());
    }
    paths_.push_back(file);
    const TextLines& text = *files_.back();
    // Every file counts its real buffer, at least 1 KiB (for its lines and tokens), so that a fan
    // of includes of tiny files is bounded by the same limit (a million files at the default)
    // rather than only by the time it takes. Counting the text alone missed the 64 KiB spare
    // buffer each file kept then: 6 GB for a fan within the limit.
    bytes_ += std::max<std::uintmax_t>(text.buffer_bytes(), 1024);
    const std::uintmax_t limit = input_limit(kMaxMeshBytes);
    if (bytes_ > limit)
      fail(
          "{}: the .veg file and its includes hold {} bytes so far (each file's buffer counted, "
          "at least 1 KiB), more than the limit of {} for a mesh; set {} to read a larger mesh",
          name, bytes_, limit, kMaxInputSetting);
    chain_.push_back(key);
    for (const TextLine& line : text.lines()) {
      const VegLine here{&text, &line};
      if (upper(here[0]) != "*INCLUDE") {
        lines_.push_back(here);
        continue;
      }
      if (here.size() != 2)
        here.error("expected '*INCLUDE <file>' (one file name, no spaces or commas)");
      const std::filesystem::path included(here[1]);
      const std::filesystem::path at =
          included.is_absolute() ? included : file.parent_path() / included;
      const std::string shown =
          included.is_absolute() ? included.string()
                                 : (std::filesystem::path(name).parent_path() / included).string();
      load(at, shown, &here);
    }
    chain_.pop_back();
  }

  std::vector<std::unique_ptr<TextLines>> files_;
  std::vector<std::filesystem::path> paths_;
  std::vector<std::filesystem::path> chain_;  // the files being read, outermost first
  std::vector<VegLine> lines_;
  std::uintmax_t bytes_ = 0;
};

struct VegSet {
  VegLine header;
  std::vector<std::pair<long long, VegLine>> elements;  // 1-based, where each is written
};

struct VegRegion {
  VegLine line;
  std::string set, material;
};

class VegReader {
 public:
  VegReader(const std::filesystem::path& file, const std::string& display_name)
      : text_(file, display_name), lines_(text_.lines()) {}

  Mesh read() {
    while (next_ < lines_.size()) {
      const VegLine& line = lines_[next_++];
      const std::string keyword = upper(line[0]);
      // These keywords stand alone on their line (their data follows on the next ones): a
      // `*VERTICES junk` was read as *VERTICES.
      if ((keyword == "*VERTICES" || keyword == "*ELEMENTS" || keyword == "*REGION") &&
          line.size() != 1)
        line.error(
            fmt::format("{} stands alone on its line, found '{}' after it; put the "
                        "section's data on the lines that follow",
                        line[0], line[1]));
      if (keyword == "*VERTICES") {
        read_vertices(line);
      } else if (keyword == "*ELEMENTS") {
        read_elements(line);
      } else if (keyword == "*MATERIAL") {
        read_material(line);
      } else if (keyword == "*SET") {
        read_set(line);
      } else if (keyword == "*REGION") {
        while (!at_keyword()) {
          const VegLine& region = lines_[next_++];
          if (region.size() != 2)
            region.error(fmt::format("expected '<set>, <material>' in *REGION, found {} fields",
                                     region.size()));
          regions_.push_back({region, std::string(region[0]), std::string(region[1])});
        }
      } else if (keyword.starts_with('*')) {
        line.error(
            fmt::format("section {} is not one stvkc reads; it reads *VERTICES, *ELEMENTS, "
                        "*MATERIAL, *SET, *REGION and *INCLUDE: remove the section",
                        line[0]));
      } else {
        line.error(
            fmt::format("expected a section keyword such as *VERTICES, found '{}': the "
                        "counts of the section before do not match its data, or the line "
                        "is stray; fix the file",
                        line[0]));
      }
    }
    return finish();
  }

 private:
  bool at_keyword() const { return next_ >= lines_.size() || lines_[next_][0].starts_with('*'); }

  // The data line after a keyword line (a header or the element type), or an error.
  const VegLine& line_after(const VegLine& keyword, std::string_view what) {
    if (at_keyword())
      keyword.error(fmt::format("{} must be followed by {}, found {}; fix the file", keyword[0],
                                what,
                                next_ < lines_.size() ? fmt::format("'{}'", lines_[next_][0])
                                                      : std::string("the end of the file")));
    return lines_[next_++];
  }

  // Checks that `count` data lines follow (before any allocation sized by it), then that the
  // section ends after them; returns the index of the first.
  size_t records(const VegLine& header, int count, std::string_view what) {
    const size_t first = next_;
    for (int have = 0; have < count; ++have, ++next_)
      if (at_keyword()) {
        const VegLine& last = lines_[next_ - 1];
        if (next_ >= lines_.size())
          last.error(
              fmt::format("the file ends after {} of the {} {} the header ({}) announces; "
                          "the file is truncated or the count is wrong",
                          have, count, what, header.where()));
        lines_[next_].error(
            fmt::format("{} comes after {} of the {} {} the header ({}) "
                        "announces; the file is truncated or the count is wrong",
                        lines_[next_][0], have, count, what, header.where()));
      }
    if (!at_keyword())
      lines_[next_].error(
          fmt::format("more {} than the {} the header ({}) announces; fix the "
                      "count",
                      what, count, header.where()));
    return first;
  }

  // Record i (0-based) of a section whose records start at `first`: `fields` tokens, numbered
  // i + 1 in its first.
  const VegLine& record(size_t first, int i, const VegLine& header, size_t fields,
                        std::string_view layout, std::string_view what,
                        std::string_view whats) const {
    const VegLine& line = lines_[first + i];
    if (line.size() != fields)
      line.error(fmt::format("expected {} fields ({}), found {}; fix the line or the header ({})",
                             fields, layout, line.size(), header.where()));
    const long long index = line.file->integer(*line.line, 0, fmt::format("the {} number", what));
    if (index != i + 1)
      line.error(
          fmt::format("{} number {} where {} was expected; Vega numbers {} consecutively "
                      "from 1",
                      what, index, i + 1, whats));
    return line;
  }

  void read_vertices(const VegLine& keyword) {
    if (have_vertices_) keyword.error("a second *VERTICES section; a .veg file holds one mesh");
    const VegLine& header = line_after(keyword, "the header '<count> 3 0 0'");
    const int count = header.file->count(*header.line, 0, "the number of vertices");
    const int dim = header.size() > 1 ? header.file->count(*header.line, 1, "the dimension") : 3;
    if (dim != 3)
      header.error(fmt::format("the dimension is {}; a Vega mesh is 3D, so it must be 3", dim));
    if (count == 0) header.error("the header announces 0 vertices; write the vertices");
    const size_t first = records(header, count, "vertices");
    vertices_.resize(3, count);
    static const char* const kAxes[] = {"x", "y", "z"};
    for (int v = 0; v < count; ++v) {
      const VegLine& line = record(first, v, header, 4, "index, x, y, z", "vertex", "vertices");
      for (int k = 0; k < 3; ++k) {
        const double c =
            line.file->number(*line.line, 1 + k, fmt::format("the {} coordinate", kAxes[k]));
        if (!std::isfinite(c))
          line.error(
              fmt::format("vertex {} has a non-finite coordinate ({}); fix the mesh", v + 1, c));
        vertices_(k, v) = c;
      }
    }
    have_vertices_ = true;
  }

  void read_elements(const VegLine& keyword) {
    if (have_elements_) keyword.error("a second *ELEMENTS section; a .veg file holds one mesh");
    if (!have_vertices_)
      keyword.error("*ELEMENTS comes before *VERTICES; Vega files list the vertices first");
    const VegLine& type = line_after(keyword, "the element type (TET)");
    const std::string kind = upper(type[0]);
    if (kind == "CUBIC")
      type.error(
          "the elements are CUBIC (8-vertex hexahedra); stvkc reads tetrahedra (TET): "
          "tetrahedralize the mesh (Vega's own tools, gmsh or TetGen) and write it as TET");
    if (kind != "TET" || type.size() != 1)
      type.error(
          fmt::format("expected the element type TET after *ELEMENTS, found '{}'; stvkc "
                      "reads Vega's 4-vertex tetrahedra",
                      type[0]));
    const VegLine& header = line_after(type, "the header '<count> 4 0'");
    const int count = header.file->count(*header.line, 0, "the number of elements");
    const int per_element =
        header.size() > 1 ? header.file->count(*header.line, 1, "the vertices per element") : 4;
    if (per_element != 4)
      header.error(fmt::format("the elements have {} vertices; a TET element has 4", per_element));
    if (count == 0) header.error("the header announces 0 elements; write the tetrahedra");
    const size_t first = records(header, count, "elements");
    elements_.resize(4, count);
    element_lines_.resize(count);
    for (int e = 0; e < count; ++e) {
      const VegLine& line =
          record(first, e, header, 5, "index and 4 vertices", "element", "elements");
      for (int a = 0; a < 4; ++a) {
        const long long v = line.file->integer(*line.line, 1 + a, "a vertex number");
        if (v < 1 || v > vertices_.cols())
          line.error(
              fmt::format("element {} refers to vertex {}, but the vertices are numbered "
                          "1 to {}; fix the mesh",
                          e + 1, v, vertices_.cols()));
        elements_(a, e) = static_cast<int>(v - 1);
      }
      element_lines_[e] = line.line->number;
    }
    elements_file_ = header.file;
    have_elements_ = true;
  }

  void read_material(const VegLine& keyword) {
    if (keyword.size() != 2)
      keyword.error("expected '*MATERIAL <name>' (one name without spaces or commas)");
    const std::string name(keyword[1]);
    const VegLine& line = line_after(keyword, "the material's 'ENU, density, E, nu' line");
    const std::string kind = upper(line[0]);
    if (kind != "ENU")
      line.error(
          fmt::format("material '{}' is of kind {}; stvkc simulates St. Venant-Kirchhoff "
                      "materials, written in Vega as 'ENU, <density>, <E>, <nu>': write it "
                      "so, or give the scene a [material]",
                      name, line[0]));
    if (line.size() != 4)
      line.error(fmt::format("expected 'ENU, <density>, <E>, <nu>', found {} fields", line.size()));
    MeshMaterial material;
    material.name = name;
    material.density = line.file->number(*line.line, 1, "the density");
    material.youngs_modulus = line.file->number(*line.line, 2, "Young's modulus E");
    material.poisson_ratio = line.file->number(*line.line, 3, "Poisson's ratio nu");
    material.line = line.line->number;
    if (!(material.density > 0) || !std::isfinite(material.density))
      line.error(
          fmt::format("material '{}' has density {}; it must be positive", name, material.density));
    if (!(material.youngs_modulus > 0) || !std::isfinite(material.youngs_modulus))
      line.error(fmt::format("material '{}' has Young's modulus {}; it must be positive", name,
                             material.youngs_modulus));
    if (!(material.poisson_ratio > -1 && material.poisson_ratio < 0.5))
      line.error(fmt::format("material '{}' has Poisson's ratio {}; it must lie in (-1, 0.5)", name,
                             material.poisson_ratio));
    const auto [it, inserted] = material_index_.emplace(name, static_cast<int>(materials_.size()));
    if (!inserted)
      keyword.error(fmt::format("material '{}' is defined twice (first at {}); rename one", name,
                                material_lines_[it->second].where()));
    materials_.push_back(material);
    material_lines_.push_back(line);
    if (!at_keyword())
      lines_[next_].error(
          fmt::format("unexpected data after material '{}' (line {}); a "
                      "*MATERIAL has one line",
                      name, material.line));
  }

  void read_set(const VegLine& keyword) {
    if (keyword.size() != 2)
      keyword.error("expected '*SET <name>' (one name without spaces or commas)");
    const std::string name(keyword[1]);
    if (name == kAllElements)
      keyword.error("allElements is Vega's built-in set of every element; name the set otherwise");
    const auto [it, inserted] = sets_.try_emplace(name, VegSet{keyword, {}});
    if (!inserted)
      keyword.error(fmt::format("set '{}' is defined twice (first at {}); rename one", name,
                                it->second.header.where()));
    while (!at_keyword()) {
      const VegLine& line = lines_[next_++];
      for (size_t k = 0; k < line.size(); ++k)
        it->second.elements.emplace_back(line.file->integer(*line.line, k, "an element number"),
                                         line);
    }
  }

  Mesh finish() {
    if (!have_vertices_ || !have_elements_)
      fail("{}: the file has no {} section; write the mesh (Vega's *VERTICES and *ELEMENTS)",
           text_.root_name(), have_vertices_ ? "*ELEMENTS" : "*VERTICES");
    Mesh mesh;
    mesh.dim = 3;
    mesh.vertices = std::move(vertices_);
    mesh.elements = std::move(elements_);
    mesh.element_lines = std::move(element_lines_);
    mesh.source = elements_file_->name();
    const int ne = mesh.num_elements();
    for (const auto& [name, set] : sets_) {
      auto& elements = mesh.element_groups[name];
      for (const auto& [e, line] : set.elements) {
        if (e < 1 || e > ne)
          line.error(
              fmt::format("set '{}' lists element {}, but the elements are numbered 1 to "
                          "{}; fix the set",
                          name, e, ne));
        elements.push_back(static_cast<int>(e - 1));
      }
      std::sort(elements.begin(), elements.end());
      elements.erase(std::unique(elements.begin(), elements.end()), elements.end());
      auto& vertices = mesh.groups[name];
      for (int e : elements)
        for (int a = 0; a < 4; ++a) vertices.push_back(mesh.elements(a, e));
      std::sort(vertices.begin(), vertices.end());
      vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    }
    assign_materials(mesh);
    return mesh;
  }

  void assign_materials(Mesh& mesh) const {
    const int ne = mesh.num_elements();
    if (materials_.empty() && regions_.empty()) return;
    mesh.materials = materials_;
    if (regions_.empty()) {
      if (materials_.size() > 1)
        warn(
            "{}: the file defines {} materials but no *REGION, so every element gets the first, "
            "'{}' ({}), as Vega does; add a *REGION to give the others elements",
            text_.root_name(), materials_.size(), materials_[0].name, material_lines_[0].where());
      mesh.element_material.assign(ne, 0);
      return;
    }
    std::vector<int> material(ne, -1);
    for (const VegRegion& region : regions_) {
      const auto m = material_index_.find(region.material);
      if (m == material_index_.end())
        region.line.error(
            fmt::format("*REGION names material '{}', which no *MATERIAL "
                        "defines; define it or fix the name",
                        region.material));
      if (region.set == kAllElements) {
        std::fill(material.begin(), material.end(), m->second);
        continue;
      }
      const auto s = mesh.element_groups.find(region.set);
      if (s == mesh.element_groups.end())
        region.line.error(
            fmt::format("*REGION names set '{}', which no *SET defines (nor is it "
                        "allElements); define it or fix the name",
                        region.set));
      for (int e : s->second) material[e] = m->second;
    }
    for (int e = 0; e < ne; ++e)
      if (material[e] < 0)
        fail(
            "{}:{}: element {} is in no *REGION's set, so it has no material; add it to a set "
            "with a region, or start the regions with 'allElements, <material>'",
            mesh.source, mesh.element_lines[e], e + 1);
    mesh.element_material = std::move(material);
  }

  VegText text_;
  const std::vector<VegLine>& lines_;
  size_t next_ = 0;
  bool have_vertices_ = false, have_elements_ = false;
  Eigen::MatrixXd vertices_;
  Eigen::MatrixXi elements_;
  std::vector<int> element_lines_;
  const TextLines* elements_file_ = nullptr;
  std::vector<MeshMaterial> materials_;
  // Where each material is defined: an included file's line is cited with that file's name (the
  // warning above cited the including file with the included one's line number).
  std::vector<VegLine> material_lines_;
  std::map<std::string, int> material_index_;
  std::map<std::string, VegSet> sets_;
  std::vector<VegRegion> regions_;
};

}  // namespace

Mesh read_veg(const std::filesystem::path& file, const std::string& display_name) {
  return VegReader(file, display_name).read();
}

std::vector<std::filesystem::path> veg_files(const std::filesystem::path& file) {
  try {
    return VegText(file, file.string()).paths();
  } catch (const Error&) {
    return {file};
  }
}

}  // namespace stvkc
