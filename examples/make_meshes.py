#!/usr/bin/env python3
"""Writes the example meshes: structured triangle meshes of a beam and an L-shaped bracket.

Every mesh is a grid of rectangular cells, each split into two triangles with alternating
diagonals (a checkerboard pattern, so the mesh has no preferred shear direction). Formats:
gmsh ASCII 4.1 and 2.2 (.msh) and Triangle (.node/.ele). The output is deterministic (no
timestamps, fixed ordering and number formatting), so running

    python3 examples/make_meshes.py

regenerates the committed files byte-identically. Python standard library only.

In every format the vertices are numbered row by row (y outer, x inner) and the triangles cell by
cell in the same order, so a vertex or triangle index means the same thing in every file.
"""

import os

HERE = os.path.dirname(os.path.abspath(__file__))


def number(value):
    """Shortest round-trip text of a coordinate, without float noise such as 0.30000000000000004."""
    value = round(value, 12) + 0.0  # + 0.0 turns -0.0 into 0.0
    text = repr(value)
    return text[:-2] if text.endswith(".0") else text


class GridMesh:
    """A mesh on the grid x = x0 + i dx, y = y0 + j dy of the cells `inside(i, j)` accepts.

    outline: the boundary corners as grid points (i, j), counter-clockwise; curve k runs from
    corner k to corner k + 1. curve_names[k] names its physical group (None: no group).
    """

    def __init__(self, title, x0, y0, dx, dy, nx, ny, inside, outline, curve_names, surface_name,
                 warp=None):
        self.title = title
        self.surface_name = surface_name
        self.curve_names = curve_names
        cells = [(i, j) for j in range(ny) for i in range(nx) if inside(i, j)]
        used = set()
        for i, j in cells:
            used.update([(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)])
        grid = sorted(used, key=lambda p: (p[1], p[0]))
        self.index = {p: k for k, p in enumerate(grid)}
        self.vertices = [(x0 + i * dx, y0 + j * dy) for i, j in grid]
        if warp is not None:  # a mapped grid: same topology, vertices moved by warp(x, y)
            self.vertices = [warp(x, y) for x, y in self.vertices]
        self.triangles = []
        for i, j in cells:
            a, b = self.index[(i, j)], self.index[(i + 1, j)]
            c, d = self.index[(i + 1, j + 1)], self.index[(i, j + 1)]
            if (i + j) % 2 == 0:  # diagonal a-c
                self.triangles += [(a, b, c), (a, c, d)]
            else:  # diagonal b-d
                self.triangles += [(a, b, d), (b, c, d)]
        self.corners = [self.index[p] for p in outline]
        self.curves = []  # vertex chains from corner k to corner k + 1
        for k, (start, end) in enumerate(zip(outline, outline[1:] + outline[:1])):
            di = (end[0] > start[0]) - (end[0] < start[0])
            dj = (end[1] > start[1]) - (end[1] < start[1])
            steps = max(abs(end[0] - start[0]), abs(end[1] - start[1]))
            chain = [self.index[(start[0] + s * di, start[1] + s * dj)] for s in range(steps + 1)]
            self.curves.append(chain)
        self.boundary = sorted({v for chain in self.curves for v in chain})

    # Physical tags: the named curves 1, 2, ... in curve order, then the surface.
    def physicals(self):
        tags, tag = [], 0
        for k, name in enumerate(self.curve_names):
            if name is not None:
                tag += 1
                tags.append((1, tag, name, k))
        tags.append((2, tag + 1, self.surface_name, None))
        return tags

    def curve_physical(self, k):
        return [tag for dim, tag, _, curve in self.physicals() if dim == 1 and curve == k]

    def surface_physical(self):
        return [tag for dim, tag, _, _ in self.physicals() if dim == 2]

    def bbox(self, vertex_ids):
        xs = [self.vertices[v][0] for v in vertex_ids]
        ys = [self.vertices[v][1] for v in vertex_ids]
        return [min(xs), min(ys), 0.0, max(xs), max(ys), 0.0]

    def physical_names(self, out):
        out.append("$PhysicalNames")
        out.append(str(len(self.physicals())))
        for dim, tag, name, _ in self.physicals():
            out.append(f'{dim} {tag} "{name}"')
        out.append("$EndPhysicalNames")

    # Only elements in physical groups are saved, as gmsh does when a model has physical groups.
    def line_blocks(self):
        return [(k, chain) for k, chain in enumerate(self.curves) if self.curve_names[k]]

    def write_msh41(self, path):
        out = ["$MeshFormat", "4.1 0 8", "$EndMeshFormat"]
        self.physical_names(out)
        out.append("$Entities")
        n = len(self.corners)
        out.append(f"{n} {n} 1 0")
        for k, v in enumerate(self.corners):
            x, y = self.vertices[v]
            out.append(f"{k + 1} {number(x)} {number(y)} 0 0")
        # tag, bounding box, physical tags, bounding entities (signed: start +, end -)
        for k, chain in enumerate(self.curves):
            fields = [k + 1] + [number(c) for c in self.bbox(chain)]
            phys = self.curve_physical(k)
            fields += [len(phys)] + phys + [2, k + 1, -((k + 1) % n + 1)]
            out.append(" ".join(map(str, fields)))
        fields = [1] + [number(c) for c in self.bbox(range(len(self.vertices)))]
        phys = self.surface_physical()
        fields += [len(phys)] + phys + [n] + list(range(1, n + 1))
        out.append(" ".join(map(str, fields)))
        out.append("$EndEntities")

        nv = len(self.vertices)
        out += ["$Nodes", f"1 {nv} 1 {nv}", f"2 1 0 {nv}"]
        out += [str(v + 1) for v in range(nv)]
        out += [f"{number(x)} {number(y)} 0" for x, y in self.vertices]
        out.append("$EndNodes")

        blocks = self.line_blocks()
        num_lines = sum(len(chain) - 1 for _, chain in blocks)
        total = num_lines + len(self.triangles)
        out += ["$Elements", f"{len(blocks) + 1} {total} 1 {total}"]
        tag = 0
        for k, chain in blocks:
            out.append(f"1 {k + 1} 1 {len(chain) - 1}")
            for a, b in zip(chain, chain[1:]):
                tag += 1
                out.append(f"{tag} {a + 1} {b + 1}")
        out.append(f"2 1 2 {len(self.triangles)}")
        for t in self.triangles:
            tag += 1
            out.append(f"{tag} {t[0] + 1} {t[1] + 1} {t[2] + 1}")
        out.append("$EndElements")
        write(path, out)

    def write_msh22(self, path):
        out = ["$MeshFormat", "2.2 0 8", "$EndMeshFormat"]
        self.physical_names(out)
        nv = len(self.vertices)
        out += ["$Nodes", str(nv)]
        out += [f"{v + 1} {number(x)} {number(y)} 0" for v, (x, y) in enumerate(self.vertices)]
        out.append("$EndNodes")
        blocks = self.line_blocks()
        total = sum(len(chain) - 1 for _, chain in blocks) + len(self.triangles)
        out += ["$Elements", str(total)]
        tag = 0
        for k, chain in blocks:
            (phys,) = self.curve_physical(k)
            for a, b in zip(chain, chain[1:]):
                tag += 1
                out.append(f"{tag} 1 2 {phys} {k + 1} {a + 1} {b + 1}")
        (phys,) = self.surface_physical()
        for t in self.triangles:
            tag += 1
            out.append(f"{tag} 2 2 {phys} 1 {t[0] + 1} {t[1] + 1} {t[2] + 1}")
        out.append("$EndElements")
        write(path, out)

    def write_triangle(self, stem):
        boundary = set(self.boundary)
        out = [f"# {self.title}: vertices, written by examples/make_meshes.py",
               "# <#vertices> <dimension> <#attributes> <#boundary markers>",
               f"{len(self.vertices)} 2 0 1"]
        out += [f"{v + 1} {number(x)} {number(y)} {1 if v in boundary else 0}"
                for v, (x, y) in enumerate(self.vertices)]
        write(stem + ".node", out)
        out = [f"# {self.title}: triangles, written by examples/make_meshes.py",
               "# <#triangles> <nodes per triangle> <#attributes>",
               f"{len(self.triangles)} 3 0"]
        out += [f"{e + 1} {t[0] + 1} {t[1] + 1} {t[2] + 1}" for e, t in enumerate(self.triangles)]
        write(stem + ".ele", out)


def write(relative, lines):
    path = os.path.join(HERE, relative)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="ascii", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


def beam(nx, ny, groups=("clamp", "tip", "top", "bottom")):
    """The cantilever: x in [0, 1] m, y in [-0.05, 0.05] m, clamped at x = 0, tip at x = 1."""
    names = {"bottom": None, "tip": None, "top": None, "clamp": None}
    for g in groups:
        names[g] = g
    return GridMesh(f"beam {nx} x {ny}", 0.0, -0.05, 1.0 / nx, 0.1 / ny, nx, ny,
                    lambda i, j: True, [(0, 0), (nx, 0), (nx, ny), (0, ny)],
                    [names["bottom"], names["tip"], names["top"], names["clamp"]], "beam")


def bracket():
    """An L of [0, 0.4] x [0, 0.1] and [0, 0.1] x [0, 0.4] m, clamped at y = 0.4, tip at x = 0.4."""
    n, arm = 40, 10  # cells of 0.01 m
    return GridMesh("L bracket", 0.0, 0.0, 0.01, 0.01, n, n,
                    lambda i, j: i < arm or j < arm,
                    [(0, 0), (n, 0), (n, arm), (arm, arm), (arm, n), (0, n)],
                    [None, "tip", None, None, "clamp", None], "bracket")


def cook_membrane(n):
    """Cook's membrane: the tapered plate with corners (0, 0), (48, 44), (48, 60), (0, 44) m, an
    n x n grid mapped onto it, clamped at x = 0, sheared on the edge x = 48."""
    def warp(xi, eta):
        return (48.0 * xi, 44.0 * xi + eta * (44.0 - 28.0 * xi))
    return GridMesh(f"Cook's membrane {n} x {n}", 0.0, 0.0, 1.0 / n, 1.0 / n, n, n,
                    lambda i, j: True, [(0, 0), (n, 0), (n, n), (0, n)],
                    [None, "load", None, "clamp"], "membrane", warp=warp)


def main():
    cantilever = beam(80, 10)
    cantilever.write_msh41("cantilever/beam.msh")
    cantilever.write_msh22("cantilever/beam_v22.msh")
    cantilever.write_triangle("cantilever/beam")
    for nx, ny in [(20, 2), (40, 4), (80, 8), (160, 16)]:
        beam(nx, ny).write_msh41(f"cantilever/refine/beam_{nx}x{ny}.msh")
    lb = bracket()
    lb.write_msh41("lbracket/bracket.msh")
    lb.write_triangle("lbracket/bracket")
    beam(200, 25, groups=("clamp", "tip")).write_msh41("bench/beam_10k.msh")
    cook_membrane(24).write_msh41("cook_membrane/membrane.msh")


if __name__ == "__main__":
    main()
