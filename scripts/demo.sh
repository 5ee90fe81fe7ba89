#!/usr/bin/env bash
# Set-up, build, and the main job: `stvkc report` on the default cantilever scene, which runs the
# full-space reference and the generated reduced solvers side by side and writes the table, the
# error-against-time plot, the tracked-vertex plot and an animation. Then the same on Cook's
# membrane, a small deformation (the animation magnified) where the third basis, with the static
# response to the load (mdl), is the one that gets the static equilibrium right. Last, the
# cantilever in 3D: 1,620 tetrahedra, the same loads, the lit boundary surface in the animation.
# Each report's outputs are checked (tests/demo/check_demo.py) before the next starts.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
# Only the program: the report renders and compiles its solvers itself at run time, from sources
# in the tree (templates, runtime/, generator/report_driver/solver_driver.cpp), so the test suite
# and the benchmarks would only cost time here (scripts/test.sh builds them).
./scripts/build.sh stvkc
. scripts/lib/jinja_python.sh demo
out=out/demo
rm -rf "$out"
report() {  # SCENE DIR SIZES BASES
  ./build/stvkc report "$1" --sizes "$3" --bases "$4" -o "$2"
  "$py" tests/demo/check_demo.py "$2" --sizes "$3" --bases "$4"
}
report examples/cantilever/scene.toml "$out" 5,10,20,30 lma,md
report examples/cook_membrane/scene.toml "$out/cook_membrane" 5,10,20 lma,md,mdl
report examples/cantilever_3d/scene.toml "$out/cantilever_3d" 5,10,20 md
