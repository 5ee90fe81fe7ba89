#!/usr/bin/env bash
# Configures build/ (CMakePresets.json's default preset) with a python3 that has Jinja2, and
# builds everything, or only the TARGETs given. JOBS overrides the parallelism.
#   scripts/build.sh [TARGET...]        e.g. scripts/build.sh stvkc stvkc_tests
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib/jinja_python.sh build
cmake --preset default -DPython3_EXECUTABLE="$py" >/dev/null
targets=()
if [ $# -gt 0 ]; then targets=(--target "$@"); fi
cmake --build --preset default -j "${JOBS:-$(nproc)}" "${targets[@]}"
