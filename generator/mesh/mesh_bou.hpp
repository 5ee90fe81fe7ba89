#pragma once
// Reader for Vega FEM's fixed-vertex files (.bou): 1-based vertex indices separated by commas
// and/or whitespace over any number of lines, '#' comments, a trailing comma allowed. A scene
// constraint names one with `file = "x.bou"`. An index outside 1..num_vertices is an error
// naming the file and line; an empty file (no indices) gives an empty list, and the scene decides
// whether a constraint that fixes nothing is allowed.
#include <filesystem>
#include <string>
#include <vector>

namespace stvkc {

// The zero-based vertex indices, sorted and unique. display_name names the file in messages.
std::vector<int> read_bou(const std::filesystem::path& file, const std::string& display_name,
                          int num_vertices);

}  // namespace stvkc
