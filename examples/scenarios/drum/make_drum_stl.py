#!/usr/bin/env python3
"""Writes the STL drum of examples/scenarios/rotating-drum-mesh.toml: the cylinder of
rotating-drum.toml (R = 30 mm about the y axis) as a 72-sided prism of triangles, 5 degrees a
facet (adjacent facets differ by 5 degrees, within the mesh wall's 10-degree flat_angle, so a
particle touching two of them feels one surface). It spans y from -2 to 12 mm, past the
periodic slab y in [0, 10] mm, so that a particle at either face of the slab meets it.
Python's standard library only; deterministic.

    python3 make_drum_stl.py [OUT_DIR]      # default: this script's folder
"""
import math
import pathlib
import sys

RADIUS = 0.030  # m
SEGMENTS = 72
Y_LOW, Y_HIGH = -0.002, 0.012  # m


def facet(a, b, c):
    u = [b[k] - a[k] for k in range(3)]
    v = [c[k] - a[k] for k in range(3)]
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    length = math.sqrt(sum(x * x for x in n)) or 1.0
    lines = ["  facet normal {:.9g} {:.9g} {:.9g}".format(*(x / length for x in n)), "    outer loop"]
    lines += ["      vertex {:.9g} {:.9g} {:.9g}".format(*p) for p in (a, b, c)]
    lines += ["    endloop", "  endfacet"]
    return "\n".join(lines)


def main():
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent
    out.mkdir(parents=True, exist_ok=True)
    angle = [2 * math.pi * k / SEGMENTS for k in range(SEGMENTS)]
    low = [(RADIUS * math.cos(a), Y_LOW, RADIUS * math.sin(a)) for a in angle]
    high = [(RADIUS * math.cos(a), Y_HIGH, RADIUS * math.sin(a)) for a in angle]
    triangles = []
    for k in range(SEGMENTS):
        j = (k + 1) % SEGMENTS
        triangles += [(low[k], low[j], high[j]), (low[k], high[j], high[k])]
    text = "\n".join(["solid drum"] + [facet(*t) for t in triangles] + ["endsolid drum", ""])
    tmp = out / "drum.stl.tmp"
    tmp.write_text(text)
    tmp.replace(out / "drum.stl")


if __name__ == "__main__":
    main()
