#!/usr/bin/env python3
"""Paired comparison of two pendular_bench builds: ROUNDS rounds, each running OLD then NEW
(alternating which goes first) with the same filter, so that a slow spell of the machine falls
on both; reports per benchmark the median real time of each build and their ratio, with the
spread (min/max of the per-round ratios). One run gives the ratio; no timed unit test needed.

Usage: bench/compare_bench.py OLD_BENCH NEW_BENCH [--rounds 5] [--filter BM_FlowStep]
"""
import argparse
import json
import statistics
import subprocess
import sys


def run(binary, bench_filter, min_time):
    out = subprocess.run(
        [binary, f"--benchmark_filter={bench_filter}", "--benchmark_format=json",
         f"--benchmark_min_time={min_time}"],
        check=True, capture_output=True, text=True).stdout
    return {b["name"]: b["real_time"] for b in json.loads(out)["benchmarks"]
            if b.get("run_type", "iteration") == "iteration"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--filter", default="BM_FlowStep")
    ap.add_argument("--min-time", default="1.0", help="seconds per benchmark per run [1.0]")
    args = ap.parse_args()
    times = {"old": [], "new": []}
    for r in range(args.rounds):
        order = ["old", "new"] if r % 2 == 0 else ["new", "old"]
        for which in order:
            times[which].append(run(getattr(args, which), args.filter, args.min_time))
        print(f"round {r + 1}/{args.rounds} done", file=sys.stderr)
    print(f"{'benchmark':32} {'old ms':>9} {'new ms':>9} {'new/old':>8} {'range':>15}")
    for name in times["old"][0]:
        old = [t[name] for t in times["old"]]
        new = [t[name] for t in times["new"]]
        ratios = [n / o for o, n in zip(old, new)]
        print(f"{name:32} {statistics.median(old):9.3f} {statistics.median(new):9.3f} "
              f"{statistics.median(new) / statistics.median(old):8.3f} "
              f"{min(ratios):7.3f}-{max(ratios):.3f}")


if __name__ == "__main__":
    main()
