#!/usr/bin/env bash
# Configures and builds into build/ with CMake + Ninja, using a python3 that has Jinja2.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib/jinja_python.sh build
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE="$py" >/dev/null
cmake --build build -j "$(nproc)"
