#!/usr/bin/env python3
"""Red-team rerun: feed `pendular` a few hundred hostile inputs and classify every outcome.

Usage: scripts/red-team.py [PENDULAR] [SOURCE_DIR] [--quick] [--seed N] [--timeout S]
                          [--category C] [--verbose]

  PENDULAR     the program (default: SOURCE_DIR/build/release/apps/pendular)
  SOURCE_DIR   the repository root (default: this script's parent's parent)
  --quick      about a quarter of the inputs (every fourth of each category), under ~90 s
  --seed N     the random seed of the flipped bytes, the kill moments, ... (default 20261220)
  --timeout S  seconds per program run before it counts as a hang (default 20)
  --category C only this category (repeatable); --verbose: one line per input

Every input is one run (or a short sequence of runs) of the program in its own directory under
one tempfile.mkdtemp(), removed at the end. The categories:

  config    configuration and scenario values: NaN, inf, 5e-324, 1e308, negative, zero, wrong
            types, huge counts and indexes, unknown and duplicate keys, empty, binary, 10 MB and
            NUL-holding files, deeply nested TOML, unicode, files that are not regular files
  physical  the physical state: coincident and overlapping spheres from a sphere file, spheres
            outside the domain or behind a wall, unconfined gravity, a too long time step with
            --force, malformed sphere files
  cli       command-line arguments of every subcommand: unknown flags, out-of-range numbers,
            malformed lists, huge scans and frame rates, hostile track and data files; repeated
            points (--models easo,easo, --speeds 0.1,0.1) must give repeated, equal rows
  readback  files read back: a run's checkpoint.bin replaced by a directory, a FIFO, a link to
            /dev/zero, truncated, with single flipped bytes at random offsets; series.csv,
            particles.pvd and the lock file damaged; a sweep's points/*.csv damaged, after which
            the re-run sweep must give the undamaged sweep's table
  outdir    output directories: a file in their place, unwritable (skipped as root), two
            writers at once (the second must refuse and leave the first's run intact), a finished
            run re-run without --restart (refused) or with --overwrite (the fresh run's bits)
  signals   SIGTERM, SIGINT, SIGHUP and SIGKILL to `run` and `sweep` at random moments: the
            expected exit code (143, 130, or the signal), then --restart (or the same sweep)
            must give the uninterrupted run's checkpoint.bin, series.csv and particles.pvd byte
            for byte (the sweep's sweep.csv data rows, '#' lines ignored)

The classes (bad ones make the exit status 1):

  crash                killed by a signal the script did not send                        (bad)
  hang                 still running at the timeout (its process group is killed)       (bad)
  internal error       stderr holds "internal error" or raw C++ exception text           (bad)
  silent wrong output  non-finite numbers where numbers belong (series.csv, summary.json
                       null, the .vtp float arrays, sweep.csv, collide JSON), a
                       restitution above 1 + 1e-6 (the program's own --check tolerance) in
                       collide or sweep output, a result that differs from the known one, or
                       an input accepted (exit 0) where a refusal is required               (bad)
  wrong refusal        a valid input (a continuation after a signal, a repeated point, an
                       undamaged re-run) refused                                            (bad)
  unclear refusal      non-zero exit without "error:" or without naming the file, key or
                       flag at fault (reported, not counted as bad)
  clear refusal        non-zero exit, "error:" and the file, key or flag named           (good)
  ok                   exit 0 (or 3, an undecided collision) with sane outputs           (good)
  skipped              the case cannot be made here (e.g. unwritable directories as root)

For every input in a bad class one line is printed: category, input, class, the first 200
characters of stderr. Then a table of counts per class and category. A Python exception in the
script itself is reported as the class "script error" (bad), with its traceback.
"""
import argparse
import base64
import json
import math
import os
import random
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import traceback
import xml.etree.ElementTree as ET

DEFAULT_SEED = 20261220
BAD = ("crash", "hang", "internal error", "silent wrong output", "wrong refusal", "script error")
CLASSES = BAD + ("unclear refusal", "clear refusal", "ok", "skipped")
CATEGORIES = ("config", "physical", "cli", "readback", "outdir", "signals")
INTERNAL = re.compile(r"internal error|std::|basic_|\bsto(?:i|l|ul|ll|ull|f|d|ld)\b|bad_alloc|"
                      r"what\(\):|terminate called|Assertion .* failed|AddressSanitizer|"
                      r"runtime error:|Segmentation fault|core dumped")
NONFINITE = re.compile(r"(?<![A-Za-z0-9_.])[-+]?(?:nan|inf|infinity)(?![A-Za-z0-9_])", re.I)
E_TOLERANCE = 1e-6


# ---------------------------------------------------------------------------------------------
# Running the program


class Result:
    def __init__(self, rc, out, err, timed_out, wall, timeout):
        self.rc, self.out, self.err = rc, out, err
        self.timed_out, self.wall, self.timeout = timed_out, wall, timeout


class Ctx:
    def __init__(self, pendular, source, work, seed, quick, timeout):
        self.pendular, self.source, self.work = pendular, source, work
        self.seed, self.quick, self.timeout = seed, quick, timeout
        self.cache = {}
        self.serial = 0
        self.background = []

    def mk(self, tag):
        self.serial += 1
        path = os.path.join(self.work, f"{self.serial:04d}-{tag}")
        os.mkdir(path)
        return path

    def rng(self, name):
        return random.Random(f"{self.seed}:{name}")

    def once(self, key, make):
        if key not in self.cache:
            self.cache[key] = make()
        return self.cache[key]

    def start(self, args, cwd):
        proc = subprocess.Popen([self.pendular] + list(args), cwd=cwd, stdin=subprocess.DEVNULL,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                start_new_session=True)
        proc.started = time.monotonic()
        self.background.append(proc)
        return proc

    def finish(self, proc, timeout=None):
        """Waits for a started process; kills its group at the timeout."""
        timeout = self.timeout if timeout is None else timeout
        timed_out = False
        try:
            out, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            timed_out = True
            kill_group(proc)
            out, err = proc.communicate()
        if proc in self.background:
            self.background.remove(proc)
        return Result(proc.returncode, decode(out), decode(err), timed_out,
                      time.monotonic() - proc.started, timeout)

    def execute(self, args, cwd, timeout=None):
        return self.finish(self.start(args, cwd), timeout)

    def cleanup(self):
        for proc in list(self.background):
            kill_group(proc)
            proc.communicate()
        self.background.clear()


def kill_group(proc):
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def decode(data):
    return (data or b"").decode("utf-8", errors="replace")


def signame(number):
    try:
        return signal.Signals(number).name
    except ValueError:
        return f"signal {number}"


# ---------------------------------------------------------------------------------------------
# Output checks: each returns a list of problems (empty: sane)


def finite_number(text):
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def check_csv_numbers(path, allow_nan=(), text_columns=()):
    problems = []
    header = None
    with open(path, "r", encoding="utf-8", errors="replace") as f:
        for lineno, line in enumerate(f, 1):
            line = line.rstrip("\r\n")
            if not line or line.startswith("#"):
                continue
            cells = line.split(",")
            if header is None:
                header = cells
                continue
            for name, cell in zip(header, cells):
                if name in text_columns:
                    continue
                if finite_number(cell) is None and not (name in allow_nan and
                                                        cell.strip().lower() in ("nan", "-nan")):
                    problems.append(f"{os.path.basename(path)}:{lineno}: {name} = {cell!r}")
                    break
            if len(problems) >= 3:
                break
    return problems


def json_problems(text, where, allow_null=()):
    """Non-finite constants (NaN, Infinity) and nulls outside allow_null in a JSON text."""
    bad = []

    def constant(name):
        bad.append(f"{where}: {name}")
        return 0.0

    try:
        value = json.loads(text, parse_constant=constant)
    except ValueError as e:
        return [f"{where}: not JSON ({e})"]

    def walk(node, path):
        if isinstance(node, dict):
            for k, v in node.items():
                walk(v, f"{path}.{k}")
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, f"{path}[{i}]")
        elif node is None and not any(re.search(p, path) for p in allow_null):
            bad.append(f"{where}: {path} is null")

    walk(value, "")
    return bad[:3]


def summary_problems(text):
    """summary.json: no NaN, no null but the documented ones (e_t of a head-on collision; e_n
    and e_t of spheres that missed), and a restitution analysis with 0 <= e_n <= 1 for a
    rebound."""
    constants = []
    try:
        value = json.loads(text, parse_constant=lambda name: constants.append(name) or 0.0)
    except ValueError as e:
        return [f"summary.json: not JSON ({e})"]
    if constants:
        return [f"summary.json: {constants[0]}"]
    results = (value.get("analysis") or {}).get("results") or [] if isinstance(value, dict) else []
    by_name = {r.get("name"): r for r in results if isinstance(r, dict)}
    problems = []
    outcome = by_name.get("outcome", {}).get("text")
    for r in results:
        # Documented nulls: e_t of a head-on collision; e_n and e_t of spheres that missed each
        # other or had not met by the end (outcome "missed" or "undecided").
        undefined = r.get("name") == "tangential_restitution" or (
            r.get("name") == "normal_restitution" and outcome in ("missed", "undecided"))
        if isinstance(r, dict) and undefined and r.get("value") is None:
            r["value"] = 0.0
    e_n = by_name.get("normal_restitution", {}).get("value")
    if isinstance(e_n, (int, float)):
        if e_n > 1 + E_TOLERANCE:
            problems.append(f"summary.json: normal_restitution {e_n} > 1")
        if outcome == "rebound" and e_n < 0:
            problems.append(f"summary.json: normal_restitution {e_n} < 0 reported as a rebound")
    return problems + json_problems(json.dumps(value), "summary.json")


VTP_TYPES = {"Float64": "d", "Float32": "f"}


def check_vtp(path):
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        return [f"{os.path.basename(path)}: not XML ({e})"]
    header = "Q" if root.get("header_type") == "UInt64" else "I"
    endian = "<" if root.get("byte_order", "LittleEndian") == "LittleEndian" else ">"
    for array in root.iter("DataArray"):
        kind = VTP_TYPES.get(array.get("type"))
        if kind is None or array.get("format") != "binary":
            continue
        raw = base64.b64decode((array.text or "").strip())
        size = struct.calcsize(header)
        count = (len(raw) - size) // struct.calcsize(kind)
        values = struct.unpack(f"{endian}{count}{kind}", raw[size:size + count * struct.calcsize(kind)])
        if not all(math.isfinite(v) for v in values):
            return [f"{os.path.basename(path)}: non-finite value in {array.get('Name')}"]
    return []


def check_run_dir(out):
    """series.csv, summary.json and the .vtp frames of a run directory (those that exist)."""
    problems = []
    if not os.path.isdir(out):
        return problems
    series = os.path.join(out, "series.csv")
    if os.path.isfile(series):
        problems += check_csv_numbers(series)
    summary = os.path.join(out, "summary.json")
    if os.path.isfile(summary):
        with open(summary, encoding="utf-8", errors="replace") as f:
            problems += summary_problems(f.read())
    frames = sorted(n for n in os.listdir(out) if n.endswith(".vtp"))
    for name in frames[:2] + frames[-1:]:
        problems += check_vtp(os.path.join(out, name))
    for entry in sorted(os.listdir(out)):
        sub = os.path.join(out, entry)
        if entry.startswith("study-") and os.path.isdir(sub):
            problems += check_run_dir(sub)
    return problems[:4]


def sweep_rows(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        return [l.rstrip("\n") for l in f if l.strip() and not l.startswith("#")]


def check_sweep_csv(path):
    problems = []
    if not os.path.isfile(path):
        return problems
    rows = sweep_rows(path)
    if not rows:
        return problems
    header = rows[0].split(",")
    col = {n: i for i, n in enumerate(header)}
    for line in rows[1:]:
        cells = line.split(",")
        row = dict(zip(header, cells))
        if any(NONFINITE.fullmatch(c.strip()) and "inf" in c.lower() for c in cells):
            problems.append(f"sweep.csv: infinity in {line!r}")
        e = finite_number(row.get("restitution", ""))
        outcome = row.get("outcome", "")
        if e is None and outcome in ("rebound", "agglomerate"):
            problems.append(f"sweep.csv: restitution {row.get('restitution')!r} for a {outcome}")
        if e is not None and e > 1 + E_TOLERANCE:
            problems.append(f"sweep.csv: restitution e = {e} > 1 in {line!r}")
        for name in ("speed", "steps"):
            if name in col and finite_number(row.get(name, "")) is None:
                problems.append(f"sweep.csv: {name} = {row.get(name)!r}")
        if len(problems) >= 3:
            break
    return problems


def collide_json_problems(text):
    problems = json_problems(text, "collide JSON", allow_null=(
        r"\.stokes$", r"\.capillary_number$", r"\.rebound_time$", r"\.config\.", r"^\[\d+\]\.config",
        r"\.min_gap$", r"\.liquid_content$"))
    try:
        value = json.loads(text)
    except ValueError:
        return problems
    for obj in value if isinstance(value, list) else [value]:
        if not isinstance(obj, dict):
            continue
        e, outcome = obj.get("restitution"), obj.get("outcome")
        if e is None and outcome != "undecided":
            problems.append(f"collide JSON: restitution null for outcome {outcome}")
        if isinstance(e, (int, float)) and e > 1 + E_TOLERANCE:
            problems.append(f"collide JSON: restitution e = {e!r} > 1 ({obj.get('model')})")
    return problems


def text_problems(text, where):
    m = NONFINITE.search(text)
    return [f"{where}: {m.group(0)!r} in {text[max(0, m.start() - 60):m.end() + 20]!r}"] if m else []


# ---------------------------------------------------------------------------------------------
# Classification


def classify(res, expect="any", names=(), problems=(), own=()):
    """The class of one result; `own`: the signals the script itself sent."""
    if res.timed_out:
        return "hang", f"still running after {res.timeout:g} s"
    if res.rc < 0 and -res.rc not in own:
        return "crash", f"killed by {signame(-res.rc)}"
    m = INTERNAL.search(res.err)
    if m:
        return "internal error", f"stderr holds {m.group(0)!r}"
    if problems:
        return "silent wrong output", "; ".join(problems)[:400] + (f" (exit {res.rc})" if res.rc else "")
    undecided = res.rc == 3 and "undecided" in res.err + res.out
    if res.rc == 0 or undecided:
        if expect == "refuse":
            return "silent wrong output", f"accepted (exit {res.rc}) where a refusal is required"
        return "ok", ""
    if res.rc < 0:
        return "ok", f"ended by {signame(-res.rc)}, sent by this script"
    if expect == "ok":
        return "wrong refusal", f"exit {res.rc} where success is required"
    if "error:" not in res.err:
        return "unclear refusal", f"exit {res.rc}, no 'error:' in stderr"
    names = [n for n in names if n]
    if names and not any(n in res.err for n in names):
        return "unclear refusal", f"exit {res.rc}, names none of {names}"
    return "clear refusal", ""


class Case:
    def __init__(self, category, desc, fn):
        self.category, self.desc, self.fn = category, desc, fn


CASES = []


def simple(category, desc, args, expect="any", names=(), verify=None, prepare=None, timeout=None):
    """One run: `args` (a list, or a function of (ctx, dir) giving it) in a fresh directory;
    `verify(ctx, dir, res)` gives the problems of the outputs."""
    def fn(ctx):
        d = ctx.mk(category)
        if prepare:
            prepare(ctx, d)
        argv = args(ctx, d) if callable(args) else list(args)
        res = ctx.execute(argv, d, timeout)
        problems = verify(ctx, d, res) if verify else []
        return (*classify(res, expect, names, problems), res.err)
    CASES.append(Case(category, desc, fn))


def write(path, data, mode="w"):
    with open(path, mode + ("b" if isinstance(data, bytes) else ""), **(
            {} if isinstance(data, bytes) else {"encoding": "utf-8", "newline": ""})) as f:
        f.write(data)


def read(path):
    with open(path, "rb") as f:
        return f.read()


# ---------------------------------------------------------------------------------------------
# Base inputs


def bed_file(ctx):
    def make():
        path = os.path.join(ctx.work, "settling-bed.toml")
        shutil.copy(os.path.join(ctx.source, "examples", "scenarios", "settling-bed.toml"), path)
        return path
    return ctx.once("bed", make)


def case_file(ctx, name="stokes-cradle-ss-3000cp.toml"):
    return os.path.join(ctx.source, "examples", name)


def bed(ctx, out, steps=40, extra=()):
    return ["run", bed_file(ctx), "--quiet", "--set", f"simulation.steps={steps}",
            "--set", f'output.directory="{out}"', *extra]


# Long enough (~1-2 s) for a kill to land mid-run; checkpoints every 200 steps, frames every
# 1000, series rows every 50, a fixed thread count so that a restart is bit-identical.
LONG_STEPS = 10000


def long_bed(ctx, out, extra=()):
    return bed(ctx, out, LONG_STEPS, ["--set", "output.checkpoint_interval=8e-4",
                                      "--set", "output.vtk_interval=4e-3",
                                      "--set", "output.series_interval=2e-4",
                                      "--set", "simulation.threads=2", *extra])


# A short bed with several checkpoints and frames, for the read-back damage.
SHORT_STEPS = 400


def short_bed(ctx, out, steps=SHORT_STEPS, extra=()):
    return bed(ctx, out, steps, ["--set", "output.checkpoint_interval=4e-4",
                                 "--set", "output.vtk_interval=4e-4",
                                 "--set", "output.series_interval=8e-5",
                                 "--set", "simulation.threads=2", *extra])


SWEEP = ["sweep", "--models", "easo", "--stokes", "0.5:12:8", "--no-plot", "--threads", "1",
         "--set", "run.adaptive_time_step=false", "--out"]


def straight_run(ctx, key, argv_of):
    """An uninterrupted run, once: its directory and wall time."""
    def make():
        out = os.path.join(ctx.mk(key), "out")
        res = ctx.execute(argv_of(out), os.path.dirname(out), timeout=max(ctx.timeout, 120))
        if res.rc != 0:
            raise RuntimeError(f"the reference run {key} failed (exit {res.rc}): {res.err[:300]}")
        return out, res.wall
    return ctx.once(key, make)


def long_reference(ctx):
    return straight_run(ctx, "long-ref", lambda out: long_bed(ctx, out))


def short_reference(ctx):
    return straight_run(ctx, "short-ref", lambda out: short_bed(ctx, out))


def sweep_reference(ctx):
    def make():
        out = os.path.join(ctx.mk("sweep-ref"), "out")
        res = ctx.execute(SWEEP + [out], os.path.dirname(out), timeout=max(ctx.timeout, 120))
        if res.rc != 0:
            raise RuntimeError(f"the reference sweep failed (exit {res.rc}): {res.err[:300]}")
        return out, res.wall, sweep_rows(os.path.join(out, "sweep.csv"))
    return ctx.once("sweep-ref", make)


RUN_OUTPUTS = ("checkpoint.bin", "series.csv", "particles.pvd")


def differences(a, b, names=RUN_OUTPUTS):
    """What differs between run directories a (the reference) and b: the named files and every
    .vtp frame of a."""
    diff = []
    names = list(names) + sorted(n for n in os.listdir(a) if n.endswith(".vtp"))
    for name in names:
        pa, pb = os.path.join(a, name), os.path.join(b, name)
        if not os.path.isfile(pb):
            diff.append(f"{name} missing")
        elif read(pa) != read(pb):
            diff.append(f"{name} differs from the uninterrupted run's")
        if len(diff) >= 3:
            break
    return diff


def v_run(out_name="out"):
    return lambda ctx, d, res: check_run_dir(os.path.join(d, out_name))


def v_collide_json(ctx, d, res):
    return collide_json_problems(res.out) if res.rc in (0, 3) and res.out.strip() else []


def v_text(ctx, d, res):
    return text_problems(res.out, "stdout") if res.rc in (0, 3) else []


def v_sweep(out_name="out"):
    return lambda ctx, d, res: check_sweep_csv(os.path.join(d, out_name, "sweep.csv"))


def v_json_stdout(ctx, d, res):
    if res.rc != 0 or not res.out.strip().startswith(("{", "[")):
        return []
    return [p for p in json_problems(res.out, "stdout JSON") if "null" not in p]


# ---------------------------------------------------------------------------------------------
# 1. config: configuration and scenario values

HOSTILE = ["nan", "inf", "-inf", "5e-324", "1e308", "-1", "0", "'text'"]
SCENARIO_KEYS = [
    "simulation.time_step", "simulation.steps", "simulation.duration", "simulation.skin",
    "simulation.threads", "particles.density", "particles.youngs_modulus",
    "particles.poisson_ratio", "particles.restitution", "particles.friction",
    "insert[0].radius", "insert[0].count", "insert[0].gap_fraction", "output.vtk_interval",
    "output.series_interval", "output.checkpoint_interval"]
INTEGER_KEYS = ["simulation.steps", "simulation.threads", "insert[0].count", "insert[0].seed"]
INTEGER_HOSTILE = ["1e12", "99999999999999999999", "1.5", "true", "[1, 2]"]
ARRAY_KEYS = ["simulation.gravity", "domain.lo", "domain.hi", "domain.periodic",
              "wall[0].normal", "wall[0].point"]
ARRAY_HOSTILE = ["[0, 0, nan]", "[0, 0, inf]", "[0, 0]", "[0, 0, 0, 0]", "[1e308, 1e308, 1e308]",
                 "'x'", "[true, false, 1]"]
COLLIDE_KEYS = [
    "sphere1.radius", "sphere1.speed", "sphere2.density", "sphere1.youngs_modulus",
    "sphere2.film_thickness", "contact.restitution", "liquid.viscosity", "liquid.contact_angle",
    "run.time_step", "run.max_time", "run.initial_gap", "model.glass_transition_pressure"]
COLLIDE_HOSTILE = ["nan", "inf", "-1", "0", "5e-324", "1e308", "'x'"]


def must_refuse(value):
    return value in ("nan", "-nan", "inf", "-inf", "'text'", "'x'", "true", "[1, 2]",
                     "99999999999999999999", "1e12", "1.5")


def add_config_values():
    for key in SCENARIO_KEYS:
        for value in HOSTILE:
            simple("config", f"run --set {key}={value}",
                   lambda ctx, d, k=key, v=value: bed(ctx, os.path.join(d, "out"),
                                                       extra=["--set", f"{k}={v}"]),
                   expect="refuse" if must_refuse(value) else "any", names=(key, key.split(".")[-1]),
                   verify=v_run())
    for key in INTEGER_KEYS:
        for value in INTEGER_HOSTILE:
            simple("config", f"run --set {key}={value}",
                   lambda ctx, d, k=key, v=value: bed(ctx, os.path.join(d, "out"),
                                                       extra=["--set", f"{k}={v}"]),
                   expect="refuse", names=(key,), verify=v_run())
    for key in ARRAY_KEYS:
        for value in ARRAY_HOSTILE:
            refuse = "nan" in value or "inf" in value or value in ("[0, 0]", "[0, 0, 0, 0]", "'x'") or (
                key != "domain.periodic" and "true" in value)
            simple("config", f"run --set {key}={value}",
                   lambda ctx, d, k=key, v=value: bed(ctx, os.path.join(d, "out"),
                                                       extra=["--set", f"{k}={v}"]),
                   expect="refuse" if refuse else "any", names=(key, key.split(".")[0] + "."),
                   verify=v_run())
    for key in COLLIDE_KEYS:
        for value in COLLIDE_HOSTILE:
            simple("config", f"collide ss-3000cp --set {key}={value}",
                   lambda ctx, d, k=key, v=value: ["collide", case_file(ctx), "--json",
                                                   "--set", f"{k}={v}"],
                   expect="refuse" if must_refuse(value) else "any", names=(key, key.split(".")[-1]),
                   verify=v_collide_json)
    # Huge counts and indexes, the brief's two named cases.
    simple("config", "run --set insert[0].count=1e12",
           lambda ctx, d: bed(ctx, os.path.join(d, "out"), extra=["--set", "insert[0].count=1e12"]),
           expect="refuse", names=("insert[0].count",))
    simple("config", "check --set insert[99999999999999999999].radius=1e-3",
           lambda ctx, d: ["check", bed_file(ctx), "--set", "insert[99999999999999999999].radius=1e-3"],
           expect="refuse", names=("insert[99999999999999999999]",))
    simple("config", "check --set insert[1].radius=1e-3 (one past the last)",
           lambda ctx, d: ["check", bed_file(ctx), "--set", "insert[1].radius=1e-3"],
           expect="refuse", names=("insert[1]",))
    simple("config", "check --set insert[-1].radius=1e-3",
           lambda ctx, d: ["check", bed_file(ctx), "--set", "insert[-1].radius=1e-3"],
           expect="refuse", names=("insert[-1]",))
    simple("config", "check --set wall[18446744073709551616].type=plane",
           lambda ctx, d: ["check", bed_file(ctx), "--set", "wall[18446744073709551616].type=plane"],
           expect="refuse", names=("wall[18446744073709551616]",))
    simple("config", "random insertion of 1e8 spheres (memory bound)",
           lambda ctx, d: ["check", random_bed(ctx, d), "--set", "insert[0].count=100000000"],
           expect="any", names=("insert[0]", "random insertion"))
    simple("config", "lattice fill (count 0) of 1e-5 m spheres",
           lambda ctx, d: ["check", bed_file(ctx), "--set", "insert[0].count=0",
                           "--set", "insert[0].radius=1e-5", "--set", "simulation.time_step=1e-9"],
           expect="any", names=("insert[0]",))
    simple("config", "simulation.duration=1e30 (1e35 steps)",
           lambda ctx, d: ["check", bed_file(ctx), "--set", "simulation.duration=1e30"],
           expect="refuse", names=("simulation.duration",))
    simple("config", "simulation.threads=1024 with 40 steps",
           lambda ctx, d: bed(ctx, os.path.join(d, "out"), extra=["--set", "simulation.threads=1024"]),
           verify=v_run())
    simple("config", "gravity [0,0,-1e308] with --force",
           lambda ctx, d: bed(ctx, os.path.join(d, "out"),
                              extra=["--set", "simulation.gravity=[0,0,-1e308]", "--force"]),
           names=("simulation.gravity", "blew up", "bed"), verify=v_run())
    simple("config", "--set key given twice (the last wins)",
           lambda ctx, d: bed(ctx, os.path.join(d, "out"),
                              extra=["--set", "particles.friction=0.2", "--set", "particles.friction=0.3"]),
           expect="ok", verify=v_run())
    simple("config", "--set an unknown key",
           lambda ctx, d: bed(ctx, os.path.join(d, "out"), extra=["--set", "particles.frction=0.2"]),
           expect="refuse", names=("particles.frction",))
    simple("config", "--set a table onto a value (particles.density.x=1)",
           lambda ctx, d: bed(ctx, os.path.join(d, "out"), extra=["--set", "particles.density.x=1"]),
           expect="refuse", names=("particles.density",))
    simple("config", "--set model.name=nase",
           lambda ctx, d: bed(ctx, os.path.join(d, "out"), extra=["--set", "model.name=nase"]),
           expect="refuse", names=("model.name",))
    simple("config", "--set name to 10000 unicode characters",
           lambda ctx, d: bed(ctx, os.path.join(d, "out"), extra=["--set", "name=" + "\u00e9\u6c89" * 5000]),
           verify=v_run())


def random_bed(ctx, d):
    text = open(bed_file(ctx), encoding="utf-8").read()
    text = text.replace('method = "lattice"', 'method = "random"')
    text = re.sub(r"(?m)^gap_fraction.*\n", "", text)
    path = os.path.join(d, "random.toml")
    write(path, text)
    return path


def bed_text(ctx):
    return open(bed_file(ctx), encoding="utf-8").read()


def file_case(desc, make, command="run", expect="any", names=None, verify=None):
    """`command` on a scenario (or case) file made by make(ctx, dir) -> path."""
    def args(ctx, d):
        path = make(ctx, d)
        if command == "run":
            return ["run", path, "--quiet", "--set", "simulation.steps=40",
                    "--set", f'output.directory="{os.path.join(d, "out")}"']
        return [command, path]

    simple("config", f"{command} {desc}", args, expect=expect,
           names=names if names is not None else ("scenario.toml", "case.toml"),
           verify=verify or (v_run() if command == "run" else None))


def scenario_with(text_of, name="scenario.toml"):
    def make(ctx, d):
        path = os.path.join(d, name)
        data = text_of(ctx)
        write(path, data)
        return path
    return make


def add_config_files():
    # Empty, garbage, big, NUL, nesting, unicode.
    file_case("an empty scenario file", scenario_with(lambda ctx: ""), expect="refuse")
    file_case("an empty case file", scenario_with(lambda ctx: "", "case.toml"), command="check")
    file_case("4 kB of seeded binary garbage",
              scenario_with(lambda ctx: bytes(ctx.rng("garbage").randrange(256) for _ in range(4096))),
              expect="refuse")
    file_case("binary garbage as a case file",
              scenario_with(lambda ctx: bytes(ctx.rng("garbage2").randrange(256) for _ in range(4096)),
                            "case.toml"), command="collide", expect="refuse")
    file_case("10 MB: the bed and 10 MB of comment lines",
              scenario_with(lambda ctx: bed_text(ctx) + "\n" + ("# " + "x" * 98 + "\n") * 100000))
    file_case("10 MB: one 10 MB line of garbage",
              scenario_with(lambda ctx: "x" * 10_000_000), expect="refuse")
    file_case("10 MB: 10 MB string value of name",
              scenario_with(lambda ctx: 'name = "' + "n" * 10_000_000 + '"\n' + bed_text(ctx).replace(
                  'name = "settling-bed"', "")), verify=v_run())
    file_case("10 MB: 300000 unknown keys",
              scenario_with(lambda ctx: bed_text(ctx) + "\n[extra]\n" + "".join(
                  f"key{i:06d} = {i}.5e-3\n" for i in range(300000))), expect="refuse")
    file_case("a NUL byte at the start", scenario_with(lambda ctx: b"\0" + bed_text(ctx).encode()),
              expect="refuse")
    file_case("a NUL byte inside the name string",
              scenario_with(lambda ctx: bed_text(ctx).replace('"settling-bed"', '"settl\0ing"').encode()),
              expect="refuse")
    file_case("a NUL byte in a comment",
              scenario_with(lambda ctx: bed_text(ctx).replace("# A dry", "# A\0dry").encode()),
              expect="refuse")
    file_case("a NUL byte inside a key",
              scenario_with(lambda ctx: bed_text(ctx).replace("friction = 0.5", "fric\0tion = 0.5").encode()),
              expect="refuse")
    file_case("arrays nested 100000 deep",
              scenario_with(lambda ctx: bed_text(ctx) + "\n[extra]\nx = " + "[" * 100000 + "]" * 100000 + "\n"),
              expect="refuse")
    file_case("inline tables nested 100000 deep",
              scenario_with(lambda ctx: "x = " + "{a = " * 100000 + "1" + "}" * 100000 + "\n"),
              expect="refuse")
    file_case("arrays nested 200 deep (within the parser's limit)",
              scenario_with(lambda ctx: bed_text(ctx) + "\n[extra]\nx = " + "[" * 200 + "]" * 200 + "\n"),
              expect="refuse")
    file_case("100000 dotted key parts",
              scenario_with(lambda ctx: ".".join(["a"] * 100000) + " = 1\n"), expect="refuse")
    file_case("a unicode name (CJK, emoji, RTL override)",
              scenario_with(lambda ctx: bed_text(ctx).replace('"settling-bed"', '"\u6c89\u6bbf \U0001F9EA \u202eevil"')),
              verify=v_run())
    file_case("a unicode key",
              scenario_with(lambda ctx: bed_text(ctx).replace("friction = 0.5", "fricti\u00f6n = 0.5")),
              expect="refuse")
    file_case("a UTF-8 byte-order mark",
              scenario_with(lambda ctx: "\ufeff" + bed_text(ctx)))
    file_case("CRLF line endings", scenario_with(lambda ctx: bed_text(ctx).replace("\n", "\r\n")),
              verify=v_run())
    file_case("a lone CR line ending", scenario_with(lambda ctx: bed_text(ctx).replace("\n", "\r")),
              expect="refuse")
    file_case("invalid UTF-8 in a comment",
              scenario_with(lambda ctx: bed_text(ctx).replace("# A dry", "# A \xff\xfe dry").encode("latin-1")),
              expect="refuse")
    file_case("overlong UTF-8 in the name",
              scenario_with(lambda ctx: bed_text(ctx).encode().replace(b'"settling-bed"', b'"\xc0\xaf"')),
              expect="refuse")
    file_case("a duplicate key (friction twice)",
              scenario_with(lambda ctx: bed_text(ctx).replace("friction = 0.5", "friction = 0.5\nfriction = 0.4")),
              expect="refuse")
    file_case("a duplicate table ([domain] twice)",
              scenario_with(lambda ctx: bed_text(ctx) + "\n[domain]\nlo = [0.0, 0.0, 0.0]\n"),
              expect="refuse")
    file_case("[[insert]] and insert = 1",
              scenario_with(lambda ctx: "insert = 1\n" + bed_text(ctx)), expect="refuse")
    file_case("no [[insert]] table",
              scenario_with(lambda ctx: bed_text(ctx)[:bed_text(ctx).index("[[insert]]")]),
              expect="refuse")
    file_case("insert = [] (an empty array of tables)",
              scenario_with(lambda ctx: bed_text(ctx)[:bed_text(ctx).index("[[insert]]")] + "insert = []\n"),
              expect="refuse")
    file_case("steps = 99999999999999999999 (integer overflow)",
              scenario_with(lambda ctx: bed_text(ctx).replace("duration = 0.15", "steps = 99999999999999999999")),
              expect="refuse")
    file_case("steps = 0x28 (hex integer)",
              scenario_with(lambda ctx: bed_text(ctx).replace("duration = 0.15", "steps = 0x28")),
              verify=v_run())
    file_case("time_step as a date-time",
              scenario_with(lambda ctx: bed_text(ctx).replace("time_step = 4e-6", "time_step = 1979-05-27T07:32:00Z")),
              expect="refuse")
    file_case("both steps and duration",
              scenario_with(lambda ctx: bed_text(ctx).replace("duration = 0.15", "duration = 0.15\nsteps = 40")),
              command="check")
    file_case("1000 [[wall]] tables",
              scenario_with(lambda ctx: bed_text(ctx) + "".join(
                  '\n[[wall]]\ntype = "plane"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n'
                  for _ in range(1000))), verify=v_run())
    file_case("a study of 10000 values (check only)",
              scenario_with(lambda ctx: bed_text(ctx) + '\n[study]\nkey = "particles.friction"\nvalues = [' +
                            ", ".join(f"{0.1 + i * 1e-5:.6f}" for i in range(10000)) + "]\n"),
              command="check")
    file_case("a study over an unknown key",
              scenario_with(lambda ctx: bed_text(ctx) + '\n[study]\nkey = "particles.frction"\nvalues = [0.1]\n'),
              command="check", expect="refuse")
    file_case("a study value of the wrong type",
              scenario_with(lambda ctx: bed_text(ctx) + '\n[study]\nkey = "particles.friction"\nvalues = ["a"]\n'),
              command="check", expect="refuse")
    # Files that are not regular files.
    for kind in ("directory", "fifo", "devzero", "missing", "loop", "devnull"):
        def make(ctx, d, kind=kind):
            path = os.path.join(d, "scenario.toml")
            if kind != "missing":
                make_special(path, kind)
            return path
        for command in ("run", "check", "collide"):
            file_case(f"the file is a {kind}", make, command=command, expect="refuse",
                      names=("scenario.toml",))


# ---------------------------------------------------------------------------------------------
# 2. physical: the physical state


def sphere_scenario(rows, extra_sim="", walls=True, header="x,y,z,radius", gravity=None,
                    periodic="[true, true, false]", csv_bytes=None, extra_insert=""):
    """A dry box of particles from a sphere file (after tests/test_hostile_input.cpp)."""
    def make(ctx, d):
        csv = os.path.join(d, "spheres.csv")
        write(csv, csv_bytes if csv_bytes is not None else header + "\n" + "".join(r + "\n" for r in rows))
        text = f"""name = "from-file"
[domain]
lo = [0.0, 0.0, -0.002]
hi = [0.01, 0.01, 0.01]
periodic = {periodic}
[model]
name = "dry"
[simulation]
time_step = 1e-6
steps = 10
{"gravity = " + gravity if gravity else ""}
{extra_sim}
[output]
progress = false
"""
        if walls:
            text += '[[wall]]\ntype = "plane"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n'
        text += f'[[insert]]\nmethod = "file"\nfile = "spheres.csv"\n{extra_insert}\n'
        path = os.path.join(d, "scenario.toml")
        write(path, text)
        return path
    return make


def physical(desc, make, expect="any", names=("spheres.csv", "scenario.toml", "data row"),
             command="run", extra=(), steps=200):
    def args(ctx, d):
        path = make(ctx, d)
        if command == "run":
            return ["run", path, "--quiet", "--set", f"simulation.steps={steps}",
                    "--set", f'output.directory="{os.path.join(d, "out")}"', *extra]
        return [command, path, *extra]
    simple("physical", desc, args, expect=expect, names=names,
           verify=v_run() if command == "run" else None)


TWO = ["0.002,0.005,0.002,0.0005", "0.005,0.005,0.002,0.0005"]


def add_physical():
    same = "0.004,0.005,0.002,0.0005"
    physical("two identical rows", sphere_scenario([same, same]), expect="refuse")
    physical("two identical rows, allow_initial_overlap",
             sphere_scenario([same, same], "allow_initial_overlap = true"), expect="refuse")
    physical("identical rows far apart in the file",
             sphere_scenario([same] + [f"0.00{k},0.008,0.002,0.0003" for k in range(1, 9)] + [same]),
             expect="refuse")
    physical("rows equal across the periodic face (x = 0 and x = 0.01)",
             sphere_scenario(["0,0.005,0.002,0.0005", "0.01,0.005,0.002,0.0005"]), expect="refuse")
    physical("50 % overlap", sphere_scenario(["0.004,0.005,0.002,0.0005", "0.0045,0.005,0.002,0.0005"]),
             expect="refuse")
    physical("50 % overlap, allow_initial_overlap",
             sphere_scenario(["0.004,0.005,0.002,0.0005", "0.0045,0.005,0.002,0.0005"],
                             "allow_initial_overlap = true"))
    physical("99.9 % overlap, allow_initial_overlap",
             sphere_scenario(["0.004,0.005,0.002,0.0005", "0.0040005,0.005,0.002,0.0005"],
                             "allow_initial_overlap = true"))
    physical("0.9 % overlap (under the 1 % bound)",
             sphere_scenario(["0.004,0.005,0.002,0.0005", "0.0049955,0.005,0.002,0.0005"]), expect="ok")
    physical("1e-13 m apart (nearly coincident)",
             sphere_scenario(["0.004,0.005,0.002,0.0005", "0.0040000000000001,0.005,0.002,0.0005"]),
             expect="refuse")
    physical("a particle above the domain (closed z)",
             sphere_scenario(TWO + ["0.005,0.005,0.02,0.0005"]), expect="refuse")
    physical("a particle below the domain (closed z)",
             sphere_scenario(TWO + ["0.005,0.005,-0.01,0.0005"]), expect="refuse")
    physical("a particle outside along periodic x", sphere_scenario(TWO + ["0.05,0.005,0.003,0.0005"]))
    physical("a particle behind the wall", sphere_scenario(TWO + ["0.005,0.008,-0.0008,0.0005"]),
             expect="refuse")
    physical("a particle 0.5 % inside the wall", sphere_scenario(TWO + ["0.005,0.008,0.0004975,0.0005"]),
             expect="ok")
    physical("a particle 50 % inside the wall", sphere_scenario(TWO + ["0.005,0.008,0.00025,0.0005"]),
             expect="refuse")
    physical("a particle centred on the wall", sphere_scenario(TWO + ["0.005,0.008,0,0.0005"]),
             expect="refuse")
    physical("gravity along closed x, no wall", sphere_scenario(TWO, gravity="[-9.81, 0.0, 0.0]",
                                                                 periodic="[false, true, false]"),
             expect="refuse", names=("simulation.gravity",))
    physical("gravity up, no wall on top", sphere_scenario(TWO, gravity="[0.0, 0.0, 9.81]"),
             expect="refuse", names=("simulation.gravity",))
    physical("gravity down, no wall at all", sphere_scenario(TWO, walls=False), expect="refuse",
             names=("simulation.gravity",))
    physical("gravity down, no wall, allow_unconfined_fall, 20000 steps",
             sphere_scenario(TWO, "allow_unconfined_fall = true", walls=False), steps=20000)
    physical("gravity along periodic y (falls forever)",
             sphere_scenario(TWO, gravity="[0.0, -9.81, 0.0]"), steps=5000)
    physical("gravity 1e4 g along periodic x, --force",
             sphere_scenario(TWO, gravity="[-1e5, 0.0, 0.0]"), extra=("--force",), steps=5000)
    physical("no gravity", sphere_scenario(TWO, gravity="[0.0, 0.0, 0.0]"), expect="ok")
    physical("a particle at 100 m/s", sphere_scenario(TWO, header="x,y,z,radius,vx,vy,vz",
                                                      csv_bytes="x,y,z,radius,vx,vy,vz\n0.002,0.005,0.002,0.0005,100,0,0\n0.005,0.005,0.002,0.0005,0,0,0\n"),
             names=("simulation.time_step",))
    physical("a particle at 1e300 m/s, --force", sphere_scenario(TWO, csv_bytes="x,y,z,radius,vx,vy,vz\n0.002,0.005,0.002,0.0005,1e300,0,0\n0.005,0.005,0.002,0.0005,0,0,0\n"),
             extra=("--force",))
    physical("a particle of radius 0.1 m in a 10 mm box", sphere_scenario(["0.005,0.005,0.004,0.1"]),
             expect="refuse")
    physical("a radius of 5e-324 m", sphere_scenario(["0.005,0.005,0.004,5e-324"]), expect="refuse")
    physical("a radius of 0", sphere_scenario(["0.005,0.005,0.004,0"]), expect="refuse")
    physical("a negative radius", sphere_scenario(["0.005,0.005,0.004,-0.0005"]), expect="refuse")
    physical("NaN in a sphere file", sphere_scenario(["0.005,nan,0.004,0.0005"]), expect="refuse")
    physical("inf in a sphere file", sphere_scenario(["0.005,0.005,inf,0.0005"]), expect="refuse")
    physical("1e308 in a sphere file", sphere_scenario(["1e308,0.005,0.004,0.0005"]), expect="refuse")
    physical("a velocity of nan", sphere_scenario([], csv_bytes="x,y,z,radius,vx,vy,vz\n0.005,0.005,0.004,0.0005,nan,0,0\n"),
             expect="refuse")
    physical("a negative liquid_content column",
             sphere_scenario([], csv_bytes="x,y,z,radius,vx,vy,vz,liquid_content\n0.005,0.005,0.004,0.0005,0,0,0,-0.1\n"),
             expect="refuse")
    physical("a liquid_content of 1e308",
             sphere_scenario([], csv_bytes="x,y,z,radius,vx,vy,vz,liquid_content\n0.005,0.005,0.004,0.0005,0,0,0,1e308\n"),
             expect="refuse")
    physical("a missing column", sphere_scenario(["0.005,0.005,0.004"]), expect="refuse")
    physical("an extra column", sphere_scenario(["0.005,0.005,0.004,0.0005,1,2,3,4,5"]), expect="refuse")
    physical("a header only", sphere_scenario([]), expect="refuse")
    physical("no header", sphere_scenario([], csv_bytes="0.005,0.005,0.004,0.0005\n"))
    physical("an empty sphere file", sphere_scenario([], csv_bytes=""), expect="refuse")
    physical("a sphere file of binary garbage",
             sphere_scenario([], csv_bytes=bytes(random.Random(7).randrange(256) for _ in range(3000))),
             expect="refuse")
    physical("a cell of 'abc'", sphere_scenario(["0.005,abc,0.004,0.0005"]), expect="refuse")
    physical("a cell of '0x1p-3'", sphere_scenario(["0.005,0x1p-3,0.004,0.0005"]))
    physical("a cell of '0.005garbage'", sphere_scenario(["0.005garbage,0.005,0.004,0.0005"]),
             expect="refuse")
    physical("a cell with a NUL", sphere_scenario([], csv_bytes=b"x,y,z,radius\n0.005,0.005\x00,0.004,0.0005\n"),
             expect="refuse")
    physical("CRLF sphere file", sphere_scenario([], csv_bytes="x,y,z,radius\r\n0.005,0.005,0.004,0.0005\r\n"))
    physical("a 200000-column header", sphere_scenario(
        [], csv_bytes=",".join(f"c{i}" for i in range(200000)) + "\n" + ",".join("1" for _ in range(200000)) + "\n"),
        expect="refuse")
    physical("100000 rows (mostly overlapping)", sphere_scenario(
        [f"{0.0001 + (i % 97) * 1e-4:.6f},{0.0001 + (i // 97 % 97) * 1e-4:.6f},{0.001 + (i // 9409) * 1e-4:.6f},0.00005"
         for i in range(100000)]), command="check")
    physical("the sphere file is a FIFO", lambda ctx, d: fifo_sphere(sphere_scenario(TWO), ctx, d),
             expect="refuse")
    physical("the sphere file is a directory", lambda ctx, d: dir_sphere(sphere_scenario(TWO), ctx, d),
             expect="refuse")
    physical("the sphere file is missing", lambda ctx, d: missing_sphere(sphere_scenario(TWO), ctx, d),
             expect="refuse")
    physical("a wall with a zero normal", lambda ctx, d: edit(sphere_scenario(TWO), ctx, d,
                                                              "normal = [0.0, 0.0, 1.0]", "normal = [0.0, 0.0, 0.0]"),
             expect="refuse", names=("wall[0]", "normal"))
    physical("a wall with a 1e-320 normal", lambda ctx, d: edit(sphere_scenario(TWO), ctx, d,
                                                                "normal = [0.0, 0.0, 1.0]", "normal = [0.0, 0.0, 1e-320]"),
             expect="any", names=("wall[0]", "normal"))
    physical("domain hi == lo along z", lambda ctx, d: edit(sphere_scenario(TWO), ctx, d,
                                                            "hi = [0.01, 0.01, 0.01]", "hi = [0.01, 0.01, -0.002]"),
             expect="refuse", names=("domain",))
    physical("domain hi < lo", lambda ctx, d: edit(sphere_scenario(TWO), ctx, d,
                                                   "hi = [0.01, 0.01, 0.01]", "hi = [-0.01, 0.01, 0.01]"),
             expect="refuse", names=("domain",))
    physical("a periodic length below twice the cut-off", lambda ctx, d: edit(sphere_scenario(["0.0005,0.0005,0.002,0.0004"]), ctx, d,
                                                                             "hi = [0.01, 0.01, 0.01]", "hi = [0.0012, 0.01, 0.01]"),
             expect="refuse", names=("domain", "periodic"))
    physical("a Davis model without films", lambda ctx, d: edit(sphere_scenario(TWO), ctx, d,
                                                                'name = "dry"', 'name = "davis-pgt"'),
             expect="refuse", names=("davis", "film", "liquid"))
    physical("a film thicker than the particle",
             sphere_scenario(TWO, extra_insert="film_thickness = 0.001"), expect="refuse",
             names=("film_thickness",))
    physical("a wet easo bed (liquid_content 0.05)", lambda ctx, d: edit(sphere_scenario(TWO, extra_insert="liquid_content = 0.05"),
                                                                         ctx, d, 'name = "dry"', 'name = "easo"'),
             expect="ok")
    # Too large a time step with --force: stopped by the guard (exit 1) or run; never nan.
    for factor in (2, 10, 100, 1000):
        simple("physical", f"settling bed, time step {factor}x the stable limit, --force",
               lambda ctx, d, f=factor: bed(ctx, os.path.join(d, "out"), 400,
                                            ["--set", f"simulation.time_step={5.29e-6 * f:.4g}", "--force"]),
               names=("bed", "blew up", "time step"), verify=v_run())
    simple("physical", "settling bed, time step 10x the limit without --force",
           lambda ctx, d: bed(ctx, os.path.join(d, "out"), 40, ["--set", "simulation.time_step=5.3e-5"]),
           expect="refuse", names=("simulation.time_step",))
    simple("physical", "collide, time step 100x the limit, --force, --json",
           lambda ctx, d: ["collide", case_file(ctx), "--json", "--force", "--set", "model.name=easo",
                           "--set", "run.time_step=1e-5", "--set", "run.adaptive_time_step=false"],
           verify=v_collide_json)
    simple("physical", "collide dry hooke e_d = 1, time step 1.8x the Rayleigh limit, --force",
           lambda ctx, d: ["collide", "--json", "--force", "--set", "contact.model=hooke",
                           "--set", "contact.restitution=1", "--set", "run.time_step=5e-6",
                           "--set", "run.adaptive_time_step=false"],
           verify=v_collide_json)
    simple("physical", "sweep, time step 100x the limit, --force",
           lambda ctx, d: ["sweep", "--models", "easo,davis-og", "--speeds", "0.05,0.5,2", "--force",
                           "--no-plot", "--out", "out", "--set", "run.time_step=1e-5",
                           "--set", "run.adaptive_time_step=false"],
           verify=v_sweep())
    simple("physical", "chain of 101 spheres (above the limit of 100)",
           lambda ctx, d: ["check", example(ctx, "stokes-cradle-chain.toml"), "--set", "insert[0].count=101"],
           expect="refuse", names=("count",))
    simple("physical", "chain with target_gap -0.9 r (beyond -r/2)",
           lambda ctx, d: ["check", example(ctx, "stokes-cradle-chain.toml"),
                           "--set", "insert[0].target_gap=-0.01143"], expect="refuse", names=("target_gap",))
    simple("physical", "chain with the striker inside the first target (striker_gap -r)",
           lambda ctx, d: ["check", example(ctx, "stokes-cradle-chain.toml"),
                           "--set", "insert[0].striker_gap=-0.0127"], expect="refuse", names=("striker_gap",))
    simple("physical", "pair at impact_angle pi/2",
           lambda ctx, d: ["check", example(ctx, "oblique-wet-collision.toml"),
                           "--set", "study.values=[1.5707963267948966]"], expect="refuse",
           names=("impact_angle", "study"))
    for angles in ("[0.0, 0.7]", "[1.4, 1.5707963]"):
        simple("physical", f"oblique pair over impact angles {angles} (e_n in [0, 1])",
               lambda ctx, d, a=angles: ["run", example(ctx, "oblique-wet-collision.toml"), "--quiet",
                                         "--set", f"study.values={a}",
                                         "--set", f'output.directory="{os.path.join(d, "out")}"'],
               expect="ok", verify=v_run())
    simple("physical", "chain of 5 at 0.3 m/s, full run",
           lambda ctx, d: ["run", example(ctx, "stokes-cradle-chain.toml"), "--quiet",
                           "--set", "insert[0].count=5", "--set", "study.values=[0.3]",
                           "--set", f'output.directory="{os.path.join(d, "out")}"'],
           expect="ok", verify=v_run())


def example(ctx, name):
    return os.path.join(ctx.source, "examples", "scenarios", name)


def edit(make, ctx, d, old, new):
    path = make(ctx, d)
    text = open(path, encoding="utf-8").read()
    assert old in text, old
    write(path, text.replace(old, new))
    return path


def fifo_sphere(make, ctx, d):
    path = make(ctx, d)
    os.remove(os.path.join(d, "spheres.csv"))
    os.mkfifo(os.path.join(d, "spheres.csv"))
    return path


def dir_sphere(make, ctx, d):
    path = make(ctx, d)
    os.remove(os.path.join(d, "spheres.csv"))
    os.mkdir(os.path.join(d, "spheres.csv"))
    return path


def missing_sphere(make, ctx, d):
    path = make(ctx, d)
    os.remove(os.path.join(d, "spheres.csv"))
    return path


# ---------------------------------------------------------------------------------------------
# 3. cli: command-line arguments


def tracks(ctx):
    """A folder of synthetic tracks, made once."""
    def make():
        d = ctx.mk("tracks")
        res = ctx.execute(["synth-tracks", "--stokes", "1:5:4", "--out", "tr"], d)
        if res.rc != 0:
            raise RuntimeError(f"synth-tracks failed: {res.err[:300]}")
        return os.path.join(d, "tr")
    return ctx.once("tracks", make)


def one_track(ctx):
    folder = tracks(ctx)
    return os.path.join(folder, sorted(os.listdir(folder))[0])


def fit_data(ctx, d, text):
    path = os.path.join(d, "data.csv")
    write(path, text)
    return path


GOOD_DATA = "stokes,restitution,restitution_error\n1,0.2,0.05\n2,0.5,0.05\n4,0.7,0.05\n8,0.8,0.05\n"


def add_cli():
    cli = "cli"
    for sub in ("run", "sweep", "collide", "fit", "synth-tracks", "analyze", "check", "models"):
        simple(cli, f"{sub} --bogus", [sub, "--bogus"], expect="refuse", names=("--bogus",))
        simple(cli, f"{sub} --set (no value)", [sub, "--set"], expect="refuse", names=("--set",))
    simple(cli, "unknown subcommand", ["nosuch"], expect="refuse", names=("nosuch",))
    simple(cli, "no subcommand", [], expect="any")
    simple(cli, "an empty subcommand", [""], expect="refuse")
    simple(cli, "--version", ["--version"], expect="ok")
    simple(cli, "run with no scenario", ["run"], expect="refuse", names=("scenario",))
    simple(cli, "run with two scenarios", lambda ctx, d: ["run", bed_file(ctx), bed_file(ctx)],
           expect="refuse")
    simple(cli, "run --restart --overwrite", lambda ctx, d: bed(ctx, "out", extra=["--restart", "--overwrite"]),
           expect="refuse", names=("--restart", "--overwrite"))
    for bad in ("sphere1.speed", "=1", "", "sphere1.speed=", "sphere1.speed=1 2", "a.b.c.d=1",
                "sphere1.speed=\x01\x1b[31m", "sphere1..speed=1", "[sphere1]=1", "sphere1.speed==1",
                "sphere1.speed=0.2 # comment", "sphere1=1", "'sphere1.speed'=0.2"):
        simple(cli, f"collide --set {bad!r}", ["collide", "--json", "--set", bad],
               expect="refuse" if bad not in ("sphere1.speed=0.2 # comment", "'sphere1.speed'=0.2") else "any",
               names=("--set", "sphere1", "a.b", "[sphere1]"), verify=v_collide_json)
    for value in ("0", "-1", "1000000001", "abc", "1e3", "99999999999999999999", ""):
        simple(cli, f"collide --check --check-every {value!r}",
               ["collide", "--check", "--check-every", value], expect="refuse", names=("--check-every",))
    simple(cli, "collide --check --check-every 1", ["collide", "--check", "--check-every", "1", "--json"],
           expect="ok", verify=v_collide_json)
    simple(cli, "sweep --check-every 0", ["sweep", "--check", "--check-every", "0", "--out", "out"],
           expect="refuse", names=("--check-every",))
    for value in ("1:2", "1:0.5:3", "0:1:3", "-1:1:3", "1:2:0", "1:2:-3", "nan:1:3", "1:inf:3",
                  "1:2:3:4", ":", "", "1:2:x", "1:2:1.5", "1e-320:1:3", "1:1e308:3",
                  "1:2:99999999999999999999", "1:2:100000000"):
        simple(cli, f"sweep --stokes {value!r}",
               ["sweep", "--stokes", value, "--no-plot", "--out", "out", "--models", "davis-og"],
               expect="any" if value in ("", "1e-320:1:3") else "refuse", names=("--stokes", "St "),
               verify=v_sweep())
    simple(cli, "sweep --stokes 2:2:1 (one point)",
           ["sweep", "--stokes", "2:2:1", "--no-plot", "--out", "out", "--models", "davis-og"],
           expect="ok", verify=v_sweep())
    for value in ("", ",", "easo,", "EASO", "all", "easo,,washino", "nase"):
        simple(cli, f"sweep --models {value!r}",
               ["sweep", "--models", value, "--speeds", "0.2", "--no-plot", "--out", "out"],
               expect="any", names=("--models",), verify=v_sweep())
    for value in ("0", "-1", "nan", "inf", "1e308", "0.1,,0.2", "abc", "101", "5e-324"):
        simple(cli, f"sweep --speeds {value!r}",
               ["sweep", "--speeds", value, "--models", "davis-og", "--no-plot", "--out", "out"],
               expect="any" if value in ("5e-324", "0.1,,0.2") else "refuse", names=("--speeds", "speed"),
               verify=v_sweep())
    simple(cli, "sweep --stokes and --speeds", ["sweep", "--stokes", "1:2:3", "--speeds", "0.1"],
           expect="refuse", names=("--stokes", "--speeds"))
    for value in ("-1", "99999999999", "abc", "100000"):
        simple(cli, f"sweep --threads {value}",
               ["sweep", "--threads", value, "--speeds", "0.2", "--models", "davis-og", "--no-plot",
                "--out", "out"], names=("--threads",), verify=v_sweep())
    simple(cli, "sweep of a missing case file", ["sweep", "missing.toml", "--out", "out"],
           expect="refuse", names=("missing.toml",))
    simple(cli, "sweep of the same case file twice",
           lambda ctx, d: ["sweep", case_file(ctx), case_file(ctx), "--speeds", "0.2", "--no-plot",
                           "--out", "out"], expect="refuse", names=("ss-3000cp", "name"))
    # Repeated points: computed once, shown twice, equal rows.
    simple(cli, "sweep --models easo,easo (repeated model)",
           ["sweep", "--models", "easo,easo", "--speeds", "0.1", "--no-plot", "--out", "out"],
           expect="ok", verify=lambda ctx, d, res: v_sweep()(ctx, d, res) + repeated_rows(d, "model"))
    simple(cli, "sweep --speeds 0.1,0.1 (repeated speed)",
           ["sweep", "--models", "easo", "--speeds", "0.1,0.1", "--no-plot", "--out", "out"],
           expect="ok", verify=lambda ctx, d, res: v_sweep()(ctx, d, res) + repeated_rows(d, "speed"))
    simple(cli, "sweep --threads 2 equals the serial reference",
           lambda ctx, d: SWEEP[:SWEEP.index("--threads")] + ["--threads", "2"] + SWEEP[SWEEP.index("--threads") + 2:] + ["out"],
           expect="ok", verify=lambda ctx, d, res: equal_rows(ctx, d))
    simple(cli, "collide --models easo,easo (repeated)", ["collide", "--models", "easo,easo", "--json",
                                                          "--set", "sphere2.film_thickness=2e-4"],
           expect="ok", verify=lambda ctx, d, res: v_collide_json(ctx, d, res) + equal_models(res))
    for value in ("", ",", "nosuch", "easo,nosuch"):
        simple(cli, f"collide --models {value!r}", ["collide", "--models", value],
               expect="any" if value == "" else "refuse", names=("--models",))
    simple(cli, "collide --trajectory into a missing folder",
           ["collide", "--trajectory", "no/such/dir/t.csv"], names=("no/such/dir",),
           verify=lambda ctx, d, res: written(d, "no/such/dir/t.csv", res))
    simple(cli, "collide --trajectory to a folder", ["collide", "--trajectory", "."], expect="refuse",
           names=("--trajectory", "."))
    simple(cli, "collide --trajectory of an easo run: finite",
           lambda ctx, d: ["collide", case_file(ctx), "--set", "model.name=easo", "--trajectory", "t.csv"],
           expect="ok", verify=lambda ctx, d, res: check_csv_numbers(os.path.join(d, "t.csv")) + v_text(ctx, d, res))
    simple(cli, "collide --plot into a missing folder", ["collide", "--plot", "no/such/fig.png"],
           names=("no/such",), verify=lambda ctx, d, res: written(d, "no/such/fig.svg", res))
    simple(cli, "collide --check-dump into a missing folder",
           ["collide", "--check", "--check-dump", "no/such/dump.csv", "--json"], expect="any",
           verify=v_collide_json)
    # fit (on the paper's 3000 cP case, so that every model has its films)
    def fit(ctx, d, text, *flags):
        return ["fit", fit_data(ctx, d, text), "--config", case_file(ctx), "--no-plot", *flags]
    simple(cli, "fit --grid 100000000", lambda ctx, d: fit(ctx, d, GOOD_DATA, "--model", "easo",
                                                          "--grid", "100000000"),
           expect="refuse", names=("--grid",))
    for grid in ("0", "1", "2", "-1", "abc"):
        simple(cli, f"fit --grid {grid}", lambda ctx, d, g=grid: fit(ctx, d, GOOD_DATA, "--model", "davis-og",
                                                                    "--grid", g, "--json"),
               names=("--grid",), verify=v_json_stdout)
    for model in ("nosuch", "", "easo,easo", "all,easo", "dry"):
        simple(cli, f"fit --model {model!r}", lambda ctx, d, m=model: fit(ctx, d, GOOD_DATA, "--model", m,
                                                                          "--grid", "5", "--json"),
               names=("--model", "dry"), verify=v_json_stdout)
    for param in ("bogus", "min_gap_ratio=5:1", "min_gap_ratio=0:0.5", "min_gap_ratio=nan:0.5",
                  "min_gap_ratio=0.1:inf", "min_gap_ratio=0.1", "min_gap_ratio=0.1:0.1",
                  "glass_transition_pressure=1e5:1e10", "restitution=0:2"):
        simple(cli, f"fit davis-og --param {param}",
               lambda ctx, d, p=param: fit(ctx, d, GOOD_DATA, "--model", "davis-og", "--grid", "5",
                                           "--param", p, "--json"),
               names=("--param", "min_gap_ratio", "restitution", "glass_transition_pressure"),
               verify=v_json_stdout)
    data_cases = {
        "an empty file": "",
        "a header only": "stokes,restitution,restitution_error\n",
        "one point": "stokes,restitution,restitution_error\n2,0.5,0.05\n",
        "sigma 0": "stokes,restitution,restitution_error\n1,0.2,0\n2,0.5,0\n4,0.7,0\n",
        "a negative sigma": "stokes,restitution,restitution_error\n1,0.2,-0.05\n2,0.5,0.05\n",
        "nan values": "stokes,restitution,restitution_error\nnan,0.2,0.05\n2,nan,0.05\n",
        "inf values": "stokes,restitution,restitution_error\ninf,0.2,0.05\n2,0.5,inf\n",
        "a negative St": "stokes,restitution,restitution_error\n-1,0.2,0.05\n2,0.5,0.05\n",
        "e above 1": "stokes,restitution,restitution_error\n1,1.5,0.05\n2,3,0.05\n",
        "St of 1e308": "stokes,restitution,restitution_error\n1e308,0.5,0.05\n2,0.5,0.05\n",
        "St of 5e-324": "stokes,restitution,restitution_error\n5e-324,0.5,0.05\n2,0.5,0.05\n",
        "duplicate columns": "stokes,stokes,restitution,restitution_error\n1,1,0.2,0.05\n",
        "missing columns": "stokes\n1\n2\n",
        "200000 header columns": ",".join(f"c{i}" for i in range(200000)) + "\n",
        "short rows": "stokes,restitution,restitution_error\n1,0.2\n",
        "binary garbage": bytes(random.Random(3).randrange(256) for _ in range(5000)),
    }
    for name, text in data_cases.items():
        simple(cli, f"fit easo on {name}", lambda ctx, d, t=text: fit(ctx, d, t, "--model", "easo",
                                                                     "--grid", "5", "--json"),
               names=("data.csv", "measured"), verify=v_json_stdout)
    for kind in ("fifo", "directory", "devzero"):
        simple(cli, f"fit on a {kind}", lambda ctx, d, k=kind: ["fit", special(d, k), "--model", "easo", "--no-plot"],
               expect="refuse", names=("data.csv",))
    # synth-tracks
    for flag, value in (("--fps", "1e12"), ("--fps", "0"), ("--fps", "-1"), ("--fps", "nan"),
                        ("--fps", "inf"), ("--noise", "-1"), ("--noise", "nan"), ("--noise", "1e308"),
                        ("--before", "1e12"), ("--after", "-5"), ("--after", "nan"),
                        ("--time-unit", "h"), ("--length-unit", "km"), ("--px-per-mm", "0"),
                        ("--px-per-mm", "-1"), ("--seed", "18446744073709551616"), ("--seed", "-1"),
                        ("--stokes", "1:2:0"), ("--stokes", "abc"), ("--stokes", "0"),
                        ("--stokes", "1e308"), ("--stokes", "1,,2"), ("--fps", "1e7")):
        extra = ["--length-unit", "px"] if flag == "--px-per-mm" else []
        simple(cli, f"synth-tracks {flag} {value}", ["synth-tracks", flag, value, "--out", "tr", *extra],
               expect="any" if (flag, value) in (("--fps", "1e7"), ("--noise", "1e308"), ("--seed", "-1"),
                                                 ("--seed", "18446744073709551616")) else "refuse",
               names=(flag, flag.lstrip("-")), verify=lambda ctx, d, res: tracks_problems(d))
    simple(cli, "synth-tracks --noise 0 then analyze", lambda ctx, d: ["synth-tracks", "--noise", "0", "--out", "tr"],
           expect="ok", verify=lambda ctx, d, res: tracks_problems(d) + analyze_again(ctx, d))
    # analyze
    wide = ",".join(f"c{i}" for i in range(200000)) + "\n" + ",".join("1" for _ in range(200000)) + "\n"
    analyze_files = {
        "a 200000-column header": (wide, "refuse"),
        "200000 columns named t,x1,x2 among them": ("t,x1,x2," + wide, "any"),
        "binary garbage": (bytes(random.Random(5).randrange(256) for _ in range(20000)), "refuse"),
        "an empty file": ("", "refuse"),
        "a header only": ("t,x1,x2\n", "refuse"),
        "one row": ("t,x1,x2\n0,0,0.03\n", "refuse"),
        "constant positions": ("t,x1,x2\n" + "".join(f"{i * 1e-3},0,0.03\n" for i in range(100)), "refuse"),
        "nan positions": ("t,x1,x2\n" + "".join(f"{i * 1e-3},nan,0.03\n" for i in range(100)), "refuse"),
        "inf times": ("t,x1,x2\n" + "".join(f"inf,{i},0.03\n" for i in range(100)), "refuse"),
        "times going backwards": ("t,x1,x2\n" + "".join(f"{-i * 1e-3},{i * 1e-4},0.03\n" for i in range(100)), "any"),
        "repeated times": ("t,x1,x2\n" + "".join(f"0,{i * 1e-4},0.03\n" for i in range(100)), "refuse"),
        "1e308 positions": ("t,x1,x2\n" + "".join(f"{i * 1e-3},{1e308 if i % 2 else -1e308},0.03\n" for i in range(100)), "any"),
        "duplicate columns": ("t,x1,x1,x2\n0,0,0,1\n", "refuse"),
        "a 1 MB cell": ("t,x1,x2\n" + "1" * 1_000_000 + ",0,0\n", "refuse"),
        "a NUL in the header": (b"t,x1\x00,x2\n0,0,0\n", "refuse"),
    }
    for name, (text, expect) in analyze_files.items():
        simple(cli, f"analyze {name}", lambda ctx, d, t=text: ["analyze", fit_data(ctx, d, t), "--json", "--no-plot"],
               expect=expect, names=("data.csv",), verify=v_json_stdout)
    for kind in ("fifo", "directory", "devzero"):
        simple(cli, f"analyze a {kind}", lambda ctx, d, k=kind: ["analyze", special(d, k), "--no-plot",
                                                                 "--table", "m.csv"],
               expect="refuse" if kind != "directory" else "any", names=("data.csv",))
    simple(cli, "analyze a folder with a FIFO among the tracks",
           lambda ctx, d: ["analyze", tracks_with(ctx, d, "fifo"), "--no-plot", "--table", "m.csv"],
           names=("bad.csv",), verify=lambda ctx, d, res: table_problems(d))
    simple(cli, "analyze a folder with a garbage track",
           lambda ctx, d: ["analyze", tracks_with(ctx, d, "garbage"), "--no-plot", "--table", "m.csv"],
           names=("bad.csv",), verify=lambda ctx, d, res: table_problems(d))
    for flags in (["--delimiter", ""], ["--delimiter", "xx"], ["--delimiter", "\n"], ["--time-unit", "frame"],
                  ["--time-unit", "frame", "--fps", "0"], ["--pre", "5:1"], ["--pre", "nan:1"],
                  ["--post", "a:b"], ["--guard", "-1"], ["--guard", "nan"], ["--guard", "1e308"],
                  ["--significance", "nan"], ["--significance", "-1"], ["--collision-time", "1e308"],
                  ["--collision-time", "nan"], ["--length-unit", "px"], ["--length-unit", "px", "--px-per-mm", "0"],
                  ["--time-column", ""], ["--x1-column", "x2"], ["--time-unit", "fortnight"]):
        simple(cli, f"analyze a track {' '.join(flags)!r}",
               lambda ctx, d, f=flags: ["analyze", one_track(ctx), "--json", *f],
               names=tuple(x for x in flags if x.startswith("--")) + ("track-01",), verify=v_json_stdout)
    # check
    simple(cli, "check a missing file", ["check", "missing.toml"], expect="refuse", names=("missing.toml",))
    simple(cli, "check --force on the built-in case", ["check", "--force"], expect="ok")
    simple(cli, "models --json (no such flag)", ["models", "--json"], expect="refuse", names=("--json",))
    simple(cli, "a 100 kB argument", ["collide", "--set", "name=" + "a" * 100000, "--json"],
           verify=v_collide_json)
    simple(cli, "a 100 kB unknown key", ["collide", "--set", "k" * 100000 + "=1"], expect="refuse",
           names=("kkkk",))


def written(d, name, res):
    """An accepted output option must have written its file, with finite numbers in a CSV."""
    path = os.path.join(d, name)
    if res.rc != 0:
        return []
    if not os.path.isfile(path):
        return [f"exit 0 but {name} was not written"]
    return check_csv_numbers(path) if name.endswith(".csv") else []


def make_special(path, kind):
    """Puts at `path` what is not a readable regular file: a directory, a FIFO, a link to
    /dev/zero or /dev/null, a link to itself or to nothing, or an empty file. Returns whether
    `kind` was one of these."""
    if kind == "directory":
        os.mkdir(path)
    elif kind == "fifo":
        os.mkfifo(path)
    elif kind in ("devzero", "devnull"):
        os.symlink("/dev/zero" if kind == "devzero" else "/dev/null", path)
    elif kind == "loop":
        os.symlink(path, path)
    elif kind == "dangling":
        os.symlink(os.path.join(os.path.dirname(path), "nowhere"), path)
    elif kind == "empty":
        write(path, b"")
    else:
        return False
    return True


def special(d, kind):
    path = os.path.join(d, "data.csv")
    make_special(path, kind if kind in ("fifo", "directory") else "devzero")
    return path


def tracks_with(ctx, d, kind):
    folder = os.path.join(d, "tr")
    shutil.copytree(tracks(ctx), folder)
    bad = os.path.join(folder, "bad.csv")
    if kind == "fifo":
        os.mkfifo(bad)
    else:
        write(bad, bytes(ctx.rng("bad-track").randrange(256) for _ in range(2000)))
    return folder


def table_problems(d):
    path = os.path.join(d, "m.csv")
    if not os.path.isfile(path):
        return []
    return check_csv_numbers(path, text_columns=("file", "outcome"))


def tracks_problems(d):
    folder = os.path.join(d, "tr")
    problems = []
    if os.path.isdir(folder):
        for name in sorted(os.listdir(folder))[:3]:
            problems += check_csv_numbers(os.path.join(folder, name))
    return problems


def analyze_again(ctx, d):
    res = ctx.execute(["analyze", "tr", "--no-plot", "--table", "m.csv"], d)
    if res.rc != 0:
        return [f"analyze of the noiseless tracks: exit {res.rc}: {res.err[:150]}"]
    return table_problems(d)


def repeated_rows(d, column):
    """The built-in sweep has two cases; a point asked for twice gives two equal rows in each."""
    rows = sweep_rows(os.path.join(d, "out", "sweep.csv"))
    if len(rows) != 5:
        return [f"sweep.csv holds {len(rows) - 1} rows, expected 4 (2 cases x 2)"]
    for a, b in ((rows[1], rows[2]), (rows[3], rows[4])):
        if a != b:
            return [f"the repeated {column} gives different rows: {a!r} / {b!r}"]
    return []


def equal_rows(ctx, d):
    _, _, reference = sweep_reference(ctx)
    rows = sweep_rows(os.path.join(d, "out", "sweep.csv"))
    return [] if rows == reference else ["the 2-thread table differs from the serial reference"]


def equal_models(res):
    try:
        a, b = json.loads(res.out)
    except (ValueError, TypeError):
        return ["collide --models easo,easo did not print two objects"]
    keys = ("restitution", "outcome", "v1_final", "v2_final", "steps")
    return [] if all(a.get(k) == b.get(k) for k in keys) else ["the two easo runs differ"]


# ---------------------------------------------------------------------------------------------
# 4. readback: files read back


def damaged_run(ctx, d, damage, steps=SHORT_STEPS + 200, extra=("--restart",)):
    """Copies the short reference run, damages it, continues it with --restart."""
    ref, _ = short_reference(ctx)
    out = os.path.join(d, "out")
    shutil.copytree(ref, out, symlinks=True)
    note = damage(out) or ""
    res = ctx.execute(short_bed(ctx, out, steps, list(extra)), d)
    return res, out, note


def extended_reference(ctx):
    return straight_run(ctx, "short-ext", lambda out: short_bed(ctx, out, SHORT_STEPS + 200))


def readback(desc, damage, names=("checkpoint",), require=None, compare=True, steps=SHORT_STEPS + 200):
    """The short run damaged, then --restart to 200 more steps: refused with a clear message
    (`require`: a pattern the message must hold), or accepted with the straight run's bits."""
    def fn(ctx):
        d = ctx.mk("readback")
        res, out, note = damaged_run(ctx, d, lambda o: damage(ctx, o), steps)
        cls, why = classify(res, "any", names, check_run_dir(out) if res.rc == 0 else [])
        if cls == "ok" and compare:
            ext, _ = extended_reference(ctx)
            diff = differences(ext, out)
            if diff:
                cls, why = "silent wrong output", "accepted, but " + "; ".join(diff)
        if require and cls == "clear refusal" and not re.search(require, res.err):
            cls, why = "unclear refusal", f"the message does not say {require!r}"
        return cls, "; ".join(x for x in (note, why) if x), res.err
    CASES.append(Case("readback", desc, fn))


def replace_with(name, kind):
    def damage(ctx, out):
        path = os.path.join(out, name)
        if os.path.isdir(path) and not os.path.islink(path):
            shutil.rmtree(path)
        elif os.path.lexists(path):
            os.remove(path)
        make_special(path, kind)
    return damage


def truncate(name, keep):
    def damage(ctx, out):
        path = os.path.join(out, name)
        data = read(path)
        n = keep(len(data))
        write(path, data[:n])
        return f"kept {n} of {len(data)} bytes"
    return damage


def flip(name, k):
    def damage(ctx, out):
        path = os.path.join(out, name)
        data = bytearray(read(path))
        rng = ctx.rng(f"flip:{name}:{k}")
        at = rng.randrange(len(data))
        bit = rng.randrange(8)
        data[at] ^= 1 << bit
        write(path, bytes(data))
        return f"bit {bit} of byte {at} of {len(data)}"
    return damage


def add_readback():
    ck, se = "checkpoint.bin", "series.csv"
    for kind in ("directory", "fifo", "devzero", "devnull", "dangling", "empty"):
        readback(f"checkpoint.bin replaced by: {kind}", replace_with(ck, kind))
    readback("checkpoint.bin deleted", lambda ctx, out: os.remove(os.path.join(out, ck)))
    for label, keep in (("to 0 bytes", lambda n: 0), ("to 1 byte", lambda n: 1),
                        ("to half", lambda n: n // 2), ("by 1 byte", lambda n: n - 1),
                        ("by 8 bytes (the checksum)", lambda n: n - 8)):
        readback(f"checkpoint.bin truncated {label}", truncate(ck, keep), require="damaged|truncat|short")
    readback("checkpoint.bin with a byte appended",
             lambda ctx, out: write(os.path.join(out, ck), read(os.path.join(out, ck)) + b"\0"),
             require="damaged")
    readback("checkpoint.bin doubled",
             lambda ctx, out: write(os.path.join(out, ck), read(os.path.join(out, ck)) * 2))
    for k in range(36):
        readback(f"checkpoint.bin with flipped bit #{k}", flip(ck, k), require="damaged")
    readback("checkpoint.bin of a run with another density",
             lambda ctx, out: other_checkpoint(ctx, out, "particles.density=2600"))
    readback("checkpoint.bin of a run with another model",
             lambda ctx, out: other_checkpoint(ctx, out, "model.name=easo"))
    readback("checkpoint.bin swapped with series.csv", lambda ctx, out: swap(out, ck, se))
    readback("series.csv deleted", lambda ctx, out: os.remove(os.path.join(out, se)), names=(se,))
    readback("series.csv truncated to half", truncate(se, lambda n: n // 2), names=(se,))
    readback("series.csv truncated by 1 byte", truncate(se, lambda n: n - 1), names=(se,))
    readback("series.csv with a row appended",
             lambda ctx, out: write(os.path.join(out, se), read(os.path.join(out, se)) + b"1,2,3\n"),
             names=(se,))
    readback("series.csv with one changed digit", flip_digit(se), names=(se,))
    for kind in ("directory", "fifo", "devzero"):
        readback(f"series.csv replaced by: {kind}", replace_with(se, kind), names=(se,))
    readback("particles.pvd deleted", lambda ctx, out: os.remove(os.path.join(out, "particles.pvd")),
             names=("particles.pvd",))
    readback("particles.pvd replaced by: fifo", replace_with("particles.pvd", "fifo"),
             names=("particles.pvd",))
    readback("a frame listed in the .pvd deleted",
             lambda ctx, out: os.remove(os.path.join(out, sorted(n for n in os.listdir(out) if n.endswith(".vtp"))[1])),
             names=(".vtp", "particles.pvd"))
    readback("scenario.toml replaced by garbage",
             lambda ctx, out: write(os.path.join(out, "scenario.toml"), b"\xff\xfe garbage ["),
             names=("scenario.toml",))
    readback("summary.json replaced by: fifo", replace_with("summary.json", "fifo"), names=("summary.json",))
    for kind in ("directory", "fifo", "devzero"):
        readback(f"the lock file replaced by: {kind}", replace_with(".pendular.lock", kind),
                 names=(".pendular.lock",))
    readback("stale temporary files of a killed writer",
             lambda ctx, out: [write(os.path.join(out, f".series.csv.tmp.{p}.1"), b"junk") for p in (1, 99999)] and None)
    readback(f"no damage: --restart extending {SHORT_STEPS} to {SHORT_STEPS + 200} steps",
             lambda ctx, out: None)
    readback("no damage: --restart with fewer steps than the checkpoint", lambda ctx, out: None,
             compare=False, steps=SHORT_STEPS // 2)
    # Sweep points damaged, then the same sweep again: the undamaged table.
    for desc, damage in sweep_damages():
        sweep_damage(desc, damage)


def flip_digit(name):
    def damage(ctx, out):
        path = os.path.join(out, name)
        data = bytearray(read(path))
        lines = data.split(b"\n")
        row = lines[len(lines) // 2]
        i = next(i for i, c in enumerate(row) if chr(c).isdigit() and chr(c) != "9")
        row[i] += 1
        lines[len(lines) // 2] = row
        write(path, b"\n".join(lines))
    return damage


def swap(out, a, b):
    pa, pb = os.path.join(out, a), os.path.join(out, b)
    da, db = read(pa), read(pb)
    write(pa, db)
    write(pb, da)


def other_checkpoint(ctx, out, setting):
    def make():
        o = os.path.join(ctx.mk("other"), "out")
        res = ctx.execute(short_bed(ctx, o, extra=["--set", setting]), os.path.dirname(o))
        return o if res.rc == 0 else None
    other = ctx.once("other:" + setting, make)
    if other:
        shutil.copy(os.path.join(other, "checkpoint.bin"), os.path.join(out, "checkpoint.bin"))
    return f"checkpoint of a run with {setting}"


def sweep_damages():
    def points(out):
        folder = os.path.join(out, "points")
        return folder, sorted(n for n in os.listdir(folder) if n.endswith(".csv"))

    def flip_point(k):
        def damage(ctx, out):
            folder, names = points(out)
            rng = ctx.rng(f"sweep-flip:{k}")
            chosen = rng.sample(names, min(len(names), 1 + k % 4))
            for name in chosen:
                path = os.path.join(folder, name)
                data = bytearray(read(path))
                data[rng.randrange(len(data))] ^= 1 << rng.randrange(8)
                write(path, bytes(data))
            return f"flipped a bit in {len(chosen)} point file(s)"
        return damage

    def each(kind, count=3):
        def damage(ctx, out):
            folder, names = points(out)
            rng = ctx.rng(f"sweep-{kind}")
            chosen = rng.sample(names, min(count, len(names)))
            for name in chosen:
                path = os.path.join(folder, name)
                data = read(path)
                os.remove(path)
                if make_special(path, kind):
                    pass
                elif kind == "truncated":
                    write(path, data[:len(data) // 2])
                elif kind == "no-checksum":
                    write(path, b"\n".join(l for l in data.split(b"\n") if not l.startswith(b"# xxh3")))
                elif kind == "big":
                    write(path, data + b"#" * 2_000_000)
                elif kind == "nan":
                    lines = data.decode().split("\n")
                    row = [i for i, l in enumerate(lines) if l and not l.startswith("#")][1]
                    cells = lines[row].split(",")
                    cells[7] = "nan"
                    lines[row] = ",".join(cells)
                    write(path, "\n".join(lines).encode())
            return f"{kind}: {len(chosen)} point file(s)"
        return damage

    def swap_contents(ctx, out):
        folder, names = points(out)
        a, b = ctx.rng("sweep-swap").sample(names, 2)
        swap(folder, a, b)
        return f"contents of {a} and {b} swapped (both checksums valid)"

    def copy_over(ctx, out):
        folder, names = points(out)
        a, b = ctx.rng("sweep-copy").sample(names, 2)
        shutil.copy(os.path.join(folder, a), os.path.join(folder, b))
        return f"{a} copied over {b}"

    def points_is_file(ctx, out):
        shutil.rmtree(os.path.join(out, "points"))
        write(os.path.join(out, "points"), b"not a folder")

    def points_fifo(ctx, out):
        shutil.rmtree(os.path.join(out, "points"))
        os.mkfifo(os.path.join(out, "points"))

    def table_fifo(ctx, out):
        os.remove(os.path.join(out, "sweep.csv"))
        os.mkfifo(os.path.join(out, "sweep.csv"))

    def table_dir(ctx, out):
        os.remove(os.path.join(out, "sweep.csv"))
        os.mkdir(os.path.join(out, "sweep.csv"))

    def stray(ctx, out):
        write(os.path.join(out, "points", "0123456789abcdef.csv"), b"case,model\nx,y\n# xxh3 0\n")
        os.mkfifo(os.path.join(out, "points", "fedcba9876543210.csv"))

    yield from ((f"sweep points: flipped bits #{k}", flip_point(k)) for k in range(8))
    for kind in ("fifo", "directory", "devzero", "empty", "truncated", "no-checksum", "big", "nan"):
        yield f"sweep points: {kind}", each(kind)
    yield "sweep points: two files' contents swapped", swap_contents
    yield "sweep points: one file copied over another", copy_over
    yield "sweep points folder is a file", points_is_file
    yield "sweep points folder is a FIFO", points_fifo
    yield "sweep.csv is a FIFO", table_fifo
    yield "sweep.csv is a directory", table_dir
    yield "sweep points: stray files and a FIFO beside them", stray


def sweep_damage(desc, damage):
    def fn(ctx):
        ref, _, rows = sweep_reference(ctx)
        d = ctx.mk("sweepdamage")
        out = os.path.join(d, "out")
        shutil.copytree(ref, out, symlinks=True)
        note = damage(ctx, out) or ""
        res = ctx.execute(SWEEP + [out], d)
        cls, why = classify(res, "any", ("points", "sweep.csv", "out"), check_sweep_csv(os.path.join(out, "sweep.csv")))
        if cls == "ok":
            got = sweep_rows(os.path.join(out, "sweep.csv"))
            if got != rows:
                cls, why = "silent wrong output", "the re-run sweep.csv differs from the undamaged sweep's: " + first_diff(rows, got)
        return cls, "; ".join(x for x in (note, why) if x), res.err
    CASES.append(Case("readback", desc, fn))


def first_diff(a, b):
    for x, y in zip(a, b):
        if x != y:
            return f"expected {x!r}, got {y!r}"
    return f"{len(a)} rows expected, {len(b)} found"


# ---------------------------------------------------------------------------------------------
# 5. outdir: output directories


def add_outdir():
    od = "outdir"
    simple(od, "output.directory is a file",
           lambda ctx, d: (write(os.path.join(d, "out"), b"x"), bed(ctx, os.path.join(d, "out")))[1],
           expect="refuse", names=("output.directory", "out"))
    simple(od, "output.directory below a file",
           lambda ctx, d: (write(os.path.join(d, "f"), b"x"), bed(ctx, os.path.join(d, "f", "out")))[1],
           expect="refuse", names=("output.directory", "f"))
    simple(od, "check with output.directory a file",
           lambda ctx, d: (write(os.path.join(d, "out"), b"x"),
                           ["check", bed_file(ctx), "--set", f'output.directory="{os.path.join(d, "out")}"'])[1],
           expect="refuse", names=("output.directory",))
    simple(od, "output.directory is a dangling symlink",
           lambda ctx, d: (os.symlink(os.path.join(d, "nowhere", "x"), os.path.join(d, "out")),
                           bed(ctx, os.path.join(d, "out")))[1], names=("output.directory", "out"),
           verify=v_run())
    simple(od, "output.directory is a symlink to a folder",
           lambda ctx, d: (os.mkdir(os.path.join(d, "real")), os.symlink(os.path.join(d, "real"), os.path.join(d, "out")),
                           bed(ctx, os.path.join(d, "out")))[-1], expect="ok", verify=v_run())
    simple(od, "output.directory is an empty string",
           lambda ctx, d: ["run", bed_file(ctx), "--quiet", "--set", "simulation.steps=40",
                           "--set", 'output.directory=""'], names=("output.directory",), verify=v_run("."))
    simple(od, "output.directory with a 300-character component",
           lambda ctx, d: bed(ctx, os.path.join(d, "o" * 300)), expect="refuse",
           names=("output.directory", "ooo"))
    simple(od, "output.directory with a newline (TOML escape), a tab and unicode",
           lambda ctx, d: ["run", bed_file(ctx), "--quiet", "--set", "simulation.steps=40", "--set",
                           'output.directory="' + d + '/a\\nb\\tc \u6c89 \U0001F9EA"'],
           expect="ok", verify=lambda ctx, d, res: v_run("a\nb\tc \u6c89 \U0001F9EA")(ctx, d, res) + (
               [] if res.rc or os.path.isfile(os.path.join(d, "a\nb\tc \u6c89 \U0001F9EA", "series.csv"))
               else ["exit 0 but no series.csv in the folder named"]))
    simple(od, "output.directory 40 levels deep",
           lambda ctx, d: bed(ctx, os.path.join(d, *["deep"] * 40)), verify=v_run(os.path.join(*["deep"] * 40)))
    simple(od, "sweep --out a file",
           lambda ctx, d: (write(os.path.join(d, "out"), b"x"), ["sweep", "--speeds", "0.2", "--models", "davis-og",
                                                                  "--no-plot", "--out", "out"])[1],
           expect="refuse", names=("out",))
    simple(od, "analyze --table below a file",
           lambda ctx, d: (write(os.path.join(d, "f"), b"x"), ["analyze", tracks(ctx), "--no-plot", "--table", "f/m.csv"])[1],
           expect="refuse", names=("f/m.csv", "f"))
    simple(od, "synth-tracks --out a file",
           lambda ctx, d: (write(os.path.join(d, "tr"), b"x"), ["synth-tracks", "--out", "tr"])[1],
           expect="refuse", names=("tr",))
    simple(od, "fit --plot below a file",
           lambda ctx, d: (write(os.path.join(d, "f"), b"x"),
                           ["fit", fit_data(ctx, d, GOOD_DATA), "--config", case_file(ctx), "--model", "davis-og",
                            "--grid", "5", "--plot", "f/fit.png"])[1],
           names=("f/fit", "f"))

    def unwritable(ctx):
        d = ctx.mk(od)
        out = os.path.join(d, "out")
        os.mkdir(out)
        os.chmod(out, 0o555)
        try:
            probe = os.path.join(out, "probe")
            try:
                write(probe, b"x")
                os.remove(probe)
                return "skipped", "permissions do not stop this user (root): an unwritable folder cannot be made", ""
            except OSError:
                pass
            res = ctx.execute(bed(ctx, out), d)
            return (*classify(res, "refuse", ("out",)), res.err)
        finally:
            os.chmod(out, 0o755)
    CASES.append(Case(od, "output directory chmod 555", unwritable))

    def finished(extra, expect, compare):
        def fn(ctx):
            d = ctx.mk(od)
            ref, _ = short_reference(ctx)
            out = os.path.join(d, "out")
            shutil.copytree(ref, out)
            res = ctx.execute(short_bed(ctx, out, extra=list(extra)), d)
            cls, why = classify(res, expect, ("out", "output"), check_run_dir(out))
            if cls == "ok" and compare:
                diff = differences(ref, out)
                if diff:
                    cls, why = "silent wrong output", "; ".join(diff)
            elif cls == "clear refusal":
                diff = differences(ref, out)
                if diff:
                    cls, why = "silent wrong output", "refused, but the run's files changed: " + "; ".join(diff)
            return cls, why, res.err
        return fn
    CASES.append(Case(od, "re-run into a finished run without --restart", finished([], "refuse", False)))
    CASES.append(Case(od, "re-run into a finished run with --overwrite", finished(["--overwrite"], "ok", True)))
    CASES.append(Case(od, "re-run into a finished run with --restart", finished(["--restart"], "ok", True)))

    def killed_rerun(ctx):
        d = ctx.mk(od)
        out = os.path.join(d, "out")
        proc = ctx.start(long_bed(ctx, out), d)
        wait_for(os.path.join(out, "checkpoint.bin"), 10)
        os.killpg(proc.pid, signal.SIGKILL)
        ctx.finish(proc)
        res = ctx.execute(long_bed(ctx, out), d)
        return (*classify(res, "refuse", ("out", "output")), res.err)
    CASES.append(Case(od, "re-run into a SIGKILLed run without --restart", killed_rerun))

    def restart_empty(ctx):
        d = ctx.mk(od)
        res = ctx.execute(bed(ctx, os.path.join(d, "out"), extra=["--restart"]), d)
        return (*classify(res, "refuse", ("checkpoint", "out")), res.err)
    CASES.append(Case(od, "--restart into a folder that does not exist", restart_empty))

    def concurrent(second, desc, compare=True):
        def fn(ctx):
            d = ctx.mk(od)
            out = os.path.join(d, "out")
            ref, _ = long_reference(ctx)
            first = ctx.start(long_bed(ctx, out), d)
            if not wait_for(os.path.join(out, "checkpoint.bin"), 10):
                kill_group(first)
                ctx.finish(first)
                return "skipped", "the first run wrote no checkpoint within 10 s", ""
            res = ctx.execute(second(ctx, out), d)
            alive = first.poll() is None
            first_res = ctx.finish(first, timeout=max(ctx.timeout, 60))
            cls, why = classify(res, "refuse" if alive else "any", (str(first.pid), "out"))
            if cls in ("clear refusal", "unclear refusal") and compare and first_res.rc == 0:
                diff = differences(ref, out)
                if diff:
                    cls, why = "silent wrong output", "the first run's outputs changed: " + "; ".join(diff)
            if first_res.rc != 0 and cls not in BAD:
                cls, why = "wrong refusal", f"the first run failed (exit {first_res.rc}): {first_res.err[:150]}"
            if not alive:
                why = (why + "; " if why else "") + "the first run had finished before the second started"
            return cls, why, res.err
        CASES.append(Case(od, desc, fn))
    concurrent(lambda ctx, out: long_bed(ctx, out), "two runs into one folder at once")
    concurrent(lambda ctx, out: long_bed(ctx, out, ["--overwrite"]), "a second run with --overwrite while the first runs")
    concurrent(lambda ctx, out: long_bed(ctx, out, ["--restart"]), "a second run with --restart while the first runs")
    concurrent(lambda ctx, out: ["sweep", "--speeds", "0.2", "--models", "davis-og", "--no-plot", "--out", out],
               "a sweep into a running run's folder")

    def two_sweeps(ctx):
        d = ctx.mk(od)
        out = os.path.join(d, "out")
        first = ctx.start(SWEEP + [out], d)
        wait_for(os.path.join(out, ".pendular.lock"), 5)
        res = ctx.execute(SWEEP + [out], d)
        alive = first.poll() is None
        first_res = ctx.finish(first, timeout=max(ctx.timeout, 60))
        cls, why = classify(res, "refuse" if alive else "any", (str(first.pid), "out"))
        if first_res.rc == 0 and cls not in BAD:
            _, _, rows = sweep_reference(ctx)
            if sweep_rows(os.path.join(out, "sweep.csv")) != rows:
                cls, why = "silent wrong output", "the first sweep's table differs from the reference"
        return cls, why, res.err
    CASES.append(Case(od, "two sweeps into one folder at once", two_sweeps))


def wait_for(path, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if os.path.exists(path):
            return True
        time.sleep(0.01)
    return False


# ---------------------------------------------------------------------------------------------
# 6. signals

EXPECTED_EXIT = {signal.SIGTERM: 143, signal.SIGINT: 130}


def interrupted_ok(sig, rc):
    """The exit statuses acceptable after `sig` (0: it had finished already)."""
    return rc in (0, -sig, EXPECTED_EXIT.get(sig, -sig))


def add_signals():
    plan = [(signal.SIGTERM, 6), (signal.SIGINT, 6), (signal.SIGKILL, 5), (signal.SIGHUP, 1)]
    for sig, count in plan:
        for k in range(count):
            CASES.append(Case("signals", f"run: {sig.name} #{k} at a random moment, then --restart",
                              run_signal(sig, k)))
    CASES.append(Case("signals", "run: SIGTERM twice 5 ms apart, then --restart", run_signal(signal.SIGTERM, 99, twice=True)))
    CASES.append(Case("signals", "run: SIGTERM, --restart SIGTERMed too, --restart again",
                      run_signal(signal.SIGTERM, 98, again=True)))
    CASES.append(Case("signals", "run: SIGKILL, --restart SIGKILLed too, --restart again",
                      run_signal(signal.SIGKILL, 97, again=True)))
    for sig, count in ((signal.SIGTERM, 3), (signal.SIGINT, 3), (signal.SIGKILL, 3)):
        for k in range(count):
            CASES.append(Case("signals", f"sweep: {sig.name} #{k} at a random moment, then the same sweep",
                              sweep_signal(sig, k)))


def interrupt(ctx, argv, cwd, sig, when, twice=False):
    proc = ctx.start(argv, cwd)
    time.sleep(when)
    try:
        os.killpg(proc.pid, sig) if sig == signal.SIGKILL else proc.send_signal(sig)
        if twice:
            time.sleep(0.005)
            proc.send_signal(sig)
    except ProcessLookupError:
        pass
    return ctx.finish(proc, timeout=max(ctx.timeout, 30))


def run_signal(sig, k, twice=False, again=False):
    def fn(ctx):
        ref, wall = long_reference(ctx)
        rng = ctx.rng(f"run-signal:{sig}:{k}")
        d = ctx.mk("signals")
        out = os.path.join(d, "out")
        when = rng.uniform(0.02, max(0.1, (0.4 if again else 0.9) * wall))
        res = interrupt(ctx, long_bed(ctx, out), d, sig, when, twice)
        note = f"{sig.name} after {when:.2f} s: exit {res.rc}"
        if res.timed_out or (res.rc < 0 and -res.rc != sig) or INTERNAL.search(res.err):
            return (*classify(res, own=(sig,)), res.err)
        if not interrupted_ok(sig, res.rc):
            return "wrong refusal", note + f", expected {EXPECTED_EXIT.get(sig, -sig)}", res.err
        problems = check_run_dir(out)
        if problems:
            return "silent wrong output", note + ": " + "; ".join(problems), res.err
        for round_ in range(2 if again else 1):
            restart = os.path.exists(os.path.join(out, "checkpoint.bin"))
            argv = long_bed(ctx, out, ["--restart"] if restart else ["--overwrite"])
            if again and round_ == 0:
                when2 = rng.uniform(0.02, max(0.1, 0.4 * wall))
                res = interrupt(ctx, argv, d, sig, when2)
                note += f"; the continuation {sig.name}ed after {when2:.2f} s: exit {res.rc}"
                if res.timed_out or (res.rc < 0 and -res.rc != sig) or INTERNAL.search(res.err):
                    return (*classify(res, own=(sig,)), res.err)
                if not interrupted_ok(sig, res.rc):
                    return "wrong refusal", note, res.err
                continue
            res = ctx.execute(argv, d, timeout=max(ctx.timeout, 60))
            note += f"; {'--restart' if restart else '--overwrite'}: exit {res.rc}"
        cls, why = classify(res, "ok", (), check_run_dir(out))
        if cls != "ok":
            return cls, note + "; " + why, res.err
        diff = differences(ref, out)
        if diff:
            return "silent wrong output", note + "; " + "; ".join(diff), res.err
        return "ok", note, res.err
    return fn


def sweep_signal(sig, k):
    def fn(ctx):
        ref, wall, rows = sweep_reference(ctx)
        rng = ctx.rng(f"sweep-signal:{sig}:{k}")
        d = ctx.mk("signals")
        out = os.path.join(d, "out")
        when = rng.uniform(0.05, max(0.1, 0.9 * wall))
        res = interrupt(ctx, SWEEP + [out], d, sig, when)
        note = f"{sig.name} after {when:.2f} s: exit {res.rc}"
        if res.timed_out or (res.rc < 0 and -res.rc != sig) or INTERNAL.search(res.err):
            return (*classify(res, own=(sig,)), res.err)
        if not interrupted_ok(sig, res.rc):
            return "wrong refusal", note + f", expected {EXPECTED_EXIT.get(sig, -sig)}", res.err
        table = os.path.join(out, "sweep.csv")
        if res.rc in (130, 143):
            if not os.path.isfile(table):
                return "silent wrong output", note + "; no sweep.csv after the interruption", res.err
            partial = sweep_rows(table)
            stray = [r for r in partial if r not in rows]
            if stray:
                return "silent wrong output", note + f"; the partial table holds a row not in the full one: {stray[0]!r}", res.err
            note += f", {len(partial) - 1} of {len(rows) - 1} rows"
        problems = check_sweep_csv(table)
        if problems:
            return "silent wrong output", note + "; " + "; ".join(problems), res.err
        res = ctx.execute(SWEEP + [out], d, timeout=max(ctx.timeout, 60))
        cls, why = classify(res, "ok", (), check_sweep_csv(table))
        if cls != "ok":
            return cls, note + "; the re-run: " + why, res.err
        got = sweep_rows(table)
        if got != rows:
            return "silent wrong output", note + "; the resumed table differs: " + first_diff(rows, got), res.err
        return "ok", note, res.err
    return fn


# ---------------------------------------------------------------------------------------------
# Main


def build_cases():
    add_config_values()
    add_config_files()
    add_physical()
    add_cli()
    add_readback()
    add_outdir()
    add_signals()


def main():
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("pendular", nargs="?", help="the program (default build/release/apps/pendular)")
    parser.add_argument("source", nargs="?", default=here, help="the repository root")
    parser.add_argument("--quick", action="store_true", help="every fourth input of each category")
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED)
    parser.add_argument("--timeout", type=float, default=20.0, help="seconds per run (a hang beyond)")
    parser.add_argument("--category", action="append", choices=CATEGORIES,
                        help="run only this category (repeatable)")
    parser.add_argument("--verbose", action="store_true", help="one line per input, whatever its class")
    opts = parser.parse_args()
    source = os.path.abspath(opts.source)
    pendular = os.path.abspath(opts.pendular or os.path.join(source, "build", "release", "apps", "pendular"))
    if not os.access(pendular, os.X_OK):
        sys.exit(f"red-team: {pendular} is not an executable program")
    if not os.path.isfile(os.path.join(source, "examples", "scenarios", "settling-bed.toml")):
        sys.exit(f"red-team: {source} is not the pendular repository (no examples/scenarios/settling-bed.toml)")

    build_cases()
    selected, seen = [], {}
    for c in CASES:
        index = seen.get(c.category, 0)
        seen[c.category] = index + 1
        if (not opts.quick or index % 4 == 0) and (not opts.category or c.category in opts.category):
            selected.append(c)

    work = tempfile.mkdtemp(prefix="pendular-redteam-")
    ctx = Ctx(pendular, source, work, opts.seed, opts.quick, opts.timeout)
    counts = {cat: {cls: 0 for cls in CLASSES} for cat in CATEGORIES}
    findings, warnings, skipped = [], [], []
    start = time.monotonic()
    print(f"red-team: {len(selected)} inputs{' (--quick)' if opts.quick else ''}, seed {opts.seed}, "
          f"timeout {opts.timeout:g} s, program {pendular}", flush=True)
    try:
        for i, c in enumerate(selected, 1):
            try:
                cls, why, err = c.fn(ctx)
            except Exception:  # a bug of this script: reported, never hidden
                cls, why, err = "script error", traceback.format_exc(limit=4), ""
            finally:
                ctx.cleanup()
            counts[c.category][cls] += 1
            line = (c.category, c.desc, cls, why, err)
            if opts.verbose:
                print(f"  {c.category:9s} {clip(c.desc, 70)!s} -> {cls}: {clip(why, 200)} | {clip(err, 160)}",
                      flush=True)
            if cls in BAD:
                findings.append(line)
                print(f"  {c.category:9s} {clip(c.desc, 70)!s} -> {cls.upper()}: {why[:300]}", flush=True)
            elif cls == "unclear refusal":
                warnings.append(line)
            elif cls == "skipped":
                skipped.append(line)
            if i % 50 == 0:
                print(f"  ... {i}/{len(selected)} inputs in {time.monotonic() - start:.0f} s", flush=True)
    finally:
        ctx.cleanup()
        shutil.rmtree(work, ignore_errors=True)
    elapsed = time.monotonic() - start

    print()
    if findings:
        print(f"Inputs in a bad class ({len(findings)}):")
        for cat, desc, cls, why, err in findings:
            print(f"  [{cat}] {clip(desc, 200)} | {cls} | {why[:300]} | stderr: {clip(err, 200)!r}")
        print()
    if warnings:
        print(f"Refusals without 'error:' or without naming the file, key or flag ({len(warnings)}):")
        for cat, desc, cls, why, err in warnings:
            print(f"  [{cat}] {clip(desc, 200)} | {why} | stderr: {clip(err, 200)!r}")
        print()
    for cat, desc, cls, why, err in skipped:
        print(f"  skipped [{cat}] {desc}: {why}")
    print_table(counts)
    bad = sum(counts[c][k] for c in CATEGORIES for k in BAD)
    print(f"\nred-team: {len(selected)} inputs in {elapsed:.0f} s, {bad} in a bad class "
          f"(seed {opts.seed}{', --quick' if opts.quick else ''})")
    return 1 if bad else 0


def clip(text, n):
    text = text.replace("\n", "\\n")
    return text if len(text) <= n else text[:n] + "..."


def print_table(counts):
    width = max(len(c) for c in CLASSES) + 2
    head = "class".ljust(width) + "".join(c.rjust(10) for c in CATEGORIES) + "total".rjust(8)
    print(head)
    print("-" * len(head))
    for cls in CLASSES:
        row = [counts[c][cls] for c in CATEGORIES]
        if not any(row) and cls not in ("crash", "hang", "internal error", "silent wrong output"):
            continue
        mark = " *" if cls in BAD and any(row) else ""
        print(cls.ljust(width) + "".join(str(n).rjust(10) for n in row) + str(sum(row)).rjust(8) + mark)
    totals = [sum(counts[c].values()) for c in CATEGORIES]
    print("-" * len(head))
    print("inputs".ljust(width) + "".join(str(n).rjust(10) for n in totals) + str(sum(totals)).rjust(8))


if __name__ == "__main__":
    sys.exit(main())
