#!/usr/bin/env python3
"""Peer benchmark: a bed of spheres on a triangulated floor against the same bed on a plane,
in pendular and in LIGGGHTS 3.8 (`fix mesh/surface` + `fix wall/gran ... mesh`), from one run.

The bed: side x side x layers dry spheres (d = 1 mm, rho = 2500 kg/m^3, E = 1e7 Pa, nu = 0.3,
e = 0.5, mu = 0.5) on a dense cubic lattice of spacing 0.999 d (every neighbour in contact), the
bottom layer touching the floor z = 0, periodic in x and y (side 22, 22 layers: 10 648 spheres,
as `BM_BedOnFloor` in bench/bench_flow.cpp). The floor is the plane z = 0 or an STL of
cells x cells squares of two triangles each covering the periodic box (71: 10 082 triangles);
both codes read the same positions and the same STL. Each code runs `--steps` steps at
dt = 1e-6 s on one core; reported: the stepping-loop time (pendular summary.json
"wall_seconds", LIGGGHTS "Loop time") and the mesh floor's cost over the plane's in each code.

    python3 bench/peers/mesh_floor_vs_liggghts.py [--steps 2000] [--cells 71] [--pendular PATH]

Needs `liggghts` (Debian package). LIGGGHTS runs with the screen on (`-echo none`): with
`-screen none` its mesh/surface fix crashes in this build.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
RADIUS = 0.5e-3
SPACING = 1.998 * RADIUS
DENSITY, YOUNGS, POISSON, RESTITUTION, FRICTION = 2500.0, 1e7, 0.3, 0.5, 0.5
DT, SKIN = 1e-6, 5e-5


def lattice(side, layers):
    return [((x + 0.5) * SPACING, (y + 0.5) * SPACING, RADIUS + z * SPACING)
            for z in range(layers) for y in range(side) for x in range(side)]


def write_stl(path, length, cells):
    h = length / cells
    out = ["solid floor"]
    for j in range(cells):
        for i in range(cells):
            a, b, c, d = ((i * h, j * h), ((i + 1) * h, j * h), ((i + 1) * h, (j + 1) * h),
                          (i * h, (j + 1) * h))
            for tri in ((a, b, c), (a, c, d)):
                out += ["facet normal 0 0 1", "outer loop"]
                out += [f"vertex {x!r} {y!r} 0" for x, y in tri]
                out += ["endloop", "endfacet"]
    out.append("endsolid floor")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def run_pendular(exe, work, points, length, top, steps, stl):
    tag = "mesh" if stl else "plane"
    rdir = os.path.join(work, f"pendular-{tag}")
    os.makedirs(rdir, exist_ok=True)
    with open(os.path.join(rdir, "bed.csv"), "w") as f:
        f.write("x,y,z,radius\n" + "".join(f"{x!r},{y!r},{z!r},{RADIUS!r}\n" for x, y, z in points))
    floor = (f'type = "mesh"\nfile = {json.dumps(stl)}' if stl else
             'type = "plane"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]')
    scenario = f"""name = "mesh-floor-bench"
[domain]
lo = [0.0, 0.0, -0.002]
hi = [{length!r}, {length!r}, {top!r}]
periodic = [true, true, false]
[particles]
density = {DENSITY!r}
youngs_modulus = {YOUNGS!r}
poisson_ratio = {POISSON!r}
restitution = {RESTITUTION!r}
friction = {FRICTION!r}
[simulation]
time_step = {DT!r}
steps = {steps}
threads = 1
skin = {SKIN!r}
allow_initial_overlap = true
[output]
directory = "out"
vtk_interval = 0.0
series_interval = 0.0
checkpoint_interval = 0.0
progress = false
[[wall]]
{floor}
report_load = false
[[insert]]
method = "file"
file = "bed.csv"
"""
    with open(os.path.join(rdir, "scenario.toml"), "w") as f:
        f.write(scenario)
    proc = subprocess.run([exe, "run", "scenario.toml", "--quiet", "--overwrite"], cwd=rdir,
                          capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"pendular ({tag}) failed: {proc.stderr[-2000:]}")
    with open(os.path.join(rdir, "out", "summary.json")) as f:
        return float(json.load(f)["wall_seconds"])


def run_liggghts(work, points, length, top, steps, stl):
    tag = "mesh" if stl else "plane"
    rdir = os.path.join(work, f"liggghts-{tag}")
    os.makedirs(rdir, exist_ok=True)
    data = ["mesh_floor_vs_liggghts.py", "", f"{len(points)} atoms", "1 atom types", "",
            f"0.0 {length!r} xlo xhi", f"0.0 {length!r} ylo yhi", f"-0.002 {top!r} zlo zhi", "",
            "Atoms", ""]
    data += [f"{k} 1 {2 * RADIUS!r} {DENSITY!r} {x!r} {y!r} {z!r}" for k, (x, y, z) in enumerate(points, 1)]
    with open(os.path.join(rdir, "bed.data"), "w") as f:
        f.write("\n".join(data) + "\n")
    wall = ("fix             floor all mesh/surface file " + stl + " type 1\n"
            "fix             wall all wall/gran model hertz tangential history mesh n_meshes 1 "
            "meshes floor" if stl else
            "fix             wall all wall/gran model hertz tangential history primitive type 1 "
            "zplane 0.0")
    deck = f"""units           si
atom_style      granular
atom_modify     map array
boundary        p p f
newton          off
communicate     single vel yes
read_data       bed.data
neighbor        {SKIN!r} bin
neigh_modify    delay 0 every 1 check yes
fix             m1 all property/global youngsModulus peratomtype {YOUNGS!r}
fix             m2 all property/global poissonsRatio peratomtype {POISSON!r}
fix             m3 all property/global coefficientRestitution peratomtypepair 1 {RESTITUTION!r}
fix             m4 all property/global coefficientFriction peratomtypepair 1 {FRICTION!r}
pair_style      gran model hertz tangential history
pair_coeff      * *
{wall}
fix             grav all gravity 9.81 vector 0 0 -1
fix             integ all nve/sphere
timestep        {DT!r}
thermo          {steps}
run             {steps}
"""
    with open(os.path.join(rdir, "in.bed"), "w") as f:
        f.write(deck)
    proc = subprocess.run(["liggghts", "-in", "in.bed", "-log", "log.txt", "-echo", "none"],
                          cwd=rdir, capture_output=True, text=True)
    log = open(os.path.join(rdir, "log.txt"), errors="replace").read()
    m = re.search(r"Loop time of ([0-9.eE+-]+)", log)
    if proc.returncode != 0 or not m:
        sys.exit(f"LIGGGHTS ({tag}) failed (rc {proc.returncode}); see {rdir}/log.txt\n{log[-1500:]}")
    return float(m.group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--side", type=int, default=22)
    ap.add_argument("--layers", type=int, default=22)
    ap.add_argument("--cells", type=int, default=71)
    ap.add_argument("--pendular", default=os.path.join(ROOT, "build/release/apps/pendular"))
    ap.add_argument("--workdir", help="kept work directory (default: a temporary one)")
    a = ap.parse_args()
    work = a.workdir or tempfile.mkdtemp(prefix="mesh-floor-")
    os.makedirs(work, exist_ok=True)
    points = lattice(a.side, a.layers)
    length = a.side * SPACING
    top = a.layers * SPACING + 0.002
    stl = os.path.join(work, "floor.stl")
    write_stl(stl, length, a.cells)
    t = {}
    for code, run in (("pendular", lambda s: run_pendular(a.pendular, work, points, length, top, a.steps, s)),
                      ("LIGGGHTS 3.8", lambda s: run_liggghts(work, points, length, top, a.steps, s))):
        t[code] = (run(None), run(stl))
    n = len(points)
    print(f"{n} spheres on a floor of {2 * a.cells * a.cells} triangles or a plane, {a.steps} steps, 1 core")
    print(f"{'code':<14} {'plane (s)':>10} {'mesh (s)':>10} {'mesh/plane':>11} {'mesh Mps/s':>11}")
    for code, (plane, mesh) in t.items():
        print(f"{code:<14} {plane:>10.3f} {mesh:>10.3f} {mesh / plane:>11.2f} {n * a.steps / mesh / 1e6:>11.2f}")
    p, l = t["pendular"], t["LIGGGHTS 3.8"]
    print(f"pendular against LIGGGHTS on the mesh floor: {l[1] / p[1]:.2f}x faster "
          f"(plane: {l[0] / p[0]:.2f}x)")
    print(f"work directory: {work}")


if __name__ == "__main__":
    main()
