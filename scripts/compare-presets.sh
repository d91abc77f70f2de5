#!/usr/bin/env bash
# Compares the presets' results of two pendular builds, byte for byte: every row of the default
# sweep, and the series and checkpoint of a 1200-sphere wet bed (wet floor) for every preset. The
# checkpoints are compared as files where both builds write the same format, and otherwise
# through NEW: restarted from OLD's checkpoint and from its own for 10 % longer, both runs must
# write the same checkpoint and series (so OLD's checkpoint loads and holds the same state).
# Usage: scripts/compare-presets.sh OLD_PENDULAR NEW_PENDULAR [WORK_DIR]
set -euo pipefail
old=$1
new=$2
root=$(cd "$(dirname "$0")/.." && pwd)
work=${3:-$(mktemp -d)}
mkdir -p "$work"
cd "$work"
status=0
for b in old new; do
  bin=$old
  [[ $b == new ]] && bin=$new
  "$bin" sweep --out "sweep-$b" --no-plot > /dev/null
done
if diff <(grep -v '^#' sweep-old/sweep.csv) <(grep -v '^#' sweep-new/sweep.csv) > /dev/null; then
  echo "sweep: $(grep -vc '^#' sweep-new/sweep.csv) lines identical"
else
  echo "sweep: DIFFERENT"
  status=1
fi
for model in dry easo washino davis-og davis-pgt; do
  duration=0.02
  step=4e-6
  force=()
  # The wet presets' tangential lubrication needs a finer step on this bed (the sliding time
  # scale); the Davis presets' lubrication a far finer one still: a short run checks bits.
  [[ $model == easo || $model == washino ]] && step=1e-6
  [[ $model == davis-* ]] && duration=0.004 && force=(--force)
  sed -e "s/name = \"dry\"/name = \"$model\"/" \
    -e "s/^time_step = 4e-6 /time_step = $step /" \
    -e 's/^count = 1200/count = 1200\nliquid_content = 0.01/' \
    -e "s/duration = 0.15 /duration = $duration /" \
    -e 's/checkpoint_interval = 0.05/checkpoint_interval = 0.002/' \
    -e 's/normal = \[0.0, 0.0, 1.0\]/normal = [0.0, 0.0, 1.0]\nfilm_thickness = 1e-5/' \
    "$root/examples/scenarios/settling-bed.toml" > "bed-$model.toml"
  for b in old new; do
    bin=$old
    [[ $b == new ]] && bin=$new
    "$bin" run "bed-$model.toml" --quiet "${force[@]}" --set "output.directory=$b-$model" > /dev/null
  done
  if ! cmp -s "old-$model/series.csv" "new-$model/series.csv"; then
    echo "$model: series DIFFERENT"
    status=1
    continue
  fi
  if cmp -s "old-$model/checkpoint.bin" "new-$model/checkpoint.bin"; then
    echo "$model: checkpoint $(md5sum < "new-$model/checkpoint.bin" | cut -c1-8) and series identical"
    continue
  fi
  longer=$(awk -v d="$duration" 'BEGIN { print 1.1 * d }')
  for b in old new; do
    cp -r "$b-$model" "again-$b-$model"
    "$new" run "bed-$model.toml" --quiet --restart "${force[@]}" \
      --set "simulation.duration=$longer" --set "output.directory=again-$b-$model" > /dev/null
  done
  if cmp -s "again-old-$model/checkpoint.bin" "again-new-$model/checkpoint.bin" &&
    cmp -s "again-old-$model/series.csv" "again-new-$model/series.csv"; then
    echo "$model: series identical; checkpoint formats differ, NEW restarted from either writes" \
      "checkpoint $(md5sum < "again-new-$model/checkpoint.bin" | cut -c1-8) and the same series"
  else
    echo "$model: restarts DIFFERENT"
    status=1
  fi
done
exit $status
