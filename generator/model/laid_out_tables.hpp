#pragma once
// A model's coefficient tables laid out for stvk::TableKernel (stvk/table_layout.hpp, the one
// definition of the layout) and the boundary triangles of its tetrahedra (stvk/surface.hpp): what
// the renderer formats, in a file `stvkc layout` writes (docs/runtime_and_codegen.md has its
// format). The numbers stay doubles; the renderer rounds them to the model's scalar.
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "reduced/reduced_model.hpp"
#include "stvk/table_layout.hpp"

namespace stvkc {

struct LaidOutTable {
  std::vector<stvk::Row> rows;
  std::vector<double> numbers;  // the rows one after the other, padding included
};

struct LaidOutTables {
  stvk::TableShape shape;
  stvk::C4Layout layout;
  LaidOutTable k0, c3t, c4;
};

// scalar_bytes: sizeof the generated code's Scalar (4 or 8), which sets the cache-line block.
LaidOutTables lay_out_tables(const ReducedModel& model, int scalar_bytes, stvk::C4Layout layout);

// The outward boundary triangles of a 3D model's tetrahedra, flattened; empty in 2D.
std::vector<int> surface_triangles(const ReducedModel& model);

// "full" → C4Layout::full, ...; nullopt for another name.
std::optional<stvk::C4Layout> parse_c4_layout(std::string_view name);

// The layout file: with a layout, the tables; always the surface triangles.
void write_layout_file(const std::filesystem::path& path, const ReducedModel& model,
                       int scalar_bytes, std::optional<stvk::C4Layout> layout);

}  // namespace stvkc
