#!/bin/sh
# Critical Stokes numbers (agglomerate/rebound boundary) for the paper's SS cases.
# Writes results/critical_stokes.txt; about 2-3 minutes on 2 cores.
set -e
cd "$(dirname "$0")"
mkdir -p results
out=results/critical_stokes.txt
: > $out
for m in easo washino; do
  for cap in on off; do
    python3 critical_stokes.py --model $m --viscosity 3  --film 0.20e-3 --capillary $cap --lo 0.2 --hi 1.5 | tee -a $out
    python3 critical_stokes.py --model $m --viscosity 10 --film 0.28e-3 --capillary $cap --lo 0.2 --hi 1.5 | tee -a $out
  done
done
