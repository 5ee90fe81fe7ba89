// libFuzzer target: the model file reader (header JSON + binary payload -> ReducedModel). An input
// is one flag byte, the header text, a NUL byte and the payload bytes. With bit 0 of the flag set,
// the header's payload.bytes and payload.sha256 are rewritten to match the payload first, and
// header_sha256 (if there is one) is re-sealed (as a hand edit that updates the checksums would),
// so the fuzzer gets past the checksums to the array checks. A model that reads is truncated and
// evaluated once, as the CLI and renderer use it. stvkc::Error is the expected outcome.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "common/error.hpp"
#include "common/sha256.hpp"
#include "fuzz_util.hpp"
#include "model/model_file.hpp"
#include "reduced/reference_evaluator.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const bool fix_checksum = (data[0] & 1) != 0;
  const auto [header, payload] = stvkc::fuzz::split_at_nul(
      std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  const auto& scratch = stvkc::fuzz::scratch();
  std::string header_text(header);
  if (fix_checksum) {
    auto j = nlohmann::ordered_json::parse(header_text, nullptr, /*allow_exceptions=*/false);
    if (j.is_object() && j.contains("payload") && j["payload"].is_object()) {
      j["payload"]["bytes"] = payload.size();
      j["payload"]["sha256"] = stvkc::sha256_hex(payload);
      header_text = stvkc::seal_model_header(j.dump());
    }
  }
  scratch.write("fuzz.json", header_text);
  scratch.write("fuzz.bin", payload);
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
