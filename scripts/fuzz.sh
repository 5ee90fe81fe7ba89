#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, ASan and UBSan in build-fuzz/ (CMakePresets.json's
# fuzz preset) and runs each for SECONDS (default 30) from its seed corpus in
# fuzz/corpus/<target>/. New inputs go to
# build-fuzz/corpus/<target>/ (the committed seeds stay as they are), a crash, leak, timeout or
# sanitizer report to build-fuzz/artifacts/. Exits non-zero if any target found something.
#   scripts/fuzz.sh [SECONDS] [TARGET...]      TARGET: scene gmsh triangle tetgen veg bou basis model
#                                              model_header
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=(scene gmsh triangle tetgen veg bou basis model model_header); fi
. scripts/lib/jinja_python.sh fuzz
# The fuzz preset names clang++-14; CXX_FUZZ picks another clang.
compiler=()
if [ -n "${CXX_FUZZ:-}" ]; then compiler=(-DCMAKE_CXX_COMPILER="$CXX_FUZZ"); fi
cxx="${CXX_FUZZ:-clang++-14}"
command -v "$cxx" >/dev/null || { echo "fuzz: $cxx not found (set CXX_FUZZ)" >&2; exit 1; }
cmake --preset fuzz -DPython3_EXECUTABLE="$py" "${compiler[@]}" >/dev/null
cmake --build --preset fuzz -j "${JOBS:-2}"
mkdir -p build-fuzz/artifacts build-fuzz/logs
failed=()
for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$t"
  dict=()
  if [ -f "fuzz/dict/$t.dict" ]; then dict=("-dict=fuzz/dict/$t.dict"); fi
  log="build-fuzz/logs/$t.log"
  if "build-fuzz/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 "${dict[@]}" -artifact_prefix="build-fuzz/artifacts/$t-" \
      "build-fuzz/corpus/$t" "fuzz/corpus/$t" >"$log" 2>&1; then
    echo "fuzz $t: $(grep -E '^Done [0-9]+ runs' "$log" || echo '?') (log: $log)"
  else
    echo "fuzz $t: FOUND A PROBLEM, see $log and build-fuzz/artifacts/$t-*" >&2
    grep -E 'ERROR|SUMMARY|runtime error|uncaught|deadly' "$log" | head -5 >&2 || true
    failed+=("$t")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then echo "fuzz: findings in ${failed[*]}" >&2; exit 1; fi
