#!/usr/bin/env python3
"""Writes the STL surfaces of the conical hopper (examples/scenarios/hopper-conical-stl.toml):
a cylindrical bin (D = 30 mm, as the analytic silo of hopper-discharge.toml) on a cone that
narrows to the same 12 mm orifice, with a half-angle of 30 degrees from the vertical. The bin
and the cone are separate meshes: a particle feels one contact per mesh (the nearest), and where
they meet it must feel both. Python's standard library only; deterministic.

    python3 make_hopper_stl.py [OUT_DIR]      # default: this script's folder
"""
import math
import pathlib
import sys

BIN_RADIUS = 0.015  # m
ORIFICE_RADIUS = 0.006  # m
HALF_ANGLE = 30.0  # degrees from the vertical
BIN_HEIGHT = 0.06  # m above the cone
SEGMENTS = 64

CONE_HEIGHT = (BIN_RADIUS - ORIFICE_RADIUS) / math.tan(math.radians(HALF_ANGLE))


def facet(a, b, c):
    u = [b[k] - a[k] for k in range(3)]
    v = [c[k] - a[k] for k in range(3)]
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    length = math.sqrt(sum(x * x for x in n)) or 1.0
    lines = ["  facet normal {:.9g} {:.9g} {:.9g}".format(*(x / length for x in n)), "    outer loop"]
    lines += ["      vertex {:.9g} {:.9g} {:.9g}".format(*p) for p in (a, b, c)]
    lines += ["    endloop", "  endfacet"]
    return "\n".join(lines)


def write(path, name, triangles):
    text = "\n".join([f"solid {name}"] + [facet(*t) for t in triangles] + [f"endsolid {name}", ""])
    tmp = path.with_suffix(".stl.tmp")
    tmp.write_text(text)
    tmp.replace(path)


def ring(radius, z):
    return [(radius * math.cos(2 * math.pi * k / SEGMENTS), radius * math.sin(2 * math.pi * k / SEGMENTS), z)
            for k in range(SEGMENTS)]


def band(low, high):
    out = []
    for k in range(SEGMENTS):
        j = (k + 1) % SEGMENTS
        out += [(low[k], low[j], high[j]), (low[k], high[j], high[k])]
    return out


def main():
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent
    out.mkdir(parents=True, exist_ok=True)
    write(out / "cone.stl", "cone", band(ring(ORIFICE_RADIUS, 0.0), ring(BIN_RADIUS, CONE_HEIGHT)))
    write(out / "bin.stl", "bin", band(ring(BIN_RADIUS, CONE_HEIGHT), ring(BIN_RADIUS, CONE_HEIGHT + BIN_HEIGHT)))
    print(f"cone height {CONE_HEIGHT:.6g} m")


if __name__ == "__main__":
    main()
