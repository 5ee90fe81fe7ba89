// libFuzzer target: the model header's values and structure, behind a valid payload and digest.
// fuzz_model mutates bytes, so nearly every input stops at the JSON parser or the SHA-256s; this
// one starts from a valid model (a small one written by write_model at start-up) and reads the
// input as edit operations on the parsed header — replace a node with an edge value (0, -1,
// 2^31, 2^63, 1e308, "", "f64", null, ...), delete it, nest arrays 0 to 79 deep in its place,
// copy another node over it, add a key, nudge a number — then keeps payload.bytes and
// payload.sha256 as they were (the payload is not touched) and re-seals header_sha256, so every
// edit reaches the key, range, directory and array checks of both the reader and what uses a
// model that reads (truncation, the reference evaluator). stvkc::Error is the expected outcome.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "fuzz_util.hpp"
#include "model/model_file.hpp"
#include "reduced/reference_evaluator.hpp"

namespace {

using Json = nlohmann::ordered_json;
using Pointer = Json::json_pointer;

// r = 2 on one triangle with vertex 0 fixed, one gravity load: every array kind is present.
stvkc::ReducedModel small_model() {
  stvkc::ReducedModel m;
  m.name = "fuzz";
  m.dim = 2;
  m.r = 2;
  m.K0 = (Eigen::MatrixXd(2, 2) << 4.0, 1.0, 1.0, 3.0).finished();
  m.C3 = Eigen::MatrixXd::Constant(3, 2, 0.25);
  m.C4 = Eigen::VectorXd::LinSpaced(6, 0.1, 0.6);
  m.loads.push_back({stvkc::Load::Kind::Gravity, 0.0, 1.0, Eigen::Vector2d(0.5, -1.0)});
  m.U = Eigen::MatrixXd::Zero(6, 2);
  m.U.bottomRows(4) << 1, 0, 0, 1, 0.5, 0.5, -0.5, 0.5;
  m.rest_positions = (Eigen::MatrixXd(2, 3) << 0, 1, 0, 0, 0, 1).finished();
  m.elements = (Eigen::MatrixXi(3, 1) << 0, 1, 2).finished();
  m.fixed_dofs = {0, 1};
  m.provenance.scene = "fuzz.toml";
  m.basis.kind = "modes";
  m.basis.linear_modes = 2;
  m.basis.size = 2;
  return m;
}

struct Base {
  Json header;
  std::string payload;
};

const Base& base() {
  static const Base b = [] {
    const auto& dir = stvkc::fuzz::scratch().dir();
    stvkc::write_model(small_model(), dir / "base.json");
    const auto read = [](const std::filesystem::path& f) {
      std::ifstream in(f, std::ios::binary);
      return std::string(std::istreambuf_iterator<char>(in), {});
    };
    Base out{Json::parse(read(dir / "base.json")), read(dir / "base.bin")};
    out.header["payload"]["file"] = "fuzz.bin";
    return out;
  }();
  return b;
}

Json edge_value(uint8_t k) {
  static const Json values[] = {0,
                                -1,
                                1,
                                2,
                                3,
                                4,
                                63,
                                64,
                                65,
                                1000,
                                1001,
                                100,
                                101,
                                10000000,
                                10000001,
                                std::numeric_limits<int32_t>::max(),
                                std::numeric_limits<int64_t>::max(),
                                std::numeric_limits<uint64_t>::max(),
                                -2147483649LL,
                                0.5,
                                -0.0,
                                1e-320,
                                1e308,
                                -1e308,
                                2.5,
                                0.25,
                                true,
                                false,
                                nullptr,
                                "",
                                "x",
                                "f64",
                                "i32",
                                "K0",
                                "C3",
                                "load_0",
                                "gravity",
                                "point",
                                "table",
                                "double",
                                "std",
                                "../fuzz.bin",
                                "/dev/zero",
                                Json::array(),
                                Json::object(),
                                Json::array({1, 2}),
                                Json::array({-1, 2}),
                                Json::array({2, 2, 1})};
  return values[k % std::size(values)];
}

void collect(const Json& j, const Pointer& at, std::vector<Pointer>& out) {
  out.push_back(at);
  if (j.is_object())
    for (const auto& item : j.items()) collect(item.value(), at / item.key(), out);
  else if (j.is_array())
    for (size_t i = 0; i < j.size(); ++i) collect(j[i], at / i, out);
}

void edit(Json& h, uint8_t op, uint8_t where, uint8_t arg) {
  std::vector<Pointer> paths;
  collect(h, Pointer(), paths);
  const Pointer at = paths[where % paths.size()];
  if (at.empty()) return;  // the root stays an object: fuzz_model covers the rest
  Json& node = h[at];
  switch (op % 6) {
    case 0:
      node = edge_value(arg);
      break;
    case 1: {
      Json& parent = h[at.parent_pointer()];
      if (parent.is_object())
        parent.erase(at.back());
      else if (parent.is_array())
        parent.erase(static_cast<size_t>(std::stoul(at.back())));
      break;
    }
    case 2: {
      Json nested = Json::array();
      for (int d = 0; d < arg % 80; ++d) nested = Json::array({nested});
      node = nested;
      break;
    }
    case 3:
      node = Json(h[paths[arg % paths.size()]]);
      break;
    case 4:
      if (node.is_object()) node["k" + std::to_string(arg)] = edge_value(arg / 2);
      break;
    case 5:  // unsigned arithmetic: a nudge past 2^63 wraps instead of overflowing
      if (node.is_number_unsigned())
        node = node.get<uint64_t>() + static_cast<uint64_t>(static_cast<int>(arg) - 128);
      else if (node.is_number_integer())
        node = static_cast<int64_t>(static_cast<uint64_t>(node.get<int64_t>()) +
                                    static_cast<uint64_t>(static_cast<int>(arg) - 128));
      else if (node.is_number_float())
        node = node.get<double>() * (1.0 + (static_cast<int>(arg) - 128) / 64.0);
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const Base& b = base();
  Json h = b.header;
  // At most 16 edits of 3 bytes each; a leftover byte picks the header's layout.
  for (size_t k = 0; k + 3 <= size && k < 48; k += 3) edit(h, data[k], data[k + 1], data[k + 2]);
  const bool indented = size % 3 == 1 && (data[size - 1] & 1);
  const std::string text = stvkc::seal_model_header(h.dump(indented ? 2 : -1));
  const auto& scratch = stvkc::fuzz::scratch();
  scratch.write("fuzz.json", text);
  scratch.write("fuzz.bin", b.payload);
  try {
    const stvkc::ReducedModel m = stvkc::read_model(scratch.dir() / "fuzz.json");
    const stvkc::ReducedModel cut = stvkc::truncate(m, (m.r + 1) / 2);
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(cut.r, 1e-3);
    stvkc::reference_internal_force(cut, q);
    stvkc::reference_stiffness(cut, q);
    stvkc::reference_external_force(cut, 0.0);
  } catch (const stvkc::Error&) {
  }
  return 0;
}
