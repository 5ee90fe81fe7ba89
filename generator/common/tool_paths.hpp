#pragma once
// Where the precompiler finds its companions: the renderer and its Python, the runtime headers,
// Eigen, the C++ compiler and the report's solver driver. Next to an installed binary
// (bin/../share/stvkc, bin/../include) when they are there, else the build's own paths; each can be
// overridden by an environment variable of the same name (STVKC_PYTHON, STVKC_CXX, ...).
#include <filesystem>
#include <string>

namespace stvkc {

std::string python_interpreter();
std::filesystem::path render_script();
std::filesystem::path runtime_include_dir();
std::string eigen_include_dir();
std::string cxx_compiler();
std::filesystem::path solver_driver_source();
// This stvkc binary, which the renderer runs to lay out tables (`stvkc layout`).
std::filesystem::path stvkc_executable();

}  // namespace stvkc
