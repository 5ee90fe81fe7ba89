#!/usr/bin/env bash
# Installs the Debian packages stvkc needs when they are missing. Safe to run repeatedly.
set -euo pipefail

need=()
have() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
# clang-14 with its runtime libraries: the second compiler of the generated-code test and the
# libFuzzer targets. clang-format and pyflakes3: scripts/lint.sh. GLFW, libepoxy, Dear ImGui, stb,
# and Xvfb with Mesa's software OpenGL: examples/interactive and its headless test. TetGen and
# gmsh: the mesh readers are tested on what the real programs write (MeshFiles). python3-jinja2
# always, even where the python3 first on PATH has Jinja2: the hostile-file tests run the renderer
# as nobody with Debian's python3 (HostileFiles), and the scripts fall back to it. SuiteSparse:
# CHOLMOD, the supernodal factorization of K0 (without it the build falls back to Eigen's), on
# OpenBLAS's serial build, which Debian then makes libblas.so.3: one thread, so the factor's bits
# do not depend on the thread count, and its kernels, not the reference BLAS's, set the speed.
# tinyobjloader: the OBJ reader of a scene's [render] surface.
for pkg in cmake ninja-build g++ libeigen3-dev libfmt-dev libspectra-dev libtomlplusplus-dev \
           libgtest-dev libbenchmark-dev gnuplot-nox nlohmann-json3-dev libcli11-dev clang-14 \
           libclang-rt-14-dev clang-format pyflakes3 \
           libglfw3-dev libepoxy-dev libimgui-dev libstb-dev xvfb xauth libgl1-mesa-dri \
           tetgen gmsh python3-jinja2 util-linux libsuitesparse-dev libtinyobjloader-dev \
           libopenblas0-serial; do
  have "$pkg" || need+=("$pkg")
done

if [ ${#need[@]} -gt 0 ]; then
  if [ "$(id -u)" != 0 ]; then
    echo "setup: missing packages: ${need[*]}; run this script as root or install them with apt-get" >&2
    exit 1
  fi
  echo "setup: installing ${need[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${need[@]}" >/dev/null
fi
