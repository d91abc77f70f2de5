#!/usr/bin/env bash
# Instructions per 250 steps of a settled, wet 1200-sphere bed for the dry, easo and washino
# presets, for two pendular builds (callgrind: deterministic whatever else loads the machine,
# so a change of a few per cent is visible in one run). The bed is settle-bed.toml with 1 %
# liquid on every sphere and a wet floor, as scripts/compare-presets.sh writes it, settled for
# 0.1 s with OLD; each build then restarts it for 0.101 s and 0.102 s on one thread with the AVX2
# kernels, and the difference of the two counts is the cost of 250 steps without start-up.
# Usage: bench/compare-instructions.sh OLD_PENDULAR NEW_PENDULAR [WORK_DIR] [MODELS...]
set -euo pipefail
old=$1
new=$2
root=$(cd "$(dirname "$0")/.." && pwd)
work=${3:-$(mktemp -d)}
shift $(($# < 3 ? $# : 3))
models=("$@")
[[ ${#models[@]} -eq 0 ]] && models=(dry easo washino)
command -v valgrind > /dev/null || { echo "compare-instructions: needs valgrind (apt-get install valgrind)" >&2; exit 2; }
mkdir -p "$work"
cd "$work"

# Instructions of `pendular run` restarted from settled-$model to simulation time $2.
count() {
  local bin=$1 model=$2 until=$3 dir
  dir=$(mktemp -d "$work/run-XXXX")
  cp -r "settled-$model/." "$dir"
  PENDULAR_SIMD=avx2 valgrind --tool=callgrind --callgrind-out-file=/dev/null \
    "$bin" run "bed-$model.toml" --quiet --restart --set "simulation.duration=$until" \
    --set simulation.threads=1 --set "output.directory=$dir" 2>&1 |
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
  rm -rf "$dir"
}

printf '%-8s %14s %14s %9s\n' model old new change
for model in "${models[@]}"; do
  sed -e "s/name = \"dry\"/name = \"$model\"/" \
    -e 's/^count = 1200/count = 1200\nliquid_content = 0.01/' \
    -e 's/normal = \[0.0, 0.0, 1.0\]/normal = [0.0, 0.0, 1.0]\nfilm_thickness = 1e-5/' \
    "$root/examples/scenarios/settling-bed.toml" > "bed-$model.toml"
  [[ -d settled-$model ]] || "$old" run "bed-$model.toml" --quiet \
    --set simulation.duration=0.1 --set "output.directory=settled-$model" > /dev/null
  declare -A steps=()
  for b in old new; do
    bin=$old
    [[ $b == new ]] && bin=$new
    short=$(count "$bin" "$model" 0.101)
    long=$(count "$bin" "$model" 0.102)
    steps[$b]=$((long - short))
  done
  awk -v m="$model" -v o="${steps[old]}" -v n="${steps[new]}" \
    'BEGIN { printf "%-8s %14d %14d %+8.2f%%\n", m, o, n, 100 * (n - o) / o }'
done
