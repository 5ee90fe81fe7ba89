# The interactive app: the generated cantilever solvers in a window, pulled with the mouse. A
# standalone project like examples/embed: find the installed stvkc, compile each scene into a
# model library with stvk_add_model, link them into one program with GLFW, OpenGL 3.3 core
# (libepoxy as the loader) and Dear ImGui for the panel, all Debian packages.
#
#   cmake --install build --prefix /opt/stvkc                      (in the stvkc tree)
#   cmake -S examples/interactive -B build-interactive -DCMAKE_PREFIX_PATH=/opt/stvkc
#   cmake --build build-interactive && ./build-interactive/interactive
cmake_minimum_required(VERSION 3.25)
project(stvkc_interactive LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(stvkc 0.1 REQUIRED CONFIG)
find_package(glfw3 3.3 REQUIRED)
find_package(CLI11 REQUIRED CONFIG)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's Dear ImGui (with its GLFW and OpenGL 3 backends) and stb (stb_image_write for the
# screenshots) ship pkg-config files only.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)

# The app runs where it is built: use the whole instruction set, as the stvkc build does (its
# top-level CMakeLists.txt): the app without AVX-512 (g++ 12 warns inside Eigen's AVX-512 code),
# the generated kernels' .cpp with it (STVKC_KERNEL_OPTIONS, no Eigen there). Without it the
# kernels are SSE2 code: the app's r = 30 step is 2.6 times slower (tests/interactive measures).
option(INTERACTIVE_NATIVE "Compile for this machine's instruction set (-march=native)" ON)
if(INTERACTIVE_NATIVE)
  add_compile_options(-march=native -mno-avx512f)
  set(STVKC_KERNEL_OPTIONS -march=native)
endif()

# The same scene at three sizes, and a linear-modes basis beside the modal-derivative one, so that
# the cost of r and the locking of linear modes can be seen side by side.
stvk_add_model(cantilever_r5 SCENE cantilever.toml SIZE 5 NAME cantilever_r5)
stvk_add_model(cantilever_r10 SCENE cantilever.toml SIZE 10 NAME cantilever_r10)
stvk_add_model(cantilever_r30 SCENE cantilever.toml SIZE 30 NAME cantilever_r30)
stvk_add_model(cantilever_lma_r10 SCENE cantilever_lma.toml SIZE 10 NAME cantilever_lma_r10)

add_executable(interactive main.cpp models.cpp view.cpp script.cpp)
target_link_libraries(interactive PRIVATE cantilever_r5 cantilever_r10 cantilever_r30
                      cantilever_lma_r10 glfw PkgConfig::IMGUI PkgConfig::EPOXY CLI11::CLI11
                      fmt::fmt ${CMAKE_DL_LIBS})
target_compile_options(interactive PRIVATE -Wall -Wextra -Wpedantic)
