#!/usr/bin/env python3
"""Writes the STL surfaces of the wet bladed mixer (examples/scenarios/wet-bladed-mixer.toml):
a cylindrical bowl as two meshes, its side and its floor, and a four-bladed impeller. (One mesh
for the bowl would act the same: a particle in the corner where side and floor meet feels both
faces either way.) Python's standard library only;
the output is deterministic (rerun after changing a dimension below).

    python3 make_mixer_stl.py [OUT_DIR]      # default: this script's folder
"""
import math
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))
from stl_surfaces import band, ring, write_stl  # noqa: E402  (examples/scenarios/stl_surfaces.py)

BOWL_RADIUS = 0.025  # m
BOWL_HEIGHT = 0.040  # m
SEGMENTS = 64  # polygon sides of the bowl
BLADES = 4
BLADE_INNER = 0.004  # m, from the axis (no hub: the blades stand free of each other)
BLADE_OUTER = 0.021  # m, 4 mm (two particle diameters) from the bowl's side
BLADE_BOTTOM = 0.0015  # m above the floor
BLADE_TOP = 0.011  # m


def bowl_side():
    return band(ring(BOWL_RADIUS, 0.0, SEGMENTS), ring(BOWL_RADIUS, BOWL_HEIGHT, SEGMENTS))


def bowl_floor():
    rim = ring(BOWL_RADIUS, 0.0, SEGMENTS)
    return [((0.0, 0.0, 0.0), rim[k], rim[(k + 1) % SEGMENTS]) for k in range(SEGMENTS)]


def impeller():
    out = []
    for b in range(BLADES):
        a = 2 * math.pi * b / BLADES
        c, s = math.cos(a), math.sin(a)
        p = [(r * c, r * s, z) for r, z in ((BLADE_INNER, BLADE_BOTTOM), (BLADE_OUTER, BLADE_BOTTOM),
                                            (BLADE_OUTER, BLADE_TOP), (BLADE_INNER, BLADE_TOP))]
        out += [(p[0], p[1], p[2]), (p[0], p[2], p[3])]
    return out


def main():
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent
    out.mkdir(parents=True, exist_ok=True)
    write_stl(out / "bowl-side.stl", "bowl_side", bowl_side())
    write_stl(out / "bowl-floor.stl", "bowl_floor", bowl_floor())
    write_stl(out / "impeller.stl", "impeller", impeller())


if __name__ == "__main__":
    main()
