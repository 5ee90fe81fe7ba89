// The external headers most test files include, precompiled once for stvkc_tests (STVKC_PCH,
// CMakeLists.txt); the fuzz build, without it, checks the generator's includes.
#pragma once

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>
