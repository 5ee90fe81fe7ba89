#pragma once
// eigen_blas.cpp defines the BLAS and LAPACK kernels CHOLMOD calls on Eigen's; this asks whether
// the process resolves them there (true when the program's definitions took precedence over
// libblas.so.3's; false in a build without CHOLMOD), and its call keeps the definitions in a
// program linked from static libraries.
namespace stvkc {

bool eigen_blas_active();

}  // namespace stvkc
