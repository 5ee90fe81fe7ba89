#include "model/laid_out_tables.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>

#include "common/atomic_file.hpp"
#include "common/pairs.hpp"
#include "stvk/surface.hpp"

namespace stvkc {

static_assert(std::endian::native == std::endian::little,
              "layout files are little-endian; add byte swapping for this machine");

namespace {

// Pads the table's numbers to the end of a row of `length` that started at `start`.
void pad_to(LaidOutTable& t, std::size_t start, int length) {
  t.numbers.resize(start + static_cast<std::size_t>(length), 0.0);
}

template <class T>
void append_bytes(std::string& out, const std::vector<T>& v) {
  const std::size_t at = out.size();
  out.resize(at + v.size() * sizeof(T));
  if (!v.empty()) std::memcpy(out.data() + at, v.data(), v.size() * sizeof(T));
}

}  // namespace

LaidOutTables lay_out_tables(const ReducedModel& m, int scalar_bytes, stvk::C4Layout layout) {
  LaidOutTables out{stvk::TableShape{m.r, 64 / scalar_bytes}, layout, {}, {}, {}};
  const stvk::TableShape& shape = out.shape;
  out.k0.rows.push_back({stvk::RowTag{}, shape.pairs(), shape.pairs_padded()});
  shape.for_each_pair([&](int i, int j) { out.k0.numbers.push_back(m.K0(i, j)); });
  pad_to(out.k0, 0, shape.pairs_padded());
  shape.for_each_c3t_row([&](const stvk::Row& row) {
    out.c3t.rows.push_back(row);
    const std::size_t start = out.c3t.numbers.size();
    for (int n = 0; n < row.count; ++n) out.c3t.numbers.push_back(m.C3(n, row.tag.i));
    pad_to(out.c3t, start, row.length);
  });
  out.c4.numbers.reserve(static_cast<std::size_t>(shape.c4_size(layout)));
  shape.for_each_c4_row(layout, [&](const stvk::Row& row) {
    out.c4.rows.push_back(row);
    const std::size_t start = out.c4.numbers.size();
    for (int n = 0; n < row.count; ++n) {
      const stvk::C4Entry e = stvk::TableShape::c4_entry(layout, row.tag, n);
      const double c = m.C4[packed_index(e.p, e.s)];
      out.c4.numbers.push_back(e.halved ? c / 2 : c);
    }
    pad_to(out.c4, start, row.length);
  });
  return out;
}

std::vector<int> surface_triangles(const ReducedModel& m) {
  if (m.dim != 3) return {};
  return stvk::boundary_surface<3>(m.elements.data(), static_cast<int>(m.elements.cols())).facets;
}

std::optional<stvk::C4Layout> parse_c4_layout(std::string_view name) {
  for (std::size_t k = 0; k < stvk::kC4LayoutNames.size(); ++k)
    if (stvk::kC4LayoutNames[k] == name) return static_cast<stvk::C4Layout>(k);
  return std::nullopt;
}

// One line of JSON, then little-endian arrays: per table its rows as int32 (i, j, k, count,
// length) and its numbers as float64; then the surface triangles as int32.
void write_layout_file(const std::filesystem::path& path, const ReducedModel& model,
                       int scalar_bytes, std::optional<stvk::C4Layout> layout) {
  std::string tables, payload;
  if (layout) {
    const LaidOutTables t = lay_out_tables(model, scalar_bytes, *layout);
    const std::pair<const char*, const LaidOutTable*> named[] = {
        {"k0", &t.k0}, {"c3t", &t.c3t}, {"c4", &t.c4}};
    for (const auto& [name, table] : named) {
      std::vector<std::int32_t> rows;
      rows.reserve(table->rows.size() * 5);
      for (const stvk::Row& r : table->rows)
        rows.insert(rows.end(), {r.tag.i, r.tag.j, r.tag.k, r.count, r.length});
      append_bytes(payload, rows);
      append_bytes(payload, table->numbers);
      tables +=
          fmt::format(R"({}{{"name": "{}", "rows": {}, "numbers": {}}})",
                      tables.empty() ? "" : ", ", name, table->rows.size(), table->numbers.size());
    }
  }
  const std::vector<int> surface = surface_triangles(model);
  append_bytes(payload, std::vector<std::int32_t>(surface.begin(), surface.end()));
  const std::string header = fmt::format(
      R"({{"format": "stvkc layout", "version": 1, "r": {}, "block": {}, "c4_layout": "{}", )"
      R"("tables": [{}], "surface_triangles": {}}})"
      "\n",
      model.r, 64 / scalar_bytes, layout ? stvk::c4_layout_name(*layout) : "", tables,
      surface.size() / 3);
  write_file_atomically(path, header + payload, "layout file");
}

}  // namespace stvkc
