#!/usr/bin/env bash
# The runtime benchmarks: configures build-bench/ with the generated models of the bench scene
# (CMakePresets.json's bench preset: STVKC_BENCH_MODELS=ON, tests off, they are not needed
# here), builds its four programs with -j2 (JOBS=n to change), then runs machine_limits, bench_runtime and bench_precompute. Everything goes to
# out/bench/:
#   machine.json, machine_limits.txt      this machine's FMA peak and read bandwidths (one core)
#   bench_runtime.{json,txt}              per-call and per-step times of every model and baseline
#   bench_solve.{json,txt}                the r × r solve of a step on its own (stvk::DenseSpdSolve)
#   bench_precompute.{json,txt}           the precompute (basis, coefficients) of the bench scene
#   build_times.tsv                       compile time (from build-bench/.ninja_log) and object
#                                         size of every generated model
#   summary.md                            the tables of the README (bench/bench_summary.py)
#   load.txt                              `uptime` before and after each program
#
#   scripts/bench.sh [Google Benchmark flags for bench_runtime, e.g. --benchmark_filter=table]
#
# Benchmarks run with 3 repetitions; summary.md reports medians of CPU time (the machine is shared).
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib/jinja_python.sh bench
jobs="${JOBS:-2}"
out=out/bench
mkdir -p "$out"

cmake --preset bench -DPython3_EXECUTABLE="$py" >/dev/null
cmake --build --preset bench -j "$jobs"
"$py" bench/bench_summary.py build-times build-bench > "$out/build_times.tsv"

: > "$out/load.txt"
load() { echo "$1: $(uptime)" | tee -a "$out/load.txt"; }
reps=(--benchmark_repetitions=3 --benchmark_display_aggregates_only=true)

load "machine_limits, before"
build-bench/bench/machine_limits --out "$out/machine.json" | tee "$out/machine_limits.txt"
load "bench_runtime, before"
build-bench/bench/bench_runtime --machine="$out/machine.json" "${reps[@]}" \
  --benchmark_out="$out/bench_runtime.json" --benchmark_out_format=json "$@" \
  | tee "$out/bench_runtime.txt"
load "bench_solve, before"
build-bench/bench/bench_solve "${reps[@]}" \
  --benchmark_out="$out/bench_solve.json" --benchmark_out_format=json | tee "$out/bench_solve.txt"
load "bench_precompute, before"
build-bench/bench/bench_precompute "${reps[@]}" \
  --benchmark_out="$out/bench_precompute.json" --benchmark_out_format=json \
  | tee "$out/bench_precompute.txt"
load "after"

"$py" bench/bench_summary.py summary "$out" > "$out/summary.md"
echo "bench: wrote $out/summary.md"
