#pragma once
// One setting of schema/settings.toml as the C++ readers see it (docs/schema.md). The instances,
// one per setting, are generated into schema/settings.hpp by schema/gen_schema.py at configure
// time; the renderer reads the same file, so both sides check one declaration.
#include <algorithm>
#include <cmath>
#include <span>
#include <string_view>

namespace stvkc::schema {

// One end of a range; `open` excludes the value itself (> rather than >=).
struct Bound {
  bool set = false;
  double value = 0.0;
  bool open = false;
};

// A key that holds a table, an array or a vector: a name, checked by the reader's structure.
struct Key {
  std::string_view key;
  std::string_view leaf;
};

template <typename T>
struct Setting {
  std::string_view key;   // "integrator.dt", "loads[].kind"
  std::string_view leaf;  // the key inside its table: "dt", "kind"
  Bound lo, hi;
  bool power_of_two = false;
  // Bounded by another key of the same table ("start" for loads[].end, "r" for a model's
  // basis.load_vectors): the caller passes its value to admits().
  std::string_view lo_key, hi_key;
  std::string_view expected;                 // the range in words, as stvkc_render.schema words it
  std::string_view why;                      // what the value means, for messages
  std::span<const std::string_view> values;  // a choice's allowed values
  T default_value{};
  bool optional = false;  // a model key that files written before it lack (the default applies)
  int since = 1;          // the model format version that added it

  constexpr bool admits(double v, double bound = NAN) const {
    if (!std::isfinite(v)) return false;
    if (lo.set && (lo.open ? v <= lo.value : v < lo.value)) return false;
    if (hi.set && (hi.open ? v >= hi.value : v > hi.value)) return false;
    if (!lo_key.empty() && !std::isnan(bound) && v < bound) return false;
    if (!hi_key.empty() && !std::isnan(bound) && v > bound) return false;
    if (power_of_two) {
      const auto n = static_cast<long long>(v);
      if (n <= 0 || (n & (n - 1)) != 0) return false;
    }
    return true;
  }
  constexpr bool admits(std::string_view v) const {
    return std::find(values.begin(), values.end(), v) != values.end();
  }
};

}  // namespace stvkc::schema
