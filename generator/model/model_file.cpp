#include "model/model_file.hpp"

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <type_traits>
#include <utility>

#include "common/error.hpp"
#include "common/pairs.hpp"
#include "common/sha256.hpp"
#include "scene/scene.hpp"

namespace stvkc {

static_assert(std::endian::native == std::endian::little,
              "model payloads are little-endian; add byte swapping for this machine");

using Json = nlohmann::ordered_json;

namespace {

constexpr size_t kAlign = 64;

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

  std::filesystem::path payload = header;
  payload.replace_extension(".bin");
  Json j;
  j["format"] = "stvkc-model";
  j["format_version"] = kModelFormatVersion;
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
                     {"newton_iterations", m.integrator.newton_iterations}};
  j["codegen"] = {
      {"scalar", m.codegen.scalar}, {"form", m.codegen.form}, {"embed_mesh", m.codegen.embed_mesh}};
  j["loads"] = loads;
  Json freqs = Json::array();
  for (double f : m.basis.frequencies_hz) freqs.push_back(f);
  j["basis"] = {{"kind", m.basis.kind},
                {"linear_modes", m.basis.linear_modes},
                {"modal_derivatives", m.basis.modal_derivatives},
                {"size", m.basis.size},
                {"frequencies_hz", freqs}};
  j["mesh"] = {{"num_vertices", m.rest_positions.cols()},
               {"num_elements", m.elements.cols()},
               {"num_fixed_dofs", m.fixed_dofs.size()}};
  j["provenance"] = {{"tool", "stvkc"},
                     {"tool_version", m.provenance.tool_version},
                     {"scene_sha256", m.provenance.scene_sha256},
                     {"mesh_sha256", m.provenance.mesh_sha256},
                     {"mesh_file", m.provenance.mesh_file}};
  j["payload"] = {{"file", payload.filename().string()},
                  {"bytes", w.bytes().size()},
                  {"sha256", sha256_hex(w.bytes())},
                  {"arrays", arrays}};

  if (header.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(header.parent_path(), ec);
    if (ec) fail("{}: cannot create the folder: {}", header.parent_path().string(), ec.message());
  }
  std::ofstream bin(payload, std::ios::binary | std::ios::trunc);
  bin.write(w.bytes().data(), static_cast<std::streamsize>(w.bytes().size()));
  if (!bin) fail("{}: cannot write the model payload", payload.string());
  std::ofstream out(header, std::ios::trunc);
  out << j.dump(2) << '\n';
  if (!out) fail("{}: cannot write the model header", header.string());
}

namespace {

class ModelReader {
 public:
  explicit ModelReader(const std::filesystem::path& header) : file_(header.string()) {
    std::ifstream in(header);
    if (!in) fail("{}: cannot read the model file", file_);
    try {
      j_ = Json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
      fail("{}: not a valid model header (JSON error at byte {}); re-run stvkc precompute", file_,
           e.byte);
    } catch (const nlohmann::json::exception& e) {  // e.g. a number too large for a double
      fail("{}: not a valid model header ({}); re-run stvkc precompute", file_, e.what());
    }
    if (!j_.is_object() || !j_.contains("format") || j_["format"] != "stvkc-model")
      fail("{}: not an stvkc model file (no \"format\": \"stvkc-model\")", file_);
    const int version = get<int>(j_, "format_version");
    if (version != kModelFormatVersion)
      fail(
          "{}: model format version {}, but this stvkc reads version {}; re-run stvkc precompute "
          "with this version",
          file_, version, kModelFormatVersion);
    const Json& payload = at(j_, "payload");
    std::filesystem::path bin = header.parent_path() / get<std::string>(payload, "file");
    std::ifstream b(bin, std::ios::binary);
    if (!b)
      fail("{}: the model payload {} is missing; keep it beside the header", file_, bin.string());
    std::stringstream ss;
    ss << b.rdbuf();
    bytes_ = ss.str();
    const auto expected = get<size_t>(payload, "bytes");
    if (bytes_.size() != expected)
      fail(
          "{}: the payload has {} bytes but the header says {}; the file is truncated or was "
          "replaced: re-run stvkc precompute",
          bin.string(), bytes_.size(), expected);
    if (sha256_hex(bytes_) != get<std::string>(payload, "sha256"))
      fail(
          "{}: the payload does not match the SHA-256 in {}; it was edited or corrupted: re-run "
          "stvkc precompute",
          bin.string(), file_);
    arrays_ = &at(payload, "arrays");
  }

  const Json& root() const { return j_; }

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
  bool has_array(const std::string& name) const { return arrays_->contains(name); }

  // An array with the expected shape, as a column-major Eigen matrix.
  Eigen::MatrixXd f64(const std::string& name, long rows, long cols) const {
    const char* data = locate(name, "f64", rows, cols, sizeof(double));
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(rows, cols);
    std::memcpy(m.data(), data, static_cast<size_t>(rows * cols) * sizeof(double));
    if (!m.allFinite())
      fail("{}: array '{}' has non-finite values; re-run stvkc precompute", file_, name);
    return m;
  }
  Eigen::MatrixXi i32(const std::string& name, long rows, long cols) const {
    const char* data = locate(name, "i32", rows, cols, sizeof(int32_t));
    Eigen::Matrix<int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(rows, cols);
    std::memcpy(m.data(), data, static_cast<size_t>(rows * cols) * sizeof(int32_t));
    return m.cast<int>();
  }

 private:
  const char* locate(const std::string& name, const char* dtype, long rows, long cols,
                     size_t width) const {
    if (!arrays_->is_object() || !arrays_->contains(name))
      fail("{}: the payload has no array '{}'", file_, name);
    const Json& a = (*arrays_)[name];
    if (!a.is_object())
      fail("{}: array '{}' is {}, not an object with offset, dtype and shape", file_, name,
           a.type_name());
    const Json& type = at(a, "dtype");
    if (type != dtype) fail("{}: array '{}' should be {}, not {}", file_, name, dtype, type.dump());
    const Json& s = at(a, "shape");
    if (!s.is_array())
      fail("{}: key '{}' has the wrong type ({})", file_, path_to(s), s.type_name());
    std::vector<long> shape;
    for (const Json& extent : s) shape.push_back(as<long>(extent));
    if (shape.size() != 2 || shape[0] != rows || shape[1] != cols)
      fail("{}: array '{}' has shape [{}], expected [{}, {}]; the header is inconsistent", file_,
           name, fmt::join(shape, ", "), rows, cols);
    const auto offset = get<size_t>(a, "offset");
    // Bounds without overflow: rows × cols × width could wrap around for absurd shapes.
    const size_t fit = offset <= bytes_.size() ? (bytes_.size() - offset) / width : 0;
    if (rows < 0 || cols < 0 || offset > bytes_.size() ||
        (cols > 0 && static_cast<size_t>(rows) > fit / static_cast<size_t>(cols)))
      fail("{}: array '{}' runs past the end of the payload", file_, name);
    return bytes_.data() + offset;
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
  std::string bytes_;
  const Json* arrays_ = nullptr;
};

Load::Kind parse_kind(const std::string& file, const std::string& kind) {
  if (const auto k = load_kind_from_name(kind)) return *k;
  fail("{}: unknown load kind '{}'", file, kind);
}

}  // namespace

ReducedModel read_model(const std::filesystem::path& header) {
  const ModelReader rd(header);
  const std::string file = header.string();
  const Json& j = rd.root();
  ReducedModel m;
  m.name = rd.get<std::string>(j, "name");
  m.dim = rd.get<int>(j, "dim");
  m.r = rd.get<int>(j, "r");
  if (m.dim != 2 && m.dim != 3) fail("{}: dim = {} (expected 2 or 3)", file, m.dim);
  if (m.r < 1 || m.r > 1000) fail("{}: r = {} is out of range (1 to 1000)", file, m.r);
  const int r = m.r, P = m.num_pairs();
  m.provenance.scene = rd.get<std::string>(j, "scene");
  m.mass_identity = rd.get<bool>(j, "mass_identity");
  const Json& damping = rd.at(j, "damping");
  m.damping.mass = rd.get<double>(damping, "mass");
  m.damping.stiffness = rd.get<double>(damping, "stiffness");
  const Json& in = rd.at(j, "integrator");
  m.integrator.dt = rd.get<double>(in, "dt");
  m.integrator.steps = rd.get<int>(in, "steps");
  m.integrator.beta = rd.get<double>(in, "beta");
  m.integrator.gamma = rd.get<double>(in, "gamma");
  m.integrator.newton_iterations = rd.get<int>(in, "newton_iterations");
  if (!(m.integrator.dt > 0) || m.integrator.newton_iterations < 1)
    fail("{}: integrator settings out of range (dt = {}, newton_iterations = {})", file,
         m.integrator.dt, m.integrator.newton_iterations);
  const Json& cg = rd.at(j, "codegen");
  m.codegen.scalar = rd.get<std::string>(cg, "scalar");
  m.codegen.form = rd.get<std::string>(cg, "form");
  m.codegen.embed_mesh = rd.get<bool>(cg, "embed_mesh");
  const Json& basis = rd.at(j, "basis");
  m.basis.kind = rd.get<std::string>(basis, "kind");
  m.basis.linear_modes = rd.get<int>(basis, "linear_modes");
  m.basis.modal_derivatives = rd.get<bool>(basis, "modal_derivatives");
  m.basis.size = rd.get<int>(basis, "size");
  const auto freqs = rd.get<std::vector<double>>(basis, "frequencies_hz");
  m.basis.frequencies_hz =
      Eigen::Map<const Eigen::VectorXd>(freqs.data(), static_cast<long>(freqs.size()));
  const Json& prov = rd.at(j, "provenance");
  m.provenance.tool_version = rd.get<std::string>(prov, "tool_version");
  m.provenance.scene_sha256 = rd.get<std::string>(prov, "scene_sha256");
  m.provenance.mesh_sha256 = rd.get<std::string>(prov, "mesh_sha256");
  m.provenance.mesh_file = rd.get<std::string>(prov, "mesh_file");

  m.K0 = rd.f64("K0", r, r);
  m.C3 = rd.f64("C3", P, r);
  m.C4 = rd.f64("C4", 1, packed_size(P)).transpose();
  if (!m.mass_identity) m.M = rd.f64("M", r, r);
  const Json& loads = rd.at(j, "loads");
  if (!loads.is_array())
    fail("{}: key 'loads' has the wrong type ({}); expected an array", file, loads.type_name());
  for (const Json& load : loads) {
    ReducedLoad rl;
    rl.kind = parse_kind(file, rd.get<std::string>(load, "kind"));
    rl.start = rd.get<double>(load, "start");
    const Json& end = rd.at(load, "end");
    rl.end = end.is_null() ? std::numeric_limits<double>::infinity() : rd.get<double>(load, "end");
    rl.force = rd.f64(rd.get<std::string>(load, "array"), 1, r).transpose();
    m.loads.push_back(std::move(rl));
  }
  const Json& mesh = rd.at(j, "mesh");
  const auto count = [&](const char* key) -> long {
    const int n = rd.get<int>(mesh, key);
    if (n < 0) fail("{}: key 'mesh.{}' = {} (a count, expected >= 0)", file, key, n);
    return n;
  };
  const long nv = count("num_vertices"), ne = count("num_elements"), nf = count("num_fixed_dofs");
  m.U = rd.f64("U", m.dim * nv, r);
  m.rest_positions = rd.f64("rest_positions", nv, m.dim).transpose();
  m.elements = rd.i32("elements", ne, m.dim + 1).transpose();
  if (m.elements.size() > 0 && (m.elements.minCoeff() < 0 || m.elements.maxCoeff() >= nv))
    fail("{}: an element refers to a vertex out of range", file);
  const Eigen::MatrixXi fixed = rd.i32("fixed_dofs", 1, nf);
  m.fixed_dofs.assign(fixed.data(), fixed.data() + fixed.size());
  for (size_t k = 0; k < m.fixed_dofs.size(); ++k)
    if (m.fixed_dofs[k] < 0 || m.fixed_dofs[k] >= m.dim * nv ||
        (k > 0 && m.fixed_dofs[k] <= m.fixed_dofs[k - 1]))
      fail("{}: array 'fixed_dofs' has DOF {} at {}, out of range (0 to {}) or not ascending", file,
           m.fixed_dofs[k], k, m.dim * nv - 1);
  return m;
}

}  // namespace stvkc
