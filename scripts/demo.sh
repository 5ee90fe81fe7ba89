#!/usr/bin/env bash
# Set-up, build, and the main job: `stvkc report` on the default cantilever scene, which runs the
# full-space reference and the generated reduced solvers side by side and writes the table, the
# error-against-time plot, the tracked-vertex plot and an animation. Then the same on Cook's
# membrane, a small deformation (the animation magnified) where the third basis, with the static
# response to the load (mdl), is the one that gets the static equilibrium right. Last, a 3D scene:
# a soft gel bear of tetrahedra hanging under gravity, where the hanging sag is a stretch no low
# mode holds, so only mdl gets it.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
# Only the program: the report renders and compiles its solvers itself at run time, from sources
# in the tree (templates, runtime/, generator/report_driver/solver_driver.cpp), so the test suite
# and the benchmarks would only cost time here (scripts/test.sh builds them).
./scripts/build.sh stvkc
out=out/demo
rm -rf "$out"
./build/stvkc report examples/cantilever/scene.toml --sizes 5,10,20,30 --bases lma,md -o "$out"
./build/stvkc report examples/cook_membrane/scene.toml --sizes 5,10,20 --bases lma,md,mdl \
  -o "$out/cook_membrane"
./build/stvkc report examples/gummy_bear/scene.toml --sizes 5,10,20 --bases md,mdl \
  -o "$out/gummy_bear"
