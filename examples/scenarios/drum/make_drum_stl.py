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

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))
from stl_surfaces import band, write_stl  # noqa: E402  (examples/scenarios/stl_surfaces.py)

RADIUS = 0.030  # m
SEGMENTS = 72
Y_LOW, Y_HIGH = -0.002, 0.012  # m


def main():
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent
    out.mkdir(parents=True, exist_ok=True)
    angle = [2 * math.pi * k / SEGMENTS for k in range(SEGMENTS)]
    low = [(RADIUS * math.cos(a), Y_LOW, RADIUS * math.sin(a)) for a in angle]
    high = [(RADIUS * math.cos(a), Y_HIGH, RADIUS * math.sin(a)) for a in angle]
    write_stl(out / "drum.stl", "drum", band(low, high))


if __name__ == "__main__":
    main()
