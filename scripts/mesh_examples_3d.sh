#!/usr/bin/env bash
# Regenerates the gmsh-made 3D example meshes from their .geo files (gmsh 4.8 from Debian:
# apt-get install gmsh). The meshes are committed, so neither the build nor the tests need gmsh;
# run this after editing a .geo. gmsh writes the same bytes for the same .geo and version.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v gmsh > /dev/null || { echo "mesh_examples_3d.sh: needs gmsh (apt-get install gmsh)" >&2; exit 1; }
mesh() { gmsh -3 -format msh41 "$@" > /dev/null; }
mkdir -p examples/cantilever_3d/refine
for n in 1 2 3 4 6 8; do
  mesh -setnumber n "$n" examples/cantilever_3d/beam.geo -o "examples/cantilever_3d/refine/beam_n$n.msh"
done
cp examples/cantilever_3d/refine/beam_n3.msh examples/cantilever_3d/beam.msh
mesh examples/gummy_bear/bear.geo -o examples/gummy_bear/bear.msh
# The 3D precompute benchmark's mesh: 10 × 10 cells across, 84 along, 50,400 tetrahedra.
mkdir -p examples/bench_3d
mesh -setnumber n 10 -setnumber layers 84 examples/cantilever_3d/beam.geo -o examples/bench_3d/beam_50k.msh
