#!/usr/bin/env python3
"""Writes beam_surface.obj: the 1 m x 0.1 m x 0.1 m beam's boundary as a finer triangle grid than
the tetrahedra's faces (a render mesh for render.toml's [render]). Every vertex lies on the box,
so every one is inside the volume mesh. Usage: make_render_surface.py [NX NYZ] [-o FILE]."""
import argparse

L, H = 1.0, 0.1


def box_surface(nx, nyz):
    """Vertices and triangles (outward, counter-clockwise) of the box's six faces, shared edges
    merged; a vertex is keyed by its integer grid coordinates, so the order is stable."""
    index, verts, tris = {}, [], []
    steps = (nx, nyz, nyz)
    size = (L, H, H)

    def vertex(g):
        if g not in index:
            index[g] = len(verts)
            verts.append(tuple(size[c] * g[c] / steps[c] for c in range(3)))
        return index[g]

    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3
        for side in (0, steps[axis]):
            for i in range(steps[u]):
                for j in range(steps[v]):
                    def g(a, b):
                        c = [0, 0, 0]
                        c[axis], c[u], c[v] = side, a, b
                        return vertex(tuple(c))
                    q = [g(i, j), g(i + 1, j), g(i + 1, j + 1), g(i, j + 1)]
                    if side == 0:  # the face looks along -axis: reverse to keep it outward
                        q = q[::-1]
                    tris += [(q[0], q[1], q[2]), (q[0], q[2], q[3])]
    return verts, tris


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("nx", nargs="?", type=int, default=60)
    ap.add_argument("nyz", nargs="?", type=int, default=6)
    ap.add_argument("-o", default="beam_surface.obj")
    a = ap.parse_args()
    verts, tris = box_surface(a.nx, a.nyz)
    with open(a.o, "w", encoding="utf-8") as f:
        f.write(f"# make_render_surface.py {a.nx} {a.nyz}: {len(verts)} vertices, "
                f"{len(tris)} triangles\n")
        for x in verts:
            f.write("v " + " ".join(repr(c) for c in x) + "\n")
        for t in tris:
            f.write("f " + " ".join(str(k + 1) for k in t) + "\n")


if __name__ == "__main__":
    main()
