#!/usr/bin/env bash
# Set-up, build of everything, and the whole test suite (CMakePresets.json's default presets).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/build.sh
ctest --preset default -j "${JOBS:-$(nproc)}"
