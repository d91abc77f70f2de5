#!/usr/bin/env python3
"""Benchmark: a sweep shared over processes (docs/cli.md, "Several processes").

Times `pendular sweep --stokes 0.2:12:POINTS` (2 cases x 4 models) on one process with one
thread, on N processes with one thread each under the MPI launcher, and on one process with N
threads, in paired rounds (each round runs all three, so a slow phase of a shared machine hits
them alike), each into a fresh directory. Reports each configuration's best wall time and the
median over the rounds of the speed-ups against one process with one thread, and checks that
every table equals the one-process table. Usage:
  bench/mpi_sweep.py [--pendular PATH] [--processes N] [--points P] [--rounds R]"""
import argparse
import os
import shutil
import statistics
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def rows(directory):
    with open(os.path.join(directory, "sweep.csv")) as f:
        return [line for line in f.read().splitlines() if line and not line.startswith("#")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pendular", default=os.path.join(ROOT, "build/release/apps/pendular"))
    ap.add_argument("--mpiexec", default="mpiexec")
    ap.add_argument("--processes", type=int, default=2)
    ap.add_argument("--points", type=int, default=400, help="Stokes numbers per case and model")
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    sweep = ["sweep", "--stokes", f"0.2:12:{a.points}", "--no-plot", "--out"]
    n = a.processes
    configurations = {
        "1 process x 1 thread": lambda out: [a.pendular] + sweep + [out, "--threads", "1"],
        f"{n} processes x 1 thread": lambda out: [a.mpiexec, "-n", str(n), "--oversubscribe",
                                                   a.pendular] + sweep + [out, "--threads", "1"],
        f"1 process x {n} threads": lambda out: [a.pendular] + sweep + [out, "--threads", str(n)],
    }
    times = {name: [] for name in configurations}
    work = tempfile.mkdtemp(prefix="pendular-mpi-bench-")
    reference = None
    try:
        for r in range(a.rounds):
            for k, (name, command) in enumerate(configurations.items()):
                out = os.path.join(work, f"round-{r}-configuration-{k}")
                start = time.perf_counter()
                subprocess.run(command(out), check=True, env=env, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
                times[name].append(time.perf_counter() - start)
                table = rows(out)
                reference = reference or table
                if table != reference:
                    raise SystemExit(f"{name}: the table differs from one process's")
                shutil.rmtree(out)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    base = times["1 process x 1 thread"]
    print(f"sweep of {8 * a.points} collisions, {a.rounds} rounds, wall time of the whole "
          f"command (launcher start-up included); every table equal to one process's")
    print(f"{'configuration':<26} {'best s':>8} {'speed-up (median of rounds)':>28}")
    for name, t in times.items():
        ratios = [b / x for b, x in zip(base, t)]
        print(f"{name:<26} {min(t):8.2f} {statistics.median(ratios):>17.2f} "
              f"({min(ratios):.2f}-{max(ratios):.2f})")


if __name__ == "__main__":
    main()
