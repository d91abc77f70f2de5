#!/usr/bin/env python3
"""LIGGGHTS-PUBLIC 3.8.0 reference runner for the Stokes' cradle (head-on binary collision).

Generates one input deck per (model, speed) point from stokes_cradle.in.template, runs the
Debian `liggghts` binary (installing it with apt-get when missing), at most --jobs processes at
a time, parses the final velocities and writes a CSV.  Python 3 standard library only.

Example (the paper's SS / 3000 cP case):
  python3 run_liggghts.py --model easo --viscosity 3.0 --film 0.20e-3 \
      --stokes 0.2,0.5,1,1.5,2,3,6,12 --out easo_mu3.csv

See README.md for the physics, the LIGGGHTS parameter names and the stopping rule.
"""

import argparse
import concurrent.futures as cf
import csv
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
TEMPLATE = os.path.join(HERE, "stokes_cradle.in.template")

CSV_COLUMNS = ["model", "viscosity", "film_thickness", "speed", "stokes", "restitution",
               "outcome", "v1_final", "v2_final", "wall_seconds",
               # extra diagnostics (after the requested columns)
               "input_restitution", "min_separation_ratio", "max_separation_ratio",
               "capillary", "surface_tension", "rupture_gap", "initial_gap",
               "t_end", "steps", "gap_end", "liquid_content_2"]


# --------------------------------------------------------------------------- LIGGGHTS binary
def find_liggghts(explicit=None):
    if explicit:
        return explicit
    for name in ("liggghts", "lmp_auto", "lmp"):
        p = shutil.which(name)
        if p:
            return p
    return None


def ensure_liggghts(explicit=None):
    exe = find_liggghts(explicit)
    if exe:
        return exe
    print("liggghts not found: installing the Debian package (apt-get install -y liggghts)",
          file=sys.stderr)
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    subprocess.run(["apt-get", "update"], check=False, env=env)
    subprocess.run(["apt-get", "install", "-y", "liggghts"], check=True, env=env)
    exe = find_liggghts()
    if not exe:
        sys.exit("liggghts still not found after apt-get install")
    return exe


def liggghts_version(exe):
    try:
        out = subprocess.run([exe, "-h", "-log", "none"], capture_output=True, text=True,
                             timeout=60, env=run_env(), cwd=tempfile.gettempdir()).stdout
        m = re.search(r"LIGGGHTS \(Version ([^,]+)", out)
        return m.group(1) if m else "unknown"
    except Exception:
        return "unknown"


def run_env():
    # The Debian binary is linked against Open MPI; it runs as a singleton (no mpirun).
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    return env


# --------------------------------------------------------------------------- physics helpers
def fmt(x):
    return repr(float(x))


class Setup:
    """All quantities of one collision point, in SI units."""

    def __init__(self, a, speed):
        self.model = a.model
        self.d = a.diameter
        self.r = 0.5 * a.diameter
        self.rho = a.density
        self.E = a.youngs
        self.nu = a.poisson
        self.rest = a.restitution
        self.mu = a.viscosity
        self.gamma = a.surface_tension if a.capillary == "on" else 0.0
        self.capillary = a.capillary
        self.theta_deg = a.contact_angle
        self.smin = a.min_separation_ratio
        self.smax = a.max_separation_ratio
        self.film1 = a.film1
        self.film2 = a.film
        self.dt = a.dt
        self.v0 = speed
        r = self.r
        self.m = self.rho * 4.0 / 3.0 * math.pi * r ** 3
        self.meff = self.m * self.m / (self.m + self.m)
        self.reff = r * r / (r + r)
        self.radsum = 2.0 * r
        # liquid content = liquid volume / solid volume (a fraction; see README)
        self.lc1 = (1.0 + self.film1 / r) ** 3 - 1.0
        self.lc2 = (1.0 + self.film2 / r) ** 3 - 1.0
        self.stokes = (self.meff * self.v0 / (6.0 * math.pi * self.mu * self.reff ** 2)
                       if self.mu > 0 else float("inf"))
        self.hcut = self.rupture_gap()
        if a.gap is not None:
            self.gap0 = a.gap
        elif self.model == "washino":
            self.gap0 = self.hcut + 6e-5          # just outside the bridge range (2.6 mm)
        else:
            self.gap0 = 1e-5                      # nothing acts before solid contact
        self.max_time = a.max_time
        self.chunk = a.chunk
        self.nmax = int(math.ceil(a.max_time / a.dt / a.chunk)) * a.chunk
        self.nmin = int(math.ceil(a.min_time / a.dt))
        self.print_every = a.print_every

    def rupture_gap(self):
        """Gap beyond which the LIGGGHTS bridge force is zero (0 for dry)."""
        if self.model == "dry":
            return 0.0
        r = self.r
        vs = 4.0 / 3.0 * math.pi * r ** 3
        vl1, vl2 = self.lc1 * vs, self.lc2 * vs
        # LIGGGHTS: contactAngle is given in degrees and converted to radians
        # (global_properties.cpp createContactAngle); the pair value is the PRODUCT
        # 0.5*theta_i*theta_j (cohesion_model_*_capillary_viscous.h), = 0 for theta = 0.
        th = math.radians(self.theta_deg)
        th_eff = 0.5 * th * th
        if self.model == "easo":
            cap = 1.0 - math.sqrt(1.0 - r * r / (self.radsum ** 2))
            vb = 0.5 * vl1 * cap + 0.5 * vl2 * cap
        else:  # washino, default volume fraction 0.05 (modifyLbVolume off)
            vb = 0.05 * (vl1 + vl2)
        if vb * 1000.0 < 1e-14:
            return 0.0
        drup = (1.0 + 0.5 * th_eff) * vb ** (1.0 / 3.0)
        return min(drup, (self.smax - 1.0) * self.radsum)

    def capillary_bound(self):
        """2 x the largest capillary force magnitude over the bridge range (0 if off)."""
        if self.gamma == 0.0 or self.hcut <= 0.0:
            return 0.0
        r1 = r2 = self.r
        vs = 4.0 / 3.0 * math.pi * self.r ** 3
        vl1, vl2 = self.lc1 * vs, self.lc2 * vs
        th = math.radians(self.theta_deg)
        th_eff = 0.5 * th * th
        g = self.gamma
        if self.model == "easo":
            cap = 1.0 - math.sqrt(1.0 - self.r ** 2 / self.radsum ** 2)
            vb = 0.5 * (vl1 + vl2) * cap
            vsc = vb / max(r1, r2) ** 3
            B = (-0.148 * math.log(vsc) - 0.96) * th_eff ** 2 - 0.0082 * math.log(vsc) + 0.48
            C = 0.0018 * math.log(vsc) + 0.078
            fmax = math.pi * g * math.sqrt(r1 * r2) * (math.exp(B) + abs(C))  # h = 0, A < 0
        else:
            vb = 0.05 * (vl1 + vl2)
            re = self.reff
            fmax = 2.0 * math.pi * re * g  # overlap value at h = 0
            n = 2000
            for k in range(1, n + 1):
                h = self.hcut * k / n
                pre = -1.0 + math.sqrt(1.0 + 2.0 * vb / (math.pi * re * h * h))
                dsp = 0.5 * h * pre
                al = math.sqrt(h / re * pre)
                f = 2.0 * math.pi * re * g * (abs(math.cos(th_eff)) / (1.0 + h / (2.0 * dsp))
                                              + abs(math.sin(al) * math.sin(al + th_eff)))
                fmax = max(fmax, f)
        return 2.0 * fmax

    # ------------------------------------------------------------------ deck
    def deck(self):
        with open(TEMPLATE) as fh:
            s = fh.read()
        x1 = -self.r - self.gap0 / 2.0
        x2 = self.r + self.gap0 / 2.0
        if self.model == "dry":
            cohesion = ""
            liquid = "# dry: no cohesion model, no liquid properties"
            set_lc = "# dry: no liquid content"
        else:
            cohesion = "cohesion %s/capillary/viscous" % self.model
            liquid = "\n".join([
                "fix l1 all property/global surfaceLiquidContentInitial scalar 0.0",
                "fix l2 all property/global surfaceTension scalar %s" % fmt(self.gamma),
                "fix l3 all property/global fluidViscosity scalar %s" % fmt(self.mu),
                "fix l4 all property/global contactAngle peratomtype %s" % fmt(self.theta_deg),
                "fix l5 all property/global minSeparationDistanceRatio scalar %s" % fmt(self.smin),
                "fix l6 all property/global maxSeparationDistanceRatio scalar %s" % fmt(self.smax),
                "# the transport equation the cohesion models would create themselves",
                "# (same arguments as in cohesion_model_*_capillary_viscous.h), created here",
                "# so that the per-atom liquid content can be set before the collision",
                "fix liquidtransfer all transportequation/scalar equation_id liquidtransfer "
                "quantity surfaceLiquidContent default_value 0.0 flux_quantity liquidFlux "
                "source_quantity liquidSource capacity_quantity none",
            ]) + "\n"
            set_lc = "\n".join([
                "set atom 1 property/atom surfaceLiquidContent %s" % fmt(self.lc1),
                "set atom 2 property/atom surfaceLiquidContent %s" % fmt(self.lc2),
            ])
        # --- stopping rule expressions (see README)
        hc = fmt(self.hcut)
        if self.model == "dry" or self.mu <= 0:
            agg_sep = "0"
        else:
            # weakest dashpot over [gap, hcut]: c_lo = 6 pi mu reff / max(Smin, hcut/reff)
            c_lo = 6.0 * math.pi * self.mu * self.reff / max(self.smin, self.hcut / self.reff)
            tau = self.meff / c_lo
            agg_sep = ("(v_gap>0)*(v_gap<%s)*(v_usep>=0)*((v_gap+v_usep*%s)<%s)"
                       % (hc, fmt(tau), hc))
        if self.model == "washino" and self.gamma == 0.0 and self.mu > 0:
            # approaching inside the bridge with no capillary: the weakest dashpot over
            # [0, gap] is 6 pi mu reff/max(Smin, gap/reff); if even that stops it, no contact
            k = self.meff / (6.0 * math.pi * self.mu * self.reff)
            sm = fmt(self.smin)
            gr = "(v_gap/%s)" % fmt(self.reff)
            mx = "((%s>%s)*%s+(%s<=%s)*%s)" % (gr, sm, gr, gr, sm, sm)
            agg_app = ("(v_gap>0)*(v_gap<%s)*(v_usep<0)*((v_gap+v_usep*%s*%s)>0)"
                       % (hc, fmt(k), mx))
        else:
            agg_app = "0"
        if self.model != "dry" and self.mu > 0 and self.hcut > 0:
            # any later separation starts from contact with a speed no larger than the
            # contact speed (kinetic energy cannot grow through a contact: the Hertz damping
            # and the dashpot dissipate, the capillary force in overlap depends on the
            # overlap only); the approach speed at contact is at most
            # sqrt(u^2 + 2 F_bound gap / m_eff); escaping needs u_sep > c_lo hcut / m_eff.
            c_lo = 6.0 * math.pi * self.mu * self.reff / max(self.smin, self.hcut / self.reff)
            u_need = c_lo * self.hcut / self.meff
            fb = self.capillary_bound()
            agg_cap = ("(v_gap>0)*(v_gap<%s)*(v_usep<0)*((v_usep*v_usep+%s*v_gap)<%s)"
                       % (hc, fmt(2.0 * fb / self.meff), fmt(u_need * u_need)))
        else:
            agg_cap = "0"
        skin = max(0.004, 1.5 * (self.smax - 1.0) * self.radsum)
        rep = {
            "MODEL": self.model, "COHESION": cohesion, "LIQUID_BLOCK": liquid,
            "SET_LC": set_lc, "E": fmt(self.E), "NU": fmt(self.nu), "REST": fmt(self.rest),
            "FRICTION": "0.5", "DT": fmt(self.dt), "X1": fmt(x1), "X2": fmt(x2),
            "D": fmt(self.d), "RHO": fmt(self.rho), "V0": fmt(self.v0), "SKIN": fmt(skin),
            "HCUT": hc, "HCUT_REB": fmt(self.hcut + 1e-9), "AGG_SEP": agg_sep, "AGG_APP": agg_app,
            "AGG_CAP": agg_cap, "NMIN": str(self.nmin),
            "CHUNK": str(self.chunk), "NMAX": str(self.nmax),
            "PRINT_EVERY": str(self.print_every), "THERMO": str(max(self.nmax // 20, 1)),
        }
        for k, v in rep.items():
            s = s.replace("@%s@" % k, v)
        if "@" in re.sub(r"#.*", "", s):
            raise RuntimeError("unreplaced placeholder in deck")
        return s


# --------------------------------------------------------------------------- one run
RESULT_RE = re.compile(r"^RESULT (.*)$", re.M)


def run_point(exe, setup, workdir, keep):
    os.makedirs(workdir, exist_ok=True)
    deck = os.path.join(workdir, "in.stokes_cradle")
    with open(deck, "w") as fh:
        fh.write(setup.deck())
    t0 = time.perf_counter()
    proc = subprocess.run([exe, "-in", "in.stokes_cradle", "-log", "log.liggghts",
                           "-nocite"], cwd=workdir, capture_output=True, text=True,
                          env=run_env())
    wall = time.perf_counter() - t0
    out = proc.stdout + proc.stderr
    m = RESULT_RE.search(out)
    if proc.returncode != 0 or not m:
        tail = "\n".join(out.splitlines()[-30:])
        raise RuntimeError("LIGGGHTS failed in %s (rc=%d):\n%s" % (workdir, proc.returncode, tail))
    kv = dict(item.split("=", 1) for item in m.group(1).split())
    v1f, v2f = float(kv["v1"]), float(kv["v2"])
    outcome = kv["outcome"]
    usep = v2f - v1f
    tol = 1e-9 * setup.v0
    if outcome == "rebound" and usep <= tol:
        outcome = "agglomerate"
    e = usep / setup.v0 if outcome == "rebound" else 0.0
    row = {
        "model": setup.model,
        "viscosity": setup.mu if setup.model != "dry" else "",
        "film_thickness": setup.film2 if setup.model != "dry" else "",
        "speed": setup.v0, "stokes": setup.stokes if setup.model != "dry" else "", "restitution": e, "outcome": outcome,
        "v1_final": v1f, "v2_final": v2f, "wall_seconds": round(wall, 3),
        "input_restitution": setup.rest,
        "min_separation_ratio": setup.smin if setup.model != "dry" else "",
        "max_separation_ratio": setup.smax if setup.model != "dry" else "",
        "capillary": setup.capillary if setup.model != "dry" else "",
        "surface_tension": setup.gamma if setup.model != "dry" else "",
        "rupture_gap": setup.hcut, "initial_gap": setup.gap0,
        "t_end": float(kv["t"]), "steps": int(float(kv["step"])), "gap_end": float(kv["gap"]),
        "liquid_content_2": setup.lc2 if setup.model != "dry" else 0.0,
    }
    if not keep:
        shutil.rmtree(workdir, ignore_errors=True)
    return row


# --------------------------------------------------------------------------- CLI
def floats(s):
    return [float(x) for x in s.split(",") if x.strip()]


def build_parser():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--model", choices=["easo", "washino", "dry"], required=True)
    p.add_argument("--viscosity", type=float, default=3.0, help="mu [Pa s]")
    p.add_argument("--film", type=float, default=0.20e-3,
                   help="film thickness on sphere 2 [m] (sphere 1 gets --film1, default 0)")
    p.add_argument("--film1", type=float, default=0.0, help="film thickness on sphere 1 [m]")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--speeds", type=floats, help="comma list of striker speeds [m/s]")
    g.add_argument("--stokes", type=floats,
                   help="comma list of Stokes numbers St = m_eff u0/(6 pi mu r_eff^2)")
    p.add_argument("--out", required=True, help="CSV file to write")
    p.add_argument("--restitution", type=float, default=0.9, help="dry restitution e_d")
    p.add_argument("--min-separation-ratio", type=float, default=1.01)
    p.add_argument("--max-separation-ratio", type=float, default=1.1)
    p.add_argument("--capillary", choices=["on", "off"], default="on",
                   help="off = surfaceTension 0 (LIGGGHTS has no switch; see README)")
    p.add_argument("--surface-tension", type=float, default=0.021)
    p.add_argument("--contact-angle", type=float, default=0.0, help="degrees")
    p.add_argument("--diameter", type=float, default=25.4e-3)
    p.add_argument("--density", type=float, default=7960.0)
    p.add_argument("--youngs", type=float, default=2e11)
    p.add_argument("--poisson", type=float, default=0.35)
    p.add_argument("--dt", type=float, default=1e-7)
    p.add_argument("--gap", type=float, default=None,
                   help="initial surface gap [m] (default: washino bridge range + 0.06 mm, "
                        "else 0.01 mm)")
    p.add_argument("--max-time", type=float, default=0.5,
                   help="give up (outcome 'undecided') after this simulated time [s]")
    p.add_argument("--min-time", type=float, default=0.0,
                   help="simulate at least this long before the stopping rule may fire [s]")
    p.add_argument("--chunk", type=int, default=1000, help="steps between outcome checks")
    p.add_argument("--print-every", type=int, default=100, help="trajectory output interval")
    p.add_argument("--jobs", type=int, default=2, help="LIGGGHTS processes at once")
    p.add_argument("--keep", default=None,
                   help="directory in which to keep each point's deck, log and traj.txt")
    p.add_argument("--liggghts", default=None, help="path of the LIGGGHTS binary")
    return p


def main(argv=None):
    a = build_parser().parse_args(argv)

    exe = ensure_liggghts(a.liggghts)
    probe = Setup(a, 1.0)
    if a.stokes is not None:
        # St is linear in u0: u0 = St * 6 pi mu reff^2 / meff
        speeds = [st / probe.stokes for st in a.stokes]
    else:
        speeds = a.speeds
    setups = [Setup(a, v) for v in speeds]
    print("%s, model %s, %d points, %d at a time" % (liggghts_version(exe), a.model,
                                                      len(setups), a.jobs), file=sys.stderr)
    base = a.keep or tempfile.mkdtemp(prefix="liggghts_sc_")
    rows = [None] * len(setups)
    with cf.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as ex:
        futs = {}
        for i, s in enumerate(setups):
            wd = os.path.join(base, "%s_mu%g_f%g_v%.6g_%02d" % (a.model, a.viscosity, a.film,
                                                                   s.v0, i))
            futs[ex.submit(run_point, exe, s, wd, a.keep is not None)] = i
        for f in cf.as_completed(futs):
            i = futs[f]
            rows[i] = f.result()
            r = rows[i]
            st = "%.4g" % r["stokes"] if r["stokes"] != "" else "-"
            print("  v0=%-10.6g St=%-8s %-11s e=%.6f  (%.2f s wall, t_end=%.4g s)"
                  % (r["speed"], st, r["outcome"], r["restitution"],
                     r["wall_seconds"], r["t_end"]), file=sys.stderr)
    if a.keep is None:
        shutil.rmtree(base, ignore_errors=True)
    with open(a.out, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=CSV_COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow(r)
    print("wrote %s" % a.out, file=sys.stderr)


if __name__ == "__main__":
    main()
