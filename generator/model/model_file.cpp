#include "model/model_file.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <utility>

#include "common/atomic_file.hpp"
#include "common/cxx_name.hpp"
#include "common/error.hpp"
#include "common/input_file.hpp"
#include "common/pairs.hpp"
#include "common/sha256.hpp"
#include "model/model_physics_check.hpp"
#include "scene/scene.hpp"
#include "schema/settings.hpp"

namespace stvkc {

static_assert(std::endian::native == std::endian::little,
              "model payloads are little-endian; add byte swapping for this machine");

using Json = nlohmann::ordered_json;

namespace {

constexpr size_t kAlign = 64;
const std::string kUnsealed(64, '0');

// Where the quoted header_sha256 value `value` is in `text`, if it is there exactly once.
std::optional<size_t> digest_position(const std::string& text, const std::string& value) {
  const std::string quoted = '"' + value + '"';
  const size_t at = text.find(quoted);
  if (at == std::string::npos || text.find(quoted, at + 1) != std::string::npos)
    return std::nullopt;
  return at + 1;
}

class PayloadWriter {
 public:
  void add_f64(Json& dir, const std::string& name, const double* data, long rows, long cols) {
    add(dir, name, "f64", data, rows, cols, sizeof(double));
  }
  void add_i32(Json& dir, const std::string& name, const std::vector<int32_t>& v, long rows,
               long cols) {
    add(dir, name, "i32", v.data(), rows, cols, sizeof(int32_t));
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void add(Json& dir, const std::string& name, const char* dtype, const void* data, long rows,
           long cols, size_t width) {
    bytes_.resize((bytes_.size() + kAlign - 1) / kAlign * kAlign, '\0');
    dir[name] = {{"offset", bytes_.size()}, {"dtype", dtype}, {"shape", {rows, cols}}};
    const size_t n = static_cast<size_t>(rows) * static_cast<size_t>(cols) * width;
    bytes_.append(static_cast<const char*>(data), n);
  }
  std::string bytes_;
};

// Row-major copy of an Eigen (column-major) matrix.
std::vector<double> row_major(const Eigen::MatrixXd& m) {
  std::vector<double> v(static_cast<size_t>(m.size()));
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      v.data(), m.rows(), m.cols()) = m;
  return v;
}

Json number_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

}  // namespace

void write_model(const ReducedModel& m, const std::filesystem::path& header) {
  const int r = m.r, P = m.num_pairs();
  Json arrays = Json::object();
  PayloadWriter w;
  const auto K0 = row_major(m.K0);
  w.add_f64(arrays, "K0", K0.data(), r, r);
  const auto C3 = row_major(m.C3);
  w.add_f64(arrays, "C3", C3.data(), P, r);
  w.add_f64(arrays, "C4", m.C4.data(), 1, static_cast<long>(m.C4.size()));
  if (!m.mass_identity) {
    const auto M = row_major(m.M);
    w.add_f64(arrays, "M", M.data(), r, r);
  }
  Json loads = Json::array();
  for (size_t k = 0; k < m.loads.size(); ++k) {
    const std::string name = fmt::format("load_{}", k);
    w.add_f64(arrays, name, m.loads[k].force.data(), 1, r);
    loads.push_back({{"kind", load_kind_name(m.loads[k].kind)},
                     {"start", m.loads[k].start},
                     {"end", number_or_null(m.loads[k].end)},
                     {"array", name}});
  }
  const auto U = row_major(m.U);
  w.add_f64(arrays, "U", U.data(), m.U.rows(), r);
  const auto X = row_major(m.rest_positions.transpose());
  w.add_f64(arrays, "rest_positions", X.data(), m.rest_positions.cols(), m.dim);
  std::vector<int32_t> el(static_cast<size_t>(m.elements.size()));
  Eigen::Map<Eigen::Matrix<int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      el.data(), m.elements.cols(), m.elements.rows()) = m.elements.transpose().cast<int32_t>();
  w.add_i32(arrays, "elements", el, m.elements.cols(), m.elements.rows());
  const std::vector<int32_t> fixed(m.fixed_dofs.begin(), m.fixed_dofs.end());
  w.add_i32(arrays, "fixed_dofs", fixed, 1, static_cast<long>(fixed.size()));
  if (m.has_render()) {
    const long nr = m.render_rest_positions.cols(), nt = m.render_triangles.cols();
    const auto Ur = row_major(m.U_render);
    w.add_f64(arrays, "U_render", Ur.data(), 3 * nr, r);
    const auto Xr = row_major(m.render_rest_positions.transpose());
    w.add_f64(arrays, "render_rest_positions", Xr.data(), nr, 3);
    const std::vector<int32_t> tri(m.render_triangles.data(),
                                   m.render_triangles.data() + m.render_triangles.size());
    w.add_i32(arrays, "render_triangles", tri, nt, 3);
  }

  std::filesystem::path payload = header;
  payload.replace_extension(".bin");
  Json j;
  j["format"] = std::string(schema::kModelFormat);
  j["format_version"] = schema::kModelFormatVersion;
  j["name"] = m.name;
  j["dim"] = m.dim;
  j["r"] = r;
  j["scene"] = m.provenance.scene;
  j["mass_identity"] = m.mass_identity;
  j["damping"] = {{"mass", m.damping.mass}, {"stiffness", m.damping.stiffness}};
  j["integrator"] = {{"dt", m.integrator.dt},
                     {"steps", m.integrator.steps},
                     {"beta", m.integrator.beta},
                     {"gamma", m.integrator.gamma},
                     {"newton_iterations", m.integrator.newton_iterations},
                     {"on_failure", m.integrator.on_failure},
                     {"retry_iterations", m.integrator.retry_iterations},
                     {"max_substeps", m.integrator.max_substeps},
                     {"energy_tolerance", m.integrator.energy_tolerance}};
  j["codegen"] = {
      {"scalar", m.codegen.scalar}, {"form", m.codegen.form}, {"embed_mesh", m.codegen.embed_mesh}};
  j["loads"] = loads;
  Json freqs = Json::array();
  for (double f : m.basis.frequencies_hz) freqs.push_back(f);
  j["basis"] = {{"kind", m.basis.kind},
                {"linear_modes", m.basis.linear_modes},
                {"modal_derivatives", m.basis.modal_derivatives},
                {"size", m.basis.size},
                {"load_vectors", m.basis.load_vectors},
                {"frequencies_hz", freqs}};
  j["mesh"] = {{"num_vertices", m.rest_positions.cols()},
               {"num_elements", m.elements.cols()},
               {"num_fixed_dofs", m.fixed_dofs.size()}};
  if (m.has_render())
    j["render"] = {{"num_vertices", m.render_rest_positions.cols()},
                   {"num_triangles", m.render_triangles.cols()}};
  Json inputs = Json::array();
  for (const InputRecord& f : m.provenance.inputs)
    inputs.push_back({{"file", f.path.generic_string()}, {"what", f.what}, {"sha256", f.sha256}});
  j["provenance"] = {{"tool", "stvkc"},
                     {"tool_version", m.provenance.tool_version},
                     {"scene_sha256", m.provenance.scene_sha256},
                     {"mesh_sha256", m.provenance.mesh_sha256},
                     {"mesh_file", m.provenance.mesh_file},
                     {"inputs", inputs}};
  j["payload"] = {{"file", payload.filename().string()},
                  {"bytes", w.bytes().size()},
                  {"sha256", sha256_hex(w.bytes())},
                  {"arrays", arrays}};
  j["header_sha256"] = kUnsealed;

  if (header.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(header.parent_path(), ec);
    if (ec) fail("{}: cannot create the folder: {}", header.parent_path().string(), ec.message());
  }
  // Both written in full before either is renamed into place, the payload first: a failure
  // leaves the earlier model whole, and a reader never meets a new header with an old payload.
  // Under the folder's lock, so two precomputes into one name end with one run's pair.
  AtomicFile bin(payload, "model payload"), out(header, "model header");
  bin.write(w.bytes());
  out.write(seal_model_header(j.dump(2) + '\n'));
  bin.close();
  out.close();
  commit_together({&bin, &out});
}

namespace {

// The checks are docs/model_format.md's "What both readers check", in that order; the renderer's
// reader (generator/render/stvkc_render/model_file.py) applies the same ones and
// tests/model_contract requires both to give the same verdict on every corrupted file.
class ModelReader {
 public:
  explicit ModelReader(const std::filesystem::path& header) : file_(header.string()) {
    InputFile in;
    in.path = header;
    in.display = file_;
    in.what = "model file";
    in.fix = "run stvkc precompute SCENE -o NAME.json first";
    in.limit = kMaxModelHeaderBytes;
    in.shapes_model = false;  // a cut model keeps the provenance of the one it was cut from
    const std::string text = read_input_file(in);
    try {
      // A container that starts at parser depth d nests d + 1 deep (the root object is 1).
      const Json::parser_callback_t depth_limit = [this](int depth, Json::parse_event_t event,
                                                         Json&) {
        const bool opens =
            event == Json::parse_event_t::object_start || event == Json::parse_event_t::array_start;
        if (opens && depth + 1 > schema::kMaxHeaderDepth)
          fail("{}: the header nests deeper than {} levels; it is not a model header", file_,
               schema::kMaxHeaderDepth);
        return true;
      };
      j_ = Json::parse(text, depth_limit);
    } catch (const nlohmann::json::parse_error& e) {
      fail("{}: not a valid model header (JSON error at byte {}); re-run stvkc precompute", file_,
           e.byte);
    } catch (const nlohmann::json::exception& e) {  // e.g. a number too large for a double
      fail("{}: not a valid model header ({}); re-run stvkc precompute", file_, e.what());
    }
    if (!j_.is_object() || !j_.contains("format") ||
        j_["format"] != std::string(schema::kModelFormat))
      fail("{}: not an stvkc model file (no \"format\": \"{}\")", file_, schema::kModelFormat);
    version_ = get<int>(j_, "format_version");
    const int version = version_;
    const auto& versions = schema::kModelVersionsRead;
    if (std::find(versions.begin(), versions.end(), version) == versions.end())
      fail(
          "{}: model format version {}, but this stvkc reads versions {}; re-run stvkc "
          "precompute with this version",
          file_, version,
          fmt::format("{} and {}", fmt::join(versions.begin(), versions.end() - 1, ", "),
                      versions.back()));
    if (version < schema::header_sha256.since)
      fmt::print(stderr,
                 "stvkc: warning: {}: model format version {} has no header digest, so edits to "
                 "its header go unnoticed; re-run stvkc precompute to write version {}\n",
                 file_, version, schema::kModelFormatVersion);
    else
      check_header_digest(text);
  }

  // The payload's SHA-256 does not cover the header: swapping two arrays' offsets, or a load's
  // array, passed every check and ran with a wrong answer. header_sha256 covers the header text.
  void check_header_digest(const std::string& text) const {
    const auto value = get<std::string>(j_, "header_sha256");
    const bool hex =
        value.size() == 64 && value.find_first_not_of("0123456789abcdef") == std::string::npos;
    const auto at = hex ? digest_position(text, value) : std::nullopt;
    if (!at)
      fail(
          "{}: key 'header_sha256' is '{}', expected the 64 lowercase hex digits written by "
          "stvkc precompute; re-run it",
          file_, value);
    std::string unsealed = text;
    unsealed.replace(*at, 64, kUnsealed);
    if (sha256_hex(unsealed) != value)
      fail(
          "{}: the header does not match its header_sha256; it was edited after stvkc "
          "precompute wrote it: re-run stvkc precompute",
          file_);
  }

  const Json& root() const { return j_; }
  int version() const { return version_; }

  template <typename T>
  T get(const Json& obj, const char* key) const {
    return as<T>(at(obj, key));
  }
  template <typename T>
  T as(const Json& v) const {
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      // nlohmann would truncate a float (and a float beyond T's range is undefined behaviour).
      const bool fits = v.is_number_unsigned()  ? std::in_range<T>(v.get<std::uint64_t>())
                        : v.is_number_integer() ? std::in_range<T>(v.get<std::int64_t>())
                                                : false;
      if (!fits)
        fail("{}: key '{}' has the wrong type ({} {}); expected an integer from {} to {}", file_,
             path_to(v), v.type_name(), v.dump(), std::numeric_limits<T>::min(),
             std::numeric_limits<T>::max());
    }
    try {
      return v.get<T>();
    } catch (const nlohmann::json::exception&) {
      fail("{}: key '{}' has the wrong type ({})", file_, path_to(v), v.type_name());
    }
  }
  // A setting of schema/settings.toml, of its type and in its range; an optional one that the
  // file lacks is its default. `bound` is the value of the setting's lo_key or hi_key sibling.
  template <typename T>
  T read(const Json& obj, const schema::Setting<T>& s, double bound = NAN) const {
    const std::string key(s.leaf);
    if (s.optional && obj.is_object() && !obj.contains(key)) return s.default_value;
    const T v = get<T>(obj, key.c_str());
    if constexpr (std::is_same_v<T, int>) {
      if (!s.admits(v, bound))
        fail("{}: key '{}' = {}, expected {}{}", file_, path_to(obj[key]), v,
             s.power_of_two ? "" : "an integer ", s.expected);
    } else if constexpr (std::is_same_v<T, double>) {
      if (!s.admits(v, bound))
        fail("{}: key '{}' = {}, expected a finite number {}", file_, path_to(obj[key]), v,
             s.expected);
    }
    return v;
  }
  std::string read(const Json& obj, const schema::Setting<std::string_view>& s) const {
    const std::string key(s.leaf);
    if (s.optional && obj.is_object() && !obj.contains(key)) return std::string(s.default_value);
    return s.values.empty() ? get<std::string>(obj, key.c_str())
                            : choice(obj, key.c_str(), s.values);
  }

  std::string choice(const Json& obj, const char* key,
                     std::initializer_list<std::string_view> allowed) const {
    return choice<std::initializer_list<std::string_view>>(obj, key, allowed);
  }
  template <class Names>
  std::string choice(const Json& obj, const char* key, const Names& allowed) const {
    std::string v = get<std::string>(obj, key);
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end())
      fail("{}: key '{}' is '{}', expected one of {}", file_, path_to(obj[key]), v,
           fmt::join(allowed, ", "));
    return v;
  }
  const Json& at(const Json& obj, const char* key) const {
    if (!obj.is_object())
      fail("{}: key '{}' has the wrong type ({}); expected an object with '{}'", file_,
           path_to(obj), obj.type_name(), key);
    if (!obj.contains(key)) {
      const std::string parent = path_to(obj);
      fail("{}: missing key '{}{}{}'", file_, parent, parent.empty() ? "" : ".", key);
    }
    return obj[key];
  }
  const Json& object(const Json& obj, const char* key) const {
    const Json& v = at(obj, key);
    if (!v.is_object())
      fail("{}: key '{}' has the wrong type ({}); expected an object", file_, path_to(v),
           v.type_name());
    return v;
  }
  const Json& array(const Json& obj, const char* key) const {
    const Json& v = at(obj, key);
    if (!v.is_array())
      fail("{}: key '{}' has the wrong type ({}); expected an array", file_, path_to(v),
           v.type_name());
    return v;
  }

  // The payload beside the header, its size and SHA-256, and its array directory: every entry
  // inside the payload, aligned, and no two overlapping (a hand-edited offset could otherwise
  // make two arrays share bytes and still pass every per-array check).
  void read_payload(const std::filesystem::path& header) {
    const Json& payload = object(j_, "payload");
    const auto name = get<std::string>(payload, "file");
    if (name.empty() || name == "." || name == ".." ||
        name.find_first_of(std::string_view("/\0", 2)) != std::string::npos)
      fail("{}: payload.file '{}' must be a file name beside the header; re-run stvkc precompute",
           file_, name);
    const auto expected = get<std::uint64_t>(payload, "bytes");
    const auto sha = get<std::string>(payload, "sha256");
    arrays_ = &object(payload, "arrays");
    const std::filesystem::path bin = header.parent_path() / name;
    InputFile in;
    in.path = bin;
    in.display = bin.string();
    in.what = "model payload";
    in.fix = fmt::format("keep it beside {} (payload.file names it)", file_);
    in.limit = kMaxModelPayloadBytes;
    in.shapes_model = false;
    // Before reading: a payload far larger than the header says is refused without loading it.
    std::error_code ec;
    if (const auto size = std::filesystem::file_size(bin, ec);
        !ec && size != expected && size <= input_limit(in.limit))
      fail(
          "{}: the payload has {} bytes but the header says {}; the file is truncated or was "
          "replaced: re-run stvkc precompute",
          bin.string(), size, expected);
    bytes_ = read_input_file(in);
    if (bytes_.size() != expected)
      fail(
          "{}: the payload has {} bytes but the header says {}; the file is truncated or was "
          "replaced: re-run stvkc precompute",
          bin.string(), bytes_.size(), expected);
    if (sha256_hex(bytes_) != sha)
      fail(
          "{}: the payload does not match the SHA-256 in {}; it was edited or corrupted: re-run "
          "stvkc precompute",
          bin.string(), file_);

    struct Extent {
      size_t begin, end;
      std::string name;
    };
    std::vector<Extent> extents;
    for (const auto& item : arrays_->items()) {
      const Json& a = item.value();
      if (!a.is_object())
        fail("{}: array '{}' is {}, not an object with offset, dtype and shape", file_, item.key(),
             a.type_name());
      const auto offset = get<std::uint64_t>(a, "offset");
      const std::string dtype = read(a, schema::payload_arrays_dtype);
      const Json& s = array(a, "shape");
      std::vector<long> shape;
      for (const Json& extent : s) shape.push_back(as<long>(extent));
      if (shape.size() != 2 || shape[0] < 0 || shape[1] < 0)
        fail("{}: key '{}' is {}, expected [rows, cols]", file_, path_to(s), s.dump());
      if (offset % kAlign != 0)
        fail("{}: key '{}' = {} is not a multiple of {}", file_, path_to(a["offset"]), offset,
             kAlign);
      const size_t width = dtype == "f64" ? sizeof(double) : sizeof(int32_t);
      // Bounds without overflow: rows × cols × width could wrap around for absurd shapes.
      const auto rows = static_cast<size_t>(shape[0]), cols = static_cast<size_t>(shape[1]);
      const size_t fit = offset <= bytes_.size() ? (bytes_.size() - offset) / width : 0;
      if (offset > bytes_.size() || (cols > 0 && rows > fit / cols))
        fail("{}: array '{}' runs past the end of the payload", file_, item.key());
      const size_t size = rows * cols * width;
      if (size > 0) extents.push_back({offset, offset + size, item.key()});
      layout_[item.key()] = {dtype, shape[0], shape[1], offset};
    }
    std::sort(extents.begin(), extents.end(),
              [](const Extent& a, const Extent& b) { return a.begin < b.begin; });
    for (size_t k = 1; k < extents.size(); ++k)
      if (extents[k].begin < extents[k - 1].end)
        fail("{}: arrays '{}' and '{}' overlap in the payload; re-run stvkc precompute", file_,
             extents[k - 1].name, extents[k].name);
  }

  // An array with the expected shape, as a column-major Eigen matrix.
  Eigen::MatrixXd f64(const std::string& name, long rows, long cols) const {
    const char* data = locate(name, "f64", rows, cols);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(rows, cols);
    std::memcpy(m.data(), data, static_cast<size_t>(rows * cols) * sizeof(double));
    return m;
  }
  Eigen::MatrixXi i32(const std::string& name, long rows, long cols) const {
    const char* data = locate(name, "i32", rows, cols);
    Eigen::Matrix<int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(rows, cols);
    std::memcpy(m.data(), data, static_cast<size_t>(rows * cols) * sizeof(int32_t));
    return m.cast<int>();
  }

  // Every f64 array of the directory, also those this reader does not use: a NaN anywhere means
  // the precompute diverged or the file was edited.
  void check_finite() const {
    for (const auto& [name, a] : layout_) {
      if (a.dtype != "f64") continue;
      const char* p = bytes_.data() + a.offset;
      for (long k = 0; k < a.rows * a.cols; ++k) {
        double x;
        std::memcpy(&x, p + static_cast<size_t>(k) * sizeof x, sizeof x);
        if (!std::isfinite(x))
          fail("{}: array '{}' has non-finite values (entry {}); re-run stvkc precompute", file_,
               name, k);
      }
    }
  }

 private:
  struct Layout {
    std::string dtype;
    long rows = 0, cols = 0;
    size_t offset = 0;
  };

  const char* locate(const std::string& name, const char* dtype, long rows, long cols) const {
    const auto it = layout_.find(name);
    if (it == layout_.end()) fail("{}: the payload has no array '{}'", file_, name);
    const Layout& a = it->second;
    if (a.dtype != dtype) fail("{}: array '{}' should be {}, not {}", file_, name, dtype, a.dtype);
    if (a.rows != rows || a.cols != cols)
      fail("{}: array '{}' has shape [{}, {}], expected [{}, {}]; the header is inconsistent",
           file_, name, a.rows, a.cols, rows, cols);
    return bytes_.data() + a.offset;
  }

  // The key path of `node` in the header ("integrator.dt", "loads[0].kind"), for messages.
  std::string path_to(const Json& node) const {
    std::string path;
    find_path(j_, node, path, 0);
    return path;
  }
  static bool find_path(const Json& at, const Json& node, std::string& path, int depth) {
    if (&at == &node) return true;
    if (depth > 8) return false;  // headers are 4 levels deep; do not recurse into junk
    const size_t keep = path.size();
    if (at.is_object()) {
      for (const auto& item : at.items()) {
        path += (keep ? "." : "") + item.key();
        if (find_path(item.value(), node, path, depth + 1)) return true;
        path.resize(keep);
      }
    } else if (at.is_array()) {
      for (size_t i = 0; i < at.size(); ++i) {
        path += fmt::format("[{}]", i);
        if (find_path(at[i], node, path, depth + 1)) return true;
        path.resize(keep);
      }
    }
    return false;
  }

  std::string file_;
  Json j_;
  int version_ = 0;
  std::string bytes_;
  const Json* arrays_ = nullptr;
  std::map<std::string, Layout> layout_;
};

}  // namespace

std::string seal_model_header(std::string text) {
  Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("header_sha256") || !j["header_sha256"].is_string())
    return text;
  const auto at = digest_position(text, j["header_sha256"].get<std::string>());
  if (!at || j["header_sha256"].get<std::string>().size() != 64) return text;
  text.replace(*at, 64, kUnsealed);
  text.replace(*at, 64, sha256_hex(text));
  return text;
}

namespace {

// choice() admitted only the names of the one load-kind table (scene/scene.hpp).
Load::Kind parse_kind(const std::string& kind) { return *load_kind_from_name(kind); }

}  // namespace

ReducedModel read_model(const std::filesystem::path& header) {
  ModelReader rd(header);
  const std::string file = header.string();
  const Json& j = rd.root();
  ReducedModel m;
  m.name = rd.read(j, schema::name);
  if (const NameProblem problem = check_cxx_name(m.name); problem != NameProblem::None)
    fail("{}: name '{}' {}; rename the scene", file, m.name, name_problem_text(problem));
  m.dim = rd.read(j, schema::dim);
  m.r = rd.read(j, schema::r);
  const int r = m.r, P = m.num_pairs();
  m.provenance.scene = rd.read(j, schema::scene);
  m.mass_identity = rd.read(j, schema::mass_identity);
  const Json& damping = rd.object(j, "damping");
  m.damping.mass = rd.read(damping, schema::damping_mass);
  m.damping.stiffness = rd.read(damping, schema::damping_stiffness);
  const Json& in = rd.object(j, "integrator");
  m.integrator.dt = rd.read(in, schema::integrator_dt);
  m.integrator.steps = rd.read(in, schema::integrator_steps);
  m.integrator.beta = rd.read(in, schema::integrator_beta);
  m.integrator.gamma = rd.read(in, schema::integrator_gamma);
  m.integrator.newton_iterations = rd.read(in, schema::integrator_newton_iterations);
  m.integrator.on_failure = rd.read(in, schema::integrator_on_failure);
  m.integrator.retry_iterations = rd.read(in, schema::integrator_retry_iterations);
  m.integrator.max_substeps = rd.read(in, schema::integrator_max_substeps);
  m.integrator.energy_tolerance = rd.read(in, schema::integrator_energy_tolerance);
  const Json& cg = rd.object(j, "codegen");
  m.codegen.scalar = rd.read(cg, schema::codegen_scalar);
  m.codegen.form = rd.read(cg, schema::codegen_form);
  m.codegen.embed_mesh = rd.read(cg, schema::codegen_embed_mesh);
  std::vector<std::string> load_arrays;
  for (const Json& load : rd.array(j, "loads")) {
    ReducedLoad rl;
    rl.kind = parse_kind(rd.read(load, schema::loads_kind));
    rl.start = rd.read(load, schema::loads_start);
    // null: the load never ends.
    const bool never = rd.at(load, "end").is_null();
    rl.end = never ? std::numeric_limits<double>::infinity()
                   : rd.read(load, schema::loads_end, rl.start);
    load_arrays.push_back(rd.read(load, schema::loads_array));
    m.loads.push_back(std::move(rl));
  }
  const Json& basis = rd.object(j, "basis");
  m.basis.kind = rd.read(basis, schema::basis_kind);
  m.basis.linear_modes = rd.read(basis, schema::basis_linear_modes_used);
  m.basis.modal_derivatives = rd.read(basis, schema::basis_modal_derivatives);
  m.basis.size = rd.read(basis, schema::basis_size_used);
  m.basis.load_vectors = rd.read(basis, schema::basis_load_vector_count, r);
  const auto freqs = rd.get<std::vector<double>>(basis, "frequencies_hz");
  m.basis.frequencies_hz =
      Eigen::Map<const Eigen::VectorXd>(freqs.data(), static_cast<long>(freqs.size()));
  const Json& mesh = rd.object(j, "mesh");
  const long nv = rd.read(mesh, schema::mesh_num_vertices);
  const long ne = rd.read(mesh, schema::mesh_num_elements);
  const long nf = rd.read(mesh, schema::mesh_num_fixed_dofs);
  // Only a scene with [render] writes it.
  const bool has_render = j.contains(std::string(schema::render_model.key));
  long nr = 0, nt = 0;
  if (has_render) {
    const Json& render = rd.object(j, "render");
    nr = rd.read(render, schema::render_num_vertices);
    nt = rd.read(render, schema::render_num_triangles);
  }
  const Json& prov = rd.object(j, "provenance");
  rd.read(prov, schema::provenance_tool);
  m.provenance.tool_version = rd.read(prov, schema::provenance_tool_version);
  m.provenance.scene_sha256 = rd.read(prov, schema::provenance_scene_sha256);
  m.provenance.mesh_sha256 = rd.read(prov, schema::provenance_mesh_sha256);
  m.provenance.mesh_file = rd.read(prov, schema::provenance_mesh_file);
  // Required from version 3, checked wherever present.
  if (rd.version() >= schema::provenance_inputs_file.since || prov.contains("inputs"))
    for (const Json& f : rd.array(prov, "inputs"))
      m.provenance.inputs.push_back({rd.read(f, schema::provenance_inputs_file),
                                     rd.read(f, schema::provenance_inputs_what),
                                     rd.read(f, schema::provenance_inputs_sha256)});

  rd.read_payload(header);
  m.K0 = rd.f64("K0", r, r);
  m.C3 = rd.f64("C3", P, r);
  m.C4 = rd.f64("C4", 1, packed_size(P)).transpose();
  if (!m.mass_identity) m.M = rd.f64("M", r, r);
  for (size_t k = 0; k < m.loads.size(); ++k)
    m.loads[k].force = rd.f64(load_arrays[k], 1, r).transpose();
  m.U = rd.f64("U", m.dim * nv, r);
  m.rest_positions = rd.f64("rest_positions", nv, m.dim).transpose();
  m.elements = rd.i32("elements", ne, m.dim + 1).transpose();
  const Eigen::MatrixXi fixed = rd.i32("fixed_dofs", 1, nf);
  if (has_render) {
    m.U_render = rd.f64("U_render", 3 * nr, r);
    m.render_rest_positions = rd.f64("render_rest_positions", nr, 3).transpose();
    m.render_triangles = rd.i32("render_triangles", nt, 3).transpose();
  }

  rd.check_finite();
  // Relative to the largest entry, written as the renderer writes it so both round alike.
  const double scale = m.K0.size() > 0 ? m.K0.cwiseAbs().maxCoeff() : 0.0;
  for (int i = 0; i < r; ++i)
    for (int k = 0; k < i; ++k)
      if (std::abs(m.K0(i, k) - m.K0(k, i)) > 1e-10 * scale)
        fail("{}: K0 is not symmetric at ({}, {}): {} vs {}; re-run stvkc precompute", file, i, k,
             m.K0(i, k), m.K0(k, i));
  if (m.elements.size() > 0 && (m.elements.minCoeff() < 0 || m.elements.maxCoeff() >= nv))
    fail("{}: an element refers to a vertex out of range (0 to {})", file, nv - 1);
  if (m.render_triangles.size() > 0 &&
      (m.render_triangles.minCoeff() < 0 || m.render_triangles.maxCoeff() >= nr))
    fail("{}: a render triangle refers to a render vertex out of range (0 to {})", file, nr - 1);
  m.fixed_dofs.assign(fixed.data(), fixed.data() + fixed.size());
  for (size_t k = 0; k < m.fixed_dofs.size(); ++k)
    if (m.fixed_dofs[k] < 0 || m.fixed_dofs[k] >= m.dim * nv ||
        (k > 0 && m.fixed_dofs[k] <= m.fixed_dofs[k - 1]))
      fail("{}: array 'fixed_dofs' has DOF {} at {}, out of range (0 to {}) or not ascending", file,
           m.fixed_dofs[k], k, m.dim * nv - 1);
  check_model_physics(m, file);
  return m;
}

}  // namespace stvkc
