#!/usr/bin/env python3
"""Writes the tetrahedral example meshes the project makes itself (the gmsh ones come from their
.geo files, scripts/mesh_examples_3d.sh): a bar of two materials in Vega FEM's formats, .veg with
its *MATERIAL, *SET and *REGION, and the .bou list of its clamped vertices.

The bar is a grid of cubes, each split into six tetrahedra around its main diagonal (the Kuhn
split, which neighbouring cubes share face by face), every tetrahedron positively oriented.
Deterministic (fixed ordering and number formatting), so running

    python3 examples/make_tet_meshes.py

regenerates the committed files byte-identically. Python standard library only.
"""

import itertools
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def number(value):
    """Shortest round-trip text of a coordinate, without float noise such as 0.30000000000000004."""
    value = round(value, 12) + 0.0  # + 0.0 turns -0.0 into 0.0
    text = repr(value)
    return text[:-2] if text.endswith(".0") else text


def write(relative, lines):
    path = os.path.join(HERE, relative)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="ascii", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


class BoxMesh:
    """Tetrahedra of the box [0, lx] x [0, ly] x [0, lz] in nx x ny x nz cubes; vertices numbered
    x fastest, then y, then z; tetrahedra cube by cube in the same order."""

    def __init__(self, lx, ly, lz, nx, ny, nz):
        self.n = (nx, ny, nz)
        self.vertices = [(lx * i / nx, ly * j / ny, lz * k / nz)
                         for k in range(nz + 1) for j in range(ny + 1) for i in range(nx + 1)]
        self.tets = []
        self.cube_of = []  # the cube (i, j, k) of each tetrahedron
        for k in range(nz):
            for j in range(ny):
                for i in range(nx):
                    for tet in self._cube(i, j, k):
                        self.tets.append(tet)
                        self.cube_of.append((i, j, k))

    def index(self, i, j, k):
        nx, ny, _ = self.n
        return i + (nx + 1) * (j + (ny + 1) * k)

    def _cube(self, i, j, k):
        # Paths from corner (0,0,0) to (1,1,1) along the axes in each order.
        for order in itertools.permutations(range(3)):
            corner = [0, 0, 0]
            path = [self.index(i, j, k)]
            for axis in order:
                corner[axis] = 1
                path.append(self.index(i + corner[0], j + corner[1], k + corner[2]))
            if self._volume6(path) < 0:
                path[2], path[3] = path[3], path[2]
            yield tuple(path)

    def _volume6(self, t):
        a, b, c, d = (self.vertices[v] for v in t)
        u = [b[m] - a[m] for m in range(3)]
        v = [c[m] - a[m] for m in range(3)]
        w = [d[m] - a[m] for m in range(3)]
        return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                u[2] * (v[0] * w[1] - v[1] * w[0]))


def comma_lines(indices, per_line=10):
    """1-based indices, comma separated, per_line to a line (Vega's *SET and .bou layout)."""
    return [", ".join(str(v) for v in indices[s:s + per_line])
            for s in range(0, len(indices), per_line)]


def two_material_bar():
    """A 0.4 x 0.04 x 0.04 m bar clamped at x = 0: the half at the clamp ten times as stiff as
    the free half (both rubber-like), hanging under gravity."""
    mesh = BoxMesh(0.4, 0.04, 0.04, 20, 2, 2)
    out = ["# A bar of two materials: written by examples/make_tet_meshes.py (Vega FEM .veg).",
           "# 20 x 2 x 2 cubes of 0.02 m, six tetrahedra each; x = 0 is clamped (bar.bou).",
           "*VERTICES", f"{len(mesh.vertices)} 3 0 0"]
    out += [f"{v + 1} {' '.join(number(c) for c in p)}" for v, p in enumerate(mesh.vertices)]
    out += ["", "*ELEMENTS", "TET", f"{len(mesh.tets)} 4 0"]
    out += [f"{e + 1} {' '.join(str(v + 1) for v in t)}" for e, t in enumerate(mesh.tets)]
    half = mesh.n[0] // 2
    near = [e + 1 for e, c in enumerate(mesh.cube_of) if c[0] < half]
    far = [e + 1 for e, c in enumerate(mesh.cube_of) if c[0] >= half]
    out += ["", "# ENU, density (kg/m^3), Young's modulus (Pa), Poisson's ratio",
            "*MATERIAL stiff", "ENU, 1100, 2e7, 0.4",
            "", "*MATERIAL soft", "ENU, 1100, 2e6, 0.4",
            "", "*SET near_clamp"] + comma_lines(near)
    out += ["", "*SET free_half"] + comma_lines(far)
    out += ["", "*REGION", "near_clamp, stiff", "free_half, soft"]
    write("two_material_bar/bar.veg", out)
    clamp = [v + 1 for v, p in enumerate(mesh.vertices) if p[0] == 0.0]
    write("two_material_bar/bar.bou",
          ["# The vertices at x = 0, 1-based (Vega FEM .bou), written by "
           "examples/make_tet_meshes.py"] + [line + "," for line in comma_lines(clamp)])


def hanging_box():
    """A 0.2 x 0.2 x 0.4 m box in 4 x 4 x 8 cubes (768 tetrahedra) as TetGen .node/.ele, for the
    soft body hanging from its top face (z = 0.4) of issue 27."""
    mesh = BoxMesh(0.2, 0.2, 0.4, 4, 4, 8)
    head = "# written by examples/make_tet_meshes.py: 4 x 4 x 8 cubes of 0.05 m, six tets each"
    write("hanging_box/box.node", [f"{len(mesh.vertices)} 3 0 0"] +
          [f"{v + 1} {' '.join(number(c) for c in p)}" for v, p in enumerate(mesh.vertices)] +
          [head])
    write("hanging_box/box.ele", [f"{len(mesh.tets)} 4 0"] +
          [f"{e + 1} {' '.join(str(v + 1) for v in t)}" for e, t in enumerate(mesh.tets)] +
          [head])


def main():
    two_material_bar()
    hanging_box()


if __name__ == "__main__":
    main()
