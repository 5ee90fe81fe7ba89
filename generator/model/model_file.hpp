#pragma once
// Reading and writing model files (docs/model_format.md): a JSON header and a binary payload of
// little-endian arrays beside it, with the payload's size and SHA-256 in the header.
#include <filesystem>

#include "reduced/reduced_model.hpp"

namespace stvkc {

inline constexpr int kModelFormatVersion = 1;
// The largest r either reader takes (C4 alone holds ~1.3e11 numbers at r = 1000).
inline constexpr int kMaxReducedSize = 1000;
// A model header nests four levels deep; deeper JSON is refused while it is parsed, before it is
// built (the renderer's reader has the same limit).
inline constexpr int kMaxHeaderDepth = 64;

// Writes header.json and, beside it, the payload named after it (header "x.json" → "x.bin").
void write_model(const ReducedModel& model, const std::filesystem::path& header);
// Reads and validates both files; throws Error naming the file and what is wrong (another
// format version, a truncated or edited payload, inconsistent shapes).
ReducedModel read_model(const std::filesystem::path& header);

}  // namespace stvkc
