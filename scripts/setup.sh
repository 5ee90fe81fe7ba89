#!/usr/bin/env bash
# Installs the Debian packages stvkc needs when they are missing. Safe to run repeatedly.
set -euo pipefail

need=()
have() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
# clang-14 with its runtime libraries: the second compiler of the generated-code test and the
# libFuzzer targets. clang-format and pyflakes3: scripts/lint.sh. GLFW, libepoxy, Dear ImGui, stb,
# and Xvfb with Mesa's software OpenGL: examples/interactive and its headless test.
for pkg in cmake ninja-build g++ libeigen3-dev libfmt-dev libspectra-dev libtomlplusplus-dev \
           libgtest-dev libbenchmark-dev gnuplot-nox nlohmann-json3-dev libcli11-dev clang-14 \
           libclang-rt-14-dev clang-format pyflakes3 \
           libglfw3-dev libepoxy-dev libimgui-dev libstb-dev xvfb xauth libgl1-mesa-dri; do
  have "$pkg" || need+=("$pkg")
done
python_ok=1
python3 -c 'import jinja2' 2>/dev/null || python_ok=0
if [ "$python_ok" = 0 ] && ! have python3-jinja2; then need+=(python3-jinja2); fi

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
