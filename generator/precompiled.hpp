// The external headers most of the generator's files include, directly or through a stage's
// headers, precompiled once (STVKC_PCH, generator/CMakeLists.txt). Only libraries and the
// standard library: a file still includes what it uses, and the fuzz build, without this header,
// checks that it does.
#pragma once

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>
