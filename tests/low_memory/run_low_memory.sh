#!/usr/bin/env bash
# stvkc generate and stvkc report under `ulimit -v 2000000` (2 GB of address space), as in a small
# container: the renderer once reserved its whole 8 GiB read cap up front and failed a 10 KB model
# there with "the input is too large". A small report (one basis, one size, a short run) compiles
# and runs its solver under the same limit.
#   tests/low_memory/run_low_memory.sh STVKC SOURCE_DIR
set -euo pipefail
stvkc="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cat > "$work/scene.toml" <<SCENE
name = "low_memory"
[mesh]
file = "$src/examples/cantilever/refine/beam_20x2.msh"
[material]
youngs_modulus = 1.0e7
poisson_ratio = 0.3
density = 1000.0
thickness = 0.01
[[constraints]]
group = "clamp"
[[loads]]
kind = "gravity"
acceleration = [0.0, -9.81]
[integrator]
dt = 0.002
steps = 50
[basis]
linear_modes = 4
size = 4
SCENE
ulimit -v 2000000
"$stvkc" generate "$src/generated/cantilever/model/cantilever.json" -o "$work/generated"
test -s "$work/generated/cantilever.cpp"
"$stvkc" report "$work/scene.toml" --sizes 4 --bases md -o "$work/report" --quiet \
  --projection-steps 10
test -s "$work/report/report.csv"
echo "low_memory: generate and report ran under ulimit -v 2000000"
