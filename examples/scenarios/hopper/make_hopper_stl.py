#!/usr/bin/env python3
"""Writes the STL surfaces of the conical hopper (examples/scenarios/hopper-conical-stl.toml):
a cylindrical bin (D = 30 mm, as the analytic silo of hopper-discharge.toml) on a cone that
narrows to the same 12 mm orifice, with a half-angle of 30 degrees from the vertical. The bin
and the cone are separate meshes (a particle where they meet feels both, as it would in one
mesh: their faces meet at 30 degrees, beyond the mesh wall's 10-degree flat_angle). Python's standard library only; deterministic.

    python3 make_hopper_stl.py [OUT_DIR]      # default: this script's folder
"""
import math
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))
from stl_surfaces import band, ring, write_stl  # noqa: E402  (examples/scenarios/stl_surfaces.py)

BIN_RADIUS = 0.015  # m
ORIFICE_RADIUS = 0.006  # m
HALF_ANGLE = 30.0  # degrees from the vertical
BIN_HEIGHT = 0.06  # m above the cone
SEGMENTS = 64

CONE_HEIGHT = (BIN_RADIUS - ORIFICE_RADIUS) / math.tan(math.radians(HALF_ANGLE))


def main():
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent
    out.mkdir(parents=True, exist_ok=True)
    write_stl(out / "cone.stl", "cone", band(ring(ORIFICE_RADIUS, 0.0, SEGMENTS), ring(BIN_RADIUS, CONE_HEIGHT, SEGMENTS)))
    write_stl(out / "bin.stl", "bin", band(ring(BIN_RADIUS, CONE_HEIGHT, SEGMENTS), ring(BIN_RADIUS, CONE_HEIGHT + BIN_HEIGHT, SEGMENTS)))
    print(f"cone height {CONE_HEIGHT:.6g} m")


if __name__ == "__main__":
    main()
