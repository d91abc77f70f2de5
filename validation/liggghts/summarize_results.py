#!/usr/bin/env python3
"""Print the Markdown tables of README.md ("Measured results") from results/*.csv."""

import csv
import os
import sys

R = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results")


def load(name):
    p = os.path.join(R, name)
    if not os.path.exists(p):
        return None
    with open(p) as fh:
        return list(csv.DictReader(fh))


def dry():
    print("| input e | v0 [m/s] | e (dt 1e-7) | e - input | e (dt 1e-8) | e - input | wall [s] |")
    print("|---|---|---|---|---|---|---|")
    for e in ("0.5", "0.9", "0.95"):
        a, b = load("dry_e%s.csv" % e), load("dry_e%s_dt1e-8.csv" % e)
        if not a:
            continue
        for i, r in enumerate(a):
            ea = float(r["restitution"])
            s = "| %s | %g | %.7f | %+.1e |" % (e, float(r["speed"]), ea, ea - float(e))
            if b:
                eb = float(b[i]["restitution"])
                s += " %.7f | %+.1e |" % (eb, eb - float(e))
            else:
                s += " | |"
            s += " %.2f |" % float(r["wall_seconds"])
            print(s)


def wet(model, mu):
    on = load("%s_mu%s_cap_on.csv" % (model, mu))
    off = load("%s_mu%s_cap_off.csv" % (model, mu))
    sm = load("%s_mu%s_cap_on_smin1e-3.csv" % (model, mu))
    if not on:
        return
    film = float(on[0]["film_thickness"]) * 1e3
    print("\n**%s, mu = %s Pa s, film %.2f mm on sphere 2** (rupture gap %.4g mm)\n"
          % (model, mu, film, float(on[0]["rupture_gap"]) * 1e3))
    head = "| St | v0 [m/s] | e, capillary on | outcome | t_end [s] | wall [s] |"
    sep = "|---|---|---|---|---|---|"
    if off:
        head += " e, capillary off | outcome | t_end [s] | wall [s] |"
        sep += "---|---|---|---|"
    if sm:
        head += " e, cap. on, S_min 1e-3 | outcome |"
        sep += "---|---|"
    print(head)
    print(sep)
    for i, r in enumerate(on):
        s = "| %g | %.5f | %.6f | %s | %.4f | %.2f |" % (
            float(r["stokes"]), float(r["speed"]), float(r["restitution"]), r["outcome"],
            float(r["t_end"]), float(r["wall_seconds"]))
        if off:
            o = off[i]
            s += " %.6f | %s | %.4f | %.2f |" % (float(o["restitution"]), o["outcome"],
                                                float(o["t_end"]), float(o["wall_seconds"]))
        if sm:
            o = sm[i]
            s += " %.6f | %s |" % (float(o["restitution"]), o["outcome"])
        print(s)


def dtcheck():
    for m in ("easo", "washino"):
        b = load("%s_mu3_cap_on_dt1e-8.csv" % m)
        a = load("%s_mu3_cap_on.csv" % m)
        if not (a and b):
            continue
        print("\n%s, mu = 3, capillary on: e at dt = 1e-7 vs 1e-8\n" % m)
        print("| St | e (dt 1e-7) | e (dt 1e-8) | diff |")
        print("|---|---|---|---|")
        ea = {round(float(r["stokes"]), 6): float(r["restitution"]) for r in a}
        for r in b:
            st = round(float(r["stokes"]), 6)
            eb = float(r["restitution"])
            print("| %g | %.6f | %.6f | %+.1e |" % (st, ea[st], eb, ea[st] - eb))


if __name__ == "__main__":
    if len(sys.argv) > 1:
        R = sys.argv[1]
    dry()
    for m in ("easo", "washino"):
        for mu in ("3", "10"):
            wet(m, mu)
    dtcheck()
