cmake_minimum_required(VERSION 3.25)
project(stvkc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STVKC_BUILD_TESTS "Build the GoogleTest suites" ON)
option(STVKC_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(STVKC_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; see scripts/fuzz.sh)" OFF)
# Eigen, fmt and GoogleTest parsed once per target family instead of once per file
# (generator/precompiled.hpp, tests/precompiled.hpp): a first build is what scripts/demo.sh and
# every CI stage wait for. The fuzz preset builds without, so one build still checks that every
# file includes what it uses.
option(STVKC_PCH "Precompile the external headers the generator and the tests share" ON)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
find_package(tomlplusplus REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(CLI11 CONFIG REQUIRED)
find_package(spectra REQUIRED CONFIG PATHS /usr/share/spectra/cmake)
# The [render] surface's OBJ reader (generator/mesh/mesh_obj.cpp); Debian libtinyobjloader-dev.
find_package(tinyobjloader REQUIRED CONFIG)
# The sparse Cholesky of K0 (generator/fem/sparse_spd_factor.cpp): CHOLMOD's supernodal LLᵀ from
# SuiteSparse (Debian libsuitesparse-dev) where found, Eigen's simplicial LDLᵀ otherwise. On the
# 201,600-tetrahedron box beam the simplicial factorization was the precompute's largest part.
option(STVKC_CHOLMOD "Factorize K0 with CHOLMOD (SuiteSparse) when it is found" ON)
set(STVKC_HAVE_CHOLMOD OFF)
if(STVKC_CHOLMOD)
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
  find_library(CHOLMOD_LIBRARY cholmod)
  if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY)
    set(STVKC_HAVE_CHOLMOD ON)
    message(STATUS "stvkc: K0 factorization: CHOLMOD supernodal (${CHOLMOD_LIBRARY})")
  else()
    message(STATUS "stvkc: K0 factorization: Eigen SimplicialLDLT (CHOLMOD not found; "
                   "install libsuitesparse-dev for the supernodal one)")
  endif()
else()
  message(STATUS "stvkc: K0 factorization: Eigen SimplicialLDLT (STVKC_CHOLMOD=OFF)")
endif()
# The renderer must run on an interpreter that has Jinja2 (scripts/setup.sh installs it).
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_compile_options(-Wall -Wextra -Wpedantic)
# The precompute is GEMM-bound: let Eigen use the build machine's vector units. Applied to every
# target alike, since Eigen's alignment and kernels must agree across translation units. Generated
# code built by an app (examples/embed, stvk_add_model elsewhere) takes the app's own flags.
option(STVKC_NATIVE "Compile for the build machine's instruction set (-march=native)" ON)
if(STVKC_NATIVE)
  # Without AVX-512: g++ 12 warns (-Wmaybe-uninitialized) inside its own AVX-512 intrinsics as
  # Eigen 3.4 uses them; AVX2 with FMA measured no slower for this GEMM-bound work (r = 60
  # coefficients of the 10k-triangle bench scene: 3.4 s against 4.3 s with AVX-512).
  add_compile_options(-march=native -mno-avx512f)
  # The generated table kernels use no Eigen and gain from the wider vectors: their .cpp gets
  # AVX-512 back where the build machine has it (stvk_add_model, STVKC_KERNEL_OPTIONS).
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS -march=native)
  check_cxx_source_compiles("#ifndef __AVX512F__\n#error no AVX-512\n#endif\nint main() {}"
                            STVKC_NATIVE_HAS_AVX512)
  unset(CMAKE_REQUIRED_FLAGS)
  if(STVKC_NATIVE_HAS_AVX512)
    set(STVKC_KERNEL_OPTIONS -mavx512f)
  endif()
endif()

add_subdirectory(runtime)
add_subdirectory(generator)
include(cmake/StvkcModel.cmake)

if(STVKC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED CONFIG)
  add_subdirectory(tests)
endif()
if(STVKC_BUILD_BENCH)
  find_package(benchmark CONFIG)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
if(STVKC_FUZZ)
  add_subdirectory(fuzz)
endif()
