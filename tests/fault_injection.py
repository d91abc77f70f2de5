#!/usr/bin/env python3
"""Fault injection (docs/hardening.md): a short run and a small sweep killed at random moments,
random bytes flipped in checkpoints and sweep points, and a disk that fills up (a file-size
limit, and a small tmpfs where this user may mount one). After each fault the program must give
the uninterrupted results (after --restart, or by resuming the sweep) or refuse with a clear
message (exit 2, or exit 1 naming the file that could not be written) -- never a silent
difference. Usage: fault_injection.py PENDULAR SOURCE_DIR [SEED]."""
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

pendular, source = sys.argv[1], sys.argv[2]
seed = int(sys.argv[3]) if len(sys.argv) > 3 else 20261220
rng = random.Random(seed)
scenario = os.path.join(source, "examples", "scenarios", "settling-bed.toml")
failures = []


def run(args, **kw):
    return subprocess.run([pendular] + args, capture_output=True, text=True, timeout=300, **kw)


def bed(out, steps, extra=()):
    # Checkpoints and frames every 100 steps, rows every 20: kills land between all of them.
    return ["run", scenario, "--quiet", "--set", f"simulation.steps={steps}",
            "--set", "output.checkpoint_interval=4e-4", "--set", "output.vtk_interval=4e-4",
            "--set", "output.series_interval=8e-5", "--set", f'output.directory="{out}"', *extra]


def read(path):
    with open(path, "rb") as f:
        return f.read()


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


def same_outputs(a, b, what):
    for name in ("checkpoint.bin", "series.csv", "particles.pvd"):
        check(read(os.path.join(a, name)) == read(os.path.join(b, name)), f"{what}: {name} differs")


work = tempfile.mkdtemp(prefix="pendular-faults-")
try:
    steps = 1500
    straight = os.path.join(work, "straight")
    r = run(bed(straight, steps))
    check(r.returncode == 0, f"straight run: {r.stderr}")

    # 1. SIGKILL at random moments, then continue until done: the straight run's bits.
    for k in range(4):
        out = os.path.join(work, f"killed-{k}")
        proc = subprocess.Popen([pendular] + bed(out, steps), stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.05, 1.0))
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        # Killed before its first checkpoint, the run has nothing to continue: it starts over.
        restart = os.path.exists(os.path.join(out, "checkpoint.bin"))
        r = run(bed(out, steps, ["--restart"] if restart else ["--overwrite"]))
        check(r.returncode == 0, f"kill {k}: the continuation failed ({r.returncode}): {r.stderr}")
        same_outputs(straight, out, f"kill {k} then --restart")

    # 2. One flipped byte anywhere in a checkpoint: refused, never continued.
    for k in range(12):
        out = os.path.join(work, f"flipped-{k}")
        shutil.copytree(straight, out)
        path = os.path.join(out, "checkpoint.bin")
        data = bytearray(read(path))
        at = rng.randrange(len(data))
        data[at] ^= 1 << rng.randrange(8)
        with open(path, "wb") as f:
            f.write(data)
        r = run(bed(out, steps + 100, ["--restart"]))
        check(r.returncode == 2 and "damaged" in r.stderr,
              f"flip at byte {at}: exit {r.returncode}: {r.stderr[:300]}")

    # 3. A sweep killed at a random moment, its point files damaged: resumed, the same table.
    sweep = ["sweep", "--models", "easo", "--stokes", "0.5:12:8", "--no-plot", "--threads", "1",
             "--set", "run.adaptive_time_step=false", "--out"]
    fresh = os.path.join(work, "sweep-fresh")
    r = run(sweep + [fresh])
    check(r.returncode == 0, f"fresh sweep: {r.stderr}")
    out = os.path.join(work, "sweep-faulty")
    proc = subprocess.Popen([pendular] + sweep + [out], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    time.sleep(rng.uniform(0.2, 1.5))
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    points = os.path.join(out, "points")
    for name in sorted(os.listdir(points)) if os.path.isdir(points) else []:
        if rng.random() < 0.5 and name.endswith(".csv"):
            path = os.path.join(points, name)
            data = bytearray(read(path))
            data[rng.randrange(len(data))] ^= 0x04
            with open(path, "wb") as f:
                f.write(data)
    r = run(sweep + [out])
    check(r.returncode == 0, f"resumed sweep: {r.stderr}")

    def rows(d):
        return [l for l in read(os.path.join(d, "sweep.csv")).decode().splitlines()
                if l and not l.startswith("#")]
    check(rows(out) == rows(fresh), "resumed sweep: the table differs from the fresh one")

    # 4. A full disk (a file-size limit; SIGXFSZ ignored, so writes fail with EFBIG): a clear
    # failure naming the file, and a later --restart gives the straight run's bits.
    out = os.path.join(work, "full-disk")
    limited = ["bash", "-c", 'trap "" XFSZ; ulimit -f 100; exec "$0" "$@"', pendular] + bed(out, steps)
    r = subprocess.run(limited, capture_output=True, text=True, timeout=300)
    check(r.returncode == 1 and "cannot write output file" in r.stderr,
          f"full disk: exit {r.returncode}: {r.stderr[:300]}")
    check("internal error" not in r.stderr, f"full disk: {r.stderr[:300]}")
    restart = os.path.exists(os.path.join(out, "checkpoint.bin"))
    r = run(bed(out, steps, ["--restart"] if restart else ["--overwrite"]))
    check(r.returncode == 0, f"after the full disk: {r.stderr[:300]}")
    same_outputs(straight, out, "full disk then --restart")

    # 5. A real full disk: a tmpfs smaller than the run's outputs (where this user may mount
    # one). The run fails naming the file; with room made, --restart gives the straight bits.
    disk = os.path.join(work, "tmpfs")
    os.mkdir(disk)
    need = sum(os.path.getsize(os.path.join(straight, f)) for f in os.listdir(straight))
    size = lambda b: f"size={max(64, b // 1024)}k"
    if subprocess.run(["mount", "-t", "tmpfs", "-o", size(need * 6 // 10), "tmpfs", disk],
                      capture_output=True).returncode != 0:
        print("tmpfs: cannot mount one here (needs root); the file-size limit above stands in")
    else:
        try:
            out = os.path.join(disk, "out")
            r = run(bed(out, steps))
            check(r.returncode == 1 and "cannot write output file" in r.stderr,
                  f"full tmpfs: exit {r.returncode}: {r.stderr[:300]}")
            check("internal error" not in r.stderr, f"full tmpfs: {r.stderr[:300]}")
            subprocess.run(["mount", "-o", "remount," + size(need * 3), disk], check=True)
            restart = os.path.exists(os.path.join(out, "checkpoint.bin"))
            r = run(bed(out, steps, ["--restart"] if restart else ["--overwrite"]))
            check(r.returncode == 0, f"after the full tmpfs: {r.stderr[:300]}")
            same_outputs(straight, out, "full tmpfs then --restart")
        finally:
            subprocess.run(["umount", disk])
finally:
    shutil.rmtree(work, ignore_errors=True)

print(f"fault injection (seed {seed}): {len(failures)} failure(s)")
sys.exit(1 if failures else 0)
