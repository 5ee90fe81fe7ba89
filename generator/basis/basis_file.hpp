#pragma once
// A user-supplied basis: plain text, one row per DOF (vertex-major: u0x, u0y[, u0z], u1x, ...), one
// column per basis vector, numbers separated by spaces, tabs or commas; '#' starts a comment.
// Rows are either over all DOFs (constrained rows must then be zero) or over the free DOFs only.
#include <Eigen/Core>
#include <filesystem>
#include <string>

#include "fem/dof_map.hpp"

namespace stvkc {

// Returns the basis over the free DOFs (free DOFs × r). display_name names the file in messages.
Eigen::MatrixXd read_basis_file(const std::filesystem::path& file, const std::string& display_name,
                                const DofMap& dofs);
Eigen::MatrixXd parse_basis(const std::string& text, const std::string& display_name,
                            const DofMap& dofs);

}  // namespace stvkc
