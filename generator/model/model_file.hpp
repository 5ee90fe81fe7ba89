#pragma once
// Reading and writing model files (docs/model_format.md): a JSON header and a binary payload of
// little-endian arrays beside it, with the payload's size and SHA-256 in the header.
#include <filesystem>
#include <string>

#include "reduced/reduced_model.hpp"

namespace stvkc {

// The format's version, the versions read, the largest r and the header's nesting limit are
// schema/settings.toml's (schema/settings.hpp), as is every key's type and range.

// Writes header.json and, beside it, the payload named after it (header "x.json" → "x.bin").
void write_model(const ReducedModel& model, const std::filesystem::path& header);
// Reads and validates both files; throws Error naming the file and what is wrong (another
// format version, a truncated or edited payload, inconsistent shapes).
ReducedModel read_model(const std::filesystem::path& header);

// The header text with its header_sha256 set to the digest of the text in which that value is
// 64 zeros (docs/model_format.md): how write_model seals a header, and how a test or fuzzer that
// edits one on purpose re-seals it. Text without exactly one header_sha256 value comes back as
// it was.
std::string seal_model_header(std::string text);

}  // namespace stvkc
