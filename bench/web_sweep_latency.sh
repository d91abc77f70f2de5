#!/usr/bin/env bash
# The browser explorer's sweep latency (docs/web.md): the page in headless Chromium recomputes
# the paper's 4 models × 40 Stokes numbers ten times (P_GT moved from the keyboard), and the
# median time from the change to the last worker's answer is printed, beside the program's own
# time for the same 160 collisions on as many threads (from one run, the same machine).
# Usage: bench/web_sweep_latency.sh [BUILD_DIR]   (default build/release; the site is built first)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
cmake --workflow --preset wasm > /dev/null
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
node web/tests/browser.mjs --site build/wasm/site --out "$out" --latency-only
workers=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['workers'])" "$out/latency.json")
"$build/apps/pendular" sweep examples/stokes-cradle-ss-3000cp.toml --threads "$workers" --no-plot \
  --fresh --out "$out/native" | head -1
