#!/usr/bin/env python3
"""Peer benchmark: the same easo/washino Stokes' cradle collisions in LIGGGHTS 3.8 and pendular.

One run times both codes end to end on this machine (both using all cores: LIGGGHTS two
processes at a time, pendular one `sweep` per case on all threads) and prints the ratio of
total wall times, with the largest difference in e and any outcome mismatch.
The set: SS spheres, sphere 2 coated (3 Pa s / 0.20 mm and 10 Pa s / 0.28 mm), capillary on,
S_min 1.01, S_max 1.1, St in {0.2, 0.5, 0.8, 1, 1.5, 2, 2.7, 3.1, 5, 12}: 40 collisions.
Needs Debian's liggghts (installed by validation/liggghts/run_liggghts.py when missing) and a
release build of pendular.
Usage: python3 bench/peers/collisions_vs_liggghts.py [--pendular PATH] [--work DIR]
"""
import argparse, csv, math, os, subprocess, sys, tempfile, time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
RUNNER = os.path.join(ROOT, "validation/liggghts/run_liggghts.py")
STOKES = [0.2, 0.5, 0.8, 1, 1.5, 2, 2.7, 3.1, 5, 12]
CASES = [("ss-3000cp", 3.0, 0.20e-3), ("ss-10000cp", 10.0, 0.28e-3)]
MODELS = ["easo", "washino"]


def speed_for(stokes, mu):
    r, rho = 0.0127, 7960.0
    m_eff = 4.0 / 3.0 * math.pi * r**3 * rho / 2.0
    return stokes * 6.0 * math.pi * mu * (r / 2.0) ** 2 / m_eff


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pendular", default=os.path.join(ROOT, "build/release/apps/pendular"))
    ap.add_argument("--work", default=tempfile.mkdtemp(prefix="pendular-peer-"))
    a = ap.parse_args()
    stokes = ",".join(str(s) for s in STOKES)

    liggghts = {}
    t0 = time.perf_counter()
    for case, mu, film in CASES:
        for model in MODELS:
            out = os.path.join(a.work, f"liggghts_{model}_{case}.csv")
            subprocess.run([sys.executable, RUNNER, "--model", model, "--viscosity", str(mu),
                            "--film", str(film), "--stokes", stokes, "--out", out, "--jobs", "2"],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            liggghts[(case, model)] = read_csv(out)
    t_liggghts = time.perf_counter() - t0

    pendular = {}
    t0 = time.perf_counter()
    for case, mu, film in CASES:
        speeds = ",".join(repr(speed_for(s, mu)) for s in STOKES)
        out = os.path.join(a.work, f"pendular_{case}")
        subprocess.run([a.pendular, "sweep", os.path.join(ROOT, f"examples/stokes-cradle-{case}.toml"),
                        "--models", ",".join(MODELS), "--speeds", speeds, "--out", out,
                        "--no-plot"], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for row in read_csv(os.path.join(out, "sweep.csv")):
            pendular.setdefault((case, row["model"]), []).append(row)
    t_pendular = time.perf_counter() - t0

    worst, mismatches, n = 0.0, 0, 0
    for key, rows in liggghts.items():
        for lrow, prow in zip(rows, pendular[key]):
            if lrow["outcome"] == "undecided":
                continue
            n += 1
            worst = max(worst, abs(float(lrow["restitution"]) - float(prow["restitution"])))
            mismatches += lrow["outcome"] != prow["outcome"]
    print(f"collisions           {n} (easo, washino x 2 oils x {len(STOKES)} St)")
    print(f"LIGGGHTS 3.8 wall    {t_liggghts:8.2f} s")
    print(f"pendular wall        {t_pendular:8.3f} s")
    print(f"speed-up             {t_liggghts / t_pendular:8.0f} x   (target >= 200 x)")
    print(f"max |e_L - e_p|      {worst:.2e}   (target <= 0.005); outcome mismatches {mismatches}")
    return 0 if worst <= 0.005 and mismatches == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
