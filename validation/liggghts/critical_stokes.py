#!/usr/bin/env python3
"""Bracket the critical Stokes number (agglomerate below, rebound above) with LIGGGHTS.

Takes the options of run_liggghts.py (except --speeds/--stokes/--out) plus --lo/--hi/--tol,
and narrows [lo, hi] by running two interior points at a time (2 cores).  A point that
ends 'undecided' (--max-time reached) counts as not rebounding (a warning is printed).  Prints one line:
  model mu film capillary smin  St_agg_max  St_reb_min  e(St_reb_min)

  python3 critical_stokes.py --model easo --viscosity 3 --film 0.20e-3 --lo 0.2 --hi 1.5
"""

import argparse
import concurrent.futures as cf
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_liggghts as rl  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--lo", type=float, default=0.2)
    p.add_argument("--hi", type=float, default=3.0)
    p.add_argument("--tol", type=float, default=0.005)
    a, rest = p.parse_known_args()
    # reuse run_liggghts' parser for the physics options
    args = rl_parse(rest)
    exe = rl.ensure_liggghts(args.liggghts)
    probe = rl.Setup(args, 1.0)
    base = tempfile.mkdtemp(prefix="liggghts_stc_")
    lo, hi = a.lo, a.hi
    e_hi = None
    n = 0
    try:
        while hi - lo > a.tol:
            pts = [lo + (hi - lo) / 3.0, lo + 2.0 * (hi - lo) / 3.0]
            with cf.ThreadPoolExecutor(max_workers=2) as ex:
                futs = [ex.submit(rl.run_point, exe, rl.Setup(args, st / probe.stokes),
                                  os.path.join(base, "p%03d" % (n + k)), False)
                        for k, st in enumerate(pts)]
                res = [f.result() for f in futs]
            n += 2
            if res[0]["outcome"] == "rebound":
                hi, e_hi = pts[0], res[0]["restitution"]
            elif res[1]["outcome"] == "rebound":
                lo, hi, e_hi = pts[0], pts[1], res[1]["restitution"]
            else:
                lo = pts[1]
            for r in res:
                if r["outcome"] == "undecided":
                    print("warning: undecided point at St=%g" % r["stokes"], file=sys.stderr)
    finally:
        shutil.rmtree(base, ignore_errors=True)
    print("%s mu=%g film=%g capillary=%s smin=%g  St_agg<=%.4f  St_reb>=%.4f  e(St_reb)=%s  "
          "(%d runs)" % (args.model, args.viscosity, args.film, args.capillary,
                         args.min_separation_ratio, lo, hi,
                         "%.4f" % e_hi if e_hi is not None else "n/a", n))


def rl_parse(rest):
    # the physics options of run_liggghts.py; --speeds/--out are required there: dummies
    return rl.build_parser().parse_args(rest + ["--speeds", "1", "--out", os.devnull])


if __name__ == "__main__":
    main()
