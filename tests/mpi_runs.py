#!/usr/bin/env python3
"""pendular on several processes (docs/cli.md, "Several processes"): MPIEXEC -n N pendular ...
must give what one process gives, written once, and end every process cleanly on bad input or a
failure. Usage: mpi_runs.py MPIEXEC PENDULAR N [MPIEXEC_FLAG ...].

Checked at N processes, against the same command on one process without a launcher:
  1. a sweep's table, row for row (the points dealt out over the processes, collected by the root);
  2. a sweep resumed from a one-process start: "resumed K of M", the table the same again;
  3. a bad input: exit 2 with its message once (printed by the root alone);
  4. a point that fails (an energy gain under --check): exit 1, the failure's message once;
  5. a command that shares no work (check, collide) runs once: one report, one output file;
  6. a fit (each set of collisions shared): the one-process fit;
  7. a study (its runs shared): the one-process table and runs;
  8. one scenario decomposed over the processes: its series within 1e-9 of one process's, each
     process's account in summary.json, a checkpoint of N processes continued on one and one
     process's on N (the series of the uninterrupted run within 1e-9), the last frame holding
     one process's particles and lines, the oblique collision's restitution (to 1e-12) and the
     cradle chain's outcome, a staged run and a pour within 1e-9 of one process's, and a
     draining hopper's regions cut anew during the run;
  9. a sweep interrupted by SIGINT to the launcher keeps every finished point, and the rerun
     completes the table of one process."""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

mpiexec, pendular, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
flags = sys.argv[4:]
failures = []
# Waiting processes yield their core: more processes than cores would otherwise spin against
# each other at every message.
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1", OMPI_MCA_mpi_yield_when_idle="1")


def alone(args):
    return subprocess.run([pendular] + args, capture_output=True, text=True, timeout=300, env=env)


def launched(args):
    return subprocess.run([mpiexec, "-n", str(n)] + flags + [pendular] + args,
                          capture_output=True, text=True, timeout=300, env=env)


def check(condition, what, detail=""):
    if not condition:
        failures.append(what)
        print(f"FAIL ({n} processes): {what}\n{detail[:2000]}")


def read(path):
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError:
        return None


def rows(directory):
    with open(os.path.join(directory, "sweep.csv")) as f:
        return [line for line in f.read().splitlines() if line and not line.startswith("#")]


work = tempfile.mkdtemp(prefix=f"pendular-mpi-{n}-")
try:
    sweep = ["sweep", "--models", "easo,washino,davis-og,davis-pgt", "--stokes", "0.3:12:12",
             "--no-plot", "--threads", "1", "--out"]
    reference = os.path.join(work, "one-process")
    r = alone(sweep + [reference])
    check(r.returncode == 0, "the one-process sweep", r.stderr)

    # 1. The table of one process, from N.
    out = os.path.join(work, "shared")
    r = launched(sweep + [out])
    check(r.returncode == 0, "the sweep exits 0", r.stdout + r.stderr)
    check(rows(out) == rows(reference), "the sweep's table equals one process's")
    check(r.stdout.count("pendular sweep") == 1, "the sweep reports once", r.stdout)
    check(len(os.listdir(os.path.join(out, "points"))) == 96, "every point recorded once")

    # 2. Resumed from a one-process start of the same sweep (every other point of it kept).
    out = os.path.join(work, "resumed")
    shutil.copytree(reference, out)
    for name in sorted(os.listdir(os.path.join(out, "points")))[::2]:
        os.remove(os.path.join(out, "points", name))
    os.remove(os.path.join(out, "sweep.csv"))
    r = launched(sweep + [out])
    check(r.returncode == 0 and "resumed         48 of 96 points" in r.stdout,
          "the resumed sweep says what it took", r.stdout + r.stderr)
    check(os.path.exists(os.path.join(out, "sweep.csv")) and rows(out) == rows(reference),
          "the resumed table equals one process's")

    # 3. Bad input: exit 2, its message once.
    r = launched(["sweep", "--models", "nosuch", "--no-plot", "--out", os.path.join(work, "bad")])
    check(r.returncode == 2, "a bad input exits 2", r.stderr)
    check(r.stderr.count("unknown model 'nosuch'") == 1, "a bad input's message once", r.stderr)
    r = launched(["check", os.path.join(work, "none.toml")])
    check(r.returncode == 2 and r.stderr.count("cannot read") == 1,
          "check of a missing file: exit 2, once", r.stderr)

    # 4. A failing point: exit 1, its message once, from whichever process ran it.
    failing = ["sweep", "--force", "--check", "--set", "run.time_step=1e-4", "--set",
               "run.adaptive_time_step=false", "--models", "easo", "--speeds", "0.05,0.1,0.5",
               "--no-plot", "--threads", "1", "--out"]
    one = alone(failing + [os.path.join(work, "failing-1")])
    r = launched(failing + [os.path.join(work, "failing-n")])
    check(r.returncode == 1, "a failing point exits 1", r.stderr)
    message = one.stderr.strip().splitlines()[-1] if one.stderr.strip() else "?"
    check(r.stderr.count("the collision gained energy") == 1 and message in r.stderr,
          "a failing point: one process's message, once", r.stderr + "\n--- one process:\n" + message)

    # 5. Commands that share no work run on the root alone.
    r = launched(["check"])
    check(r.returncode == 0 and (r.stdout + r.stderr).count(": ok") == 1, "check reports once",
          r.stdout + r.stderr)
    collide_out = os.path.join(work, "trajectory.csv")
    r = launched(["collide", "--trajectory", collide_out])
    check(r.returncode == 0 and os.path.exists(collide_out), "collide runs once", r.stderr)

    # 6. A fit: every process runs its share of each set of collisions and the same optimiser;
    # the root reports the one-process fit.
    source = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    case = os.path.join(source, "examples", "stokes-cradle-ss-3000cp.toml")
    table = os.path.join(work, "measurements.csv")
    alone(["analyze", os.path.join(source, "examples", "tracks"), "--config", case, "--table",
           table, "--no-plot"])
    fit = ["fit", table, "--model", "davis-pgt", "--config", case, "--no-plot", "--json",
           "--threads", "1"]

    def fitted(result):
        try:
            j = json.loads(result.stdout)
        except ValueError:
            return None
        for f in j.get("models", []):
            f.pop("seconds", None)
        return j
    one, r = alone(fit), launched(fit)
    check(r.returncode == 0 and fitted(r) is not None and fitted(r) == fitted(one),
          "the fit equals one process's", r.stdout[:1000] + r.stderr)

    # 7. A study: its runs dealt out, the root's study.csv and each run's series those of one
    # process.
    drum = [os.path.join(source, "examples", "scenarios", "rotating-drum.toml"), "--quiet",
            "--set", "simulation.duration=0.03", "--set", "insert[0].count=300", "--set",
            "analysis.interval=0.005", "--set", "output.vtk_interval=0.01"]
    one_dir, shared_dir = os.path.join(work, "study-1"), os.path.join(work, "study-n")
    alone(["run"] + drum + ["--set", f'output.directory="{one_dir}"'])
    r = launched(["run"] + drum + ["--set", f'output.directory="{shared_dir}"'])
    check(r.returncode == 0, "the study exits 0", r.stderr)
    same = all(read(os.path.join(one_dir, *p)) == read(os.path.join(shared_dir, *p))
               for p in [("study.csv",)] + [(f"study-0{k}", "series.csv") for k in range(4)])
    check(same, "the study's table and runs equal one process's")
    # 8. One scenario's domain decomposed over the processes: a wet settling bed's series within
    # 1e-9 of one process's, written once, with each process's account in summary.json; what
    # a decomposed run does not write yet is refused, once.
    bed = [os.path.join(source, "examples", "scenarios", "settling-bed.toml"), "--quiet",
           "--set", "simulation.duration=0.02", "--set", 'model.name="washino"',
           # 100 cP: at the default 3000 cP the sliding lubrication needs a step below 1.4 us.
           "--set", "liquid.viscosity=0.1",
           "--set", "insert[0].liquid_content=0.01", "--set", "output.vtk_interval=0.01",
           "--set", "output.checkpoint_interval=0", "--set", "output.series_interval=0.0005"]
    one_dir, split_dir = os.path.join(work, "bed-1"), os.path.join(work, "bed-n")
    r = alone(["run"] + bed + ["--set", f'output.directory="{one_dir}"'])
    check(r.returncode == 0, "the one-process bed", r.stderr)
    r = launched(["run"] + bed + ["--set", f'output.directory="{split_dir}"'])
    check(r.returncode == 0, "the decomposed bed exits 0", r.stdout + r.stderr)

    def series(directory):
        with open(os.path.join(directory, "series.csv")) as f:
            lines = [line.split(",") for line in f.read().splitlines() if line]
        return lines[0], [[float(x) for x in row] for row in lines[1:]]

    header, one_rows = series(one_dir)
    _, split_rows = series(split_dir)
    worst = max((abs(a - b) / max(abs(a), abs(b)) for ra, rb in zip(one_rows, split_rows)
                 for a, b in zip(ra, rb) if max(abs(a), abs(b)) > 0), default=0.0)
    check(len(one_rows) == len(split_rows) and worst <= 1e-9,
          f"the decomposed bed's series within 1e-9 of one process's (worst {worst:.3g})")
    # The last frame: the whole run's particles (by id) where one process has them, and the
    # same contact and bridge lines.
    def frame(directory):
        r = subprocess.run([sys.executable, os.path.join(source, "tests", "read_vtp.py"),
                            os.path.join(directory, "particles_0000005000.vtp")],
                           capture_output=True, text=True, timeout=120)
        return json.loads(r.stdout) if r.returncode == 0 else None

    one_frame, split_frame = frame(one_dir), frame(split_dir)
    same_frame = one_frame is not None and split_frame is not None
    if same_frame:
        where = {i: x for i, x in zip(one_frame["point_data"]["id"], one_frame["points"])}
        moved = max(max(abs(a - b) for a, b in zip(where[i], x))
                    for i, x in zip(split_frame["point_data"]["id"], split_frame["points"]))
        same_frame = (len(where) == len(split_frame["points"]) and moved <= 1e-12 and
                      len(one_frame["lines"]) == len(split_frame["lines"]))
    check(same_frame, "the decomposed bed's last frame holds one process's particles and lines")
    # The same run with its frames as one piece per process (output.vtk_pieces): the same
    # series, and the pieces put together hold the gathered frame's particles (each once, the
    # other pieces' line ends marked as duplicates) and lines, with the same values.
    pieces_dir = os.path.join(work, "bed-pieces")
    r = launched(["run"] + bed + ["--set", "output.vtk_pieces=true",
                                  "--set", f'output.directory="{pieces_dir}"'])
    check(r.returncode == 0, "the decomposed bed in pieces exits 0", r.stdout + r.stderr)
    check(read(os.path.join(pieces_dir, "series.csv")) == read(os.path.join(split_dir, "series.csv")),
          "the frames' pieces leave the series as it is")
    r = subprocess.run([sys.executable, os.path.join(source, "tests", "read_vtp.py"),
                        os.path.join(pieces_dir, "particles_0000005000.pvtp")],
                       capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, "the .pvtp and its pieces read", r.stderr)
    if r.returncode == 0 and split_frame is not None:
        pieced = json.loads(r.stdout)
        ghost = pieced["point_data"]["vtkGhostType"]
        arrays = [k for k in split_frame["point_data"]]

        def particles(frame, keep):
            return {frame["point_data"]["id"][k]: (frame["points"][k],
                                                   [frame["point_data"][a][k] for a in arrays])
                    for k in range(len(frame["points"])) if keep(k)}

        own = particles(pieced, lambda k: ghost[k] == 0)
        whole = particles(split_frame, lambda k: True)
        check(pieced["pieces"] == n and own == whole and
              sum(ghost) == len(pieced["points"]) - len(whole),
              "the pieces hold each particle once, with the gathered frame's values",
              f"{len(own)} own points, {len(whole)} in the gathered frame")

        def lines(frame):
            ids = frame["point_data"]["id"]
            out = {}
            verts = len(frame["verts"])
            for k, (a, b) in enumerate(frame["lines"]):
                out[tuple(sorted((ids[a], ids[b])))] = [
                    frame["cell_data"][name][verts + k] for name in sorted(frame["cell_data"])]
            return out

        pieced_lines, whole_lines = lines(pieced), lines(split_frame)
        agree = pieced_lines.keys() == whole_lines.keys() and all(
            abs(x - y) <= 1e-12 * max(abs(x), abs(y)) for key in whole_lines
            for x, y in zip(pieced_lines[key], whole_lines[key]))
        check(len(pieced["lines"]) == len(split_frame["lines"]) and agree,
              "the pieces hold the gathered frame's lines (each once) and their values")
    with open(os.path.join(pieces_dir, "particles.pvd")) as f:
        check("particles_0000005000.pvtp" in f.read(), "the .pvd lists the .pvtp frames")
    with open(os.path.join(split_dir, "summary.json")) as f:
        summary = json.load(f)
    check(n == 1 or (summary.get("processes") == n and len(summary.get("ranks", [])) == n and
                     sum(r["own_particles"] for r in summary["ranks"]) == summary["particles"]),
          "summary.json accounts for every process", json.dumps(summary)[:1500])
    # A checkpoint of N processes continues on one, and one process's on N: both to the
    # uninterrupted run's series within 1e-9.
    def worst_against(reference, directory):
        """The largest relative difference of two runs' series (infinite where the rows differ
        in number or a series is missing)."""
        try:
            _, rows_there = series(reference)
            _, rows_here = series(directory)
        except OSError:
            return float("inf")
        if len(rows_here) != len(rows_there):
            return float("inf")
        return max((abs(a - b) / max(abs(a), abs(b)) for ra, rb in zip(rows_there, rows_here)
                    for a, b in zip(ra, rb) if max(abs(a), abs(b)) > 0), default=0.0)

    half = ["--set", "simulation.duration=0.01", "--set", "output.checkpoint_interval=0.005"]
    for first, then, name in [(launched, alone, "n-then-1"), (alone, launched, "1-then-n")]:
        d = os.path.join(work, f"bed-{name}")
        r = first(["run"] + bed + half + ["--set", f'output.directory="{d}"'])
        check(r.returncode == 0, f"the first half ({name})", r.stdout + r.stderr)
        r = then(["run"] + bed + ["--restart", "--set", f'output.directory="{d}"'])
        check(r.returncode == 0, f"the restart ({name})", r.stdout + r.stderr)
        worst = worst_against(one_dir, d)
        check(worst <= 1e-9, f"restarted on another process count ({name}): series within 1e-9 "
              f"of the uninterrupted run (worst {worst:.3g})")
    # Few bodies over N regions (the shipped scenarios without their [study]): the oblique
    # collision's restitution and the cradle chain's outcome those of one process.
    for name, keys in [("oblique-wet-collision", ["normal_restitution", "outcome"]),
                       ("stokes-cradle-chain", ["outcome", "pattern", "v3_over_v0"])]:
        with open(os.path.join(source, "examples", "scenarios", f"{name}.toml")) as f:
            text = f.read()
        few = os.path.join(work, f"{name}.toml")
        with open(few, "w") as f:
            f.write(text[:text.index("\n[study]")] + "\n")
        results = []
        for runner, tag in [(alone, "1"), (launched, "n")]:
            d = os.path.join(work, f"{name}-{tag}")
            r = runner(["run", few, "--quiet", "--set", "output.vtk_interval=0",
                        "--set", f'output.directory="{d}"'])
            check(r.returncode == 0, f"{name} on {tag} process(es)", r.stdout + r.stderr)
            try:
                with open(os.path.join(d, "summary.json")) as f:
                    found = {x["name"]: x.get("value", x.get("text"))
                             for x in json.load(f)["analysis"]["results"]}
            except (OSError, KeyError, ValueError):
                found = {}
            results.append(found)
        agree = all(k in results[0] and k in results[1] for k in keys) and all(
            results[0][k] == results[1][k] if isinstance(results[0][k], str) else
            abs(results[0][k] - results[1][k]) <= 1e-12 * abs(results[0][k]) for k in keys)
        check(agree, f"{name} over the processes gives one process's results", str(results))

    # SIGINT to the launcher stops every process of a decomposed run at one step with a
    # checkpoint, and the restart completes the run: every row once, in time order, the liquid
    # kept. (Over this many steps a decomposed run and one process's part by round-off grown
    # chaotic: the bed itself is compared above, over a short run.)
    d = os.path.join(work, "bed-interrupted")
    long_bed = ["run"] + bed + ["--set", "simulation.duration=0.2", "--set",
                                "output.vtk_interval=0", "--set",
                                "output.checkpoint_interval=0.01", "--set",
                                f'output.directory="{d}"']
    proc = subprocess.Popen([mpiexec, "-n", str(n)] + flags + [pendular] + long_bed,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
    # Signalled once the run is stepping (its first checkpoint is on disk), so that neither a
    # slow start nor a fast machine finishing first makes the signal miss the run.
    started = time.monotonic()
    while (not os.path.exists(os.path.join(d, "checkpoint.bin")) and proc.poll() is None
           and time.monotonic() - started < 60):
        time.sleep(0.02)
    # To the processes, as Ctrl-C in a terminal (the whole foreground group) or Slurm's
    # `scancel --signal=INT` deliver it: OpenMPI's mpirun, signalled alone, ends them itself.
    subprocess.run(["pkill", "-INT", "-P", str(proc.pid)], check=False)
    _, err = proc.communicate(timeout=120)
    check("interrupted at step" in err and err.count("interrupted at step") == 1,
          "SIGINT stops the decomposed run at a checkpoint, reported once", err)
    r = launched(long_bed + ["--restart"])
    check(r.returncode == 0, "the decomposed bed continues after SIGINT", r.stderr)
    header_row, rows_after = series(d)
    times = [row[0] for row in rows_after]
    column = {name: k for k, name in enumerate(header_row)}
    liquid = [row[column["total_liquid"]] - row[column["wall_film_taken"]] +
              row[column["removed_liquid"]] for row in rows_after]
    check(len(rows_after) == 401 and all(b > a for a, b in zip(times, times[1:])),
          f"the restarted run's series: every row once, in order ({len(rows_after)} rows)")
    check(bool(liquid) and max(abs(v - liquid[0]) for v in liquid) <= 1e-12 * liquid[0],
          "the restarted run keeps the liquid to 1e-12")

    # A staged run (a wall removed, gravity changed, particles deleted and inserted at the
    # stage's start) and a run that pours: each change made on the whole run, then dealt out
    # again; the series within 1e-9 of one process's, the same particles inserted.
    staged = os.path.join(work, "staged-bed.toml")
    with open(os.path.join(source, "examples", "scenarios", "settling-bed.toml")) as f:
        text = f.read()
    with open(staged, "w") as f:
        f.write(text + """
[[wall]]
name = "lid"
type = "plane"
point = [0.0, 0.0, 0.0299]
normal = [0.0, 0.0, -1.0]

[[stage]]
name = "lighter"
duration = 0.004
gravity = [0.0, 0.0, -5.0]
remove_walls = ["lid"]
[[stage.delete]]
region = "box"
lo = [0.0, 0.0, 0.01]
hi = [0.012, 0.006, 0.03]
[[stage.insert]]
method = "random"
region = "box"
lo = [0.0, 0.006, 0.025]
hi = [0.012, 0.012, 0.0295]
radius = 0.0004
count = 30
liquid_content = 0.01
seed = 7
""")
    column = os.path.join(work, "pour-column.toml")
    with open(column, "w") as f:
        f.write(text[:text.index("[[insert]]")] + """
[[pour]]
region = "box"
lo = [0.0, 0.0, 0.02]
hi = [0.012, 0.012, 0.029]
radius = 0.0005
rate = 20000.0
interval = 0.002
end = 0.016
velocity = [0.0, 0.0, -0.2]
liquid_content = 0.01
""")
    # Then the first part on N processes and the rest, from its checkpoint, on one: the staged
    # run's last stage grows on the restart, the pour's run goes on to more batches.
    for scenario, name, length, shorter in [
            (staged, "staged", ["simulation.duration=0.012", "stage[0].duration=0.008"],
             ["stage[0].duration=0.004"]),
            (column, "poured", ["simulation.duration=0.02"], ["simulation.duration=0.01"])]:
        args = ["run", scenario, "--quiet", "--set", 'model.name="washino"',
                "--set", "liquid.viscosity=0.1",
                "--set", "output.vtk_interval=0", "--set", "output.checkpoint_interval=0.005",
                "--set", "output.series_interval=0.0005"]
        for key in length:
            args += ["--set", key]
        if name == "staged":
            args += ["--set", "insert[0].liquid_content=0.01"]
        one, split = os.path.join(work, f"{name}-1"), os.path.join(work, f"{name}-n")
        r = alone(args + ["--set", f'output.directory="{one}"'])
        check(r.returncode == 0, f"the {name} run on one process", r.stdout + r.stderr)
        r = launched(args + ["--set", f'output.directory="{split}"'])
        check(r.returncode == 0, f"the {name} run decomposed", r.stdout + r.stderr)
        worst = worst_against(one, split)
        check(len(series(one)[1]) > 20 and worst <= 1e-9,
              f"the {name} run decomposed: series within 1e-9 of one process's (worst "
              f"{worst:.3g})")
        try:
            with open(os.path.join(one, "summary.json")) as f:
                s_one = json.load(f)
            with open(os.path.join(split, "summary.json")) as f:
                s_split = json.load(f)
            same = all(s_one.get(key) == s_split.get(key) for key in ["particles", "pours"])
        except (OSError, ValueError):
            same = False
        check(same, f"the {name} run decomposed: the particles and pours of one process")
        d = os.path.join(work, f"{name}-n-then-1")
        first = args + [x for key in shorter for x in ["--set", key]]
        r = launched(first + ["--set", f'output.directory="{d}"'])
        check(r.returncode == 0, f"the {name} run's first part decomposed", r.stdout + r.stderr)
        r = alone(args + ["--restart", "--set", f'output.directory="{d}"'])
        check(r.returncode == 0, f"the {name} run's restart on one process", r.stdout + r.stderr)
        worst = worst_against(one, d)
        check(worst <= 1e-9, f"the {name} run's restart on one process: series within 1e-9 of "
              f"the uninterrupted run (worst {worst:.3g})")

    # A hopper draining: the costs move, so the regions are cut anew during the run (the cost
    # model's 10 % rule), not only at the start.
    with open(os.path.join(source, "examples", "scenarios", "hopper-discharge.toml")) as f:
        text = f.read()
    hopper = os.path.join(work, "hopper.toml")
    with open(hopper, "w") as f:
        f.write((text[:text.index("\n[study]")] if "\n[study]" in text else text) + "\n")
    d = os.path.join(work, "hopper")
    r = launched(["run", hopper, "--quiet", "--set", "simulation.duration=0.15", "--set",
                  "output.vtk_interval=0", "--set", f'output.directory="{d}"'])
    check(r.returncode == 0, "the draining hopper decomposed", r.stdout + r.stderr)
    try:
        with open(os.path.join(d, "summary.json")) as f:
            cuts = [rank["balances"] for rank in json.load(f)["ranks"]]
    except (OSError, KeyError, ValueError):
        cuts = []
    check(n == 1 or (len(cuts) == n and min(cuts) >= 3),
          f"the draining hopper's regions cut anew during the run ({cuts})")
    # Cut by measured time instead: the run completes with every particle accounted for.
    r = launched(["run", hopper, "--quiet", "--set", "simulation.duration=0.15", "--set",
                  'simulation.balance="time"', "--set", "output.vtk_interval=0", "--set",
                  f'output.directory="{d}-timed"', "--overwrite"])
    check(r.returncode == 0, "the draining hopper cut by measured time", r.stdout + r.stderr)
    try:
        with open(os.path.join(f"{d}-timed", "summary.json")) as f:
            timed = json.load(f)
        accounted = n == 1 or (sum(x["own_particles"] for x in timed["ranks"]) ==
                               timed["particles"] and min(x["balances"] for x in timed["ranks"]) >= 2)
    except (OSError, KeyError, ValueError):
        accounted = False
    check(accounted, "the hopper cut by measured time: cut anew, every particle accounted for")

    # 9. SIGINT to the launcher: the finished points kept; the rerun gives one process's table.
    long_sweep = ["sweep", "--stokes", "0.2:12:600", "--no-plot", "--threads", "1", "--out"]
    out = os.path.join(work, "interrupted")
    proc = subprocess.Popen([mpiexec, "-n", str(n)] + flags + [pendular] + long_sweep + [out],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
    time.sleep(1.5)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    kept = len(os.listdir(os.path.join(out, "points"))) if os.path.isdir(os.path.join(out, "points")) else 0
    r = launched(long_sweep + [out])
    check(r.returncode == 0, "the rerun after SIGINT completes", r.stderr)
    fresh = os.path.join(work, "not-interrupted")
    alone(long_sweep + [fresh])
    check(rows(out) == rows(fresh), "the interrupted sweep's rerun equals one process's table")
    print(f"SIGINT after 1.5 s: {kept} of 4800 points kept; "
          f"{'resumed' if 'resumed' in r.stdout else 'nothing resumed'} on the rerun")
finally:
    shutil.rmtree(work, ignore_errors=True)

print(f"{n} processes: {len(failures)} failure(s)")
sys.exit(1 if failures else 0)
