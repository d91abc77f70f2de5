#!/bin/sh
# Reproduces every table in README.md ("Measured results") into ./results/.
# Two LIGGGHTS processes at a time; about 1.5 minutes on 2 cores.
set -e
cd "$(dirname "$0")"
R=results
mkdir -p $R
PY=python3
ST=0.2,0.5,0.8,1,1.5,2,2.7,3.1,5,12

# a. dry Hertz restitution (dt = 1e-7, and dt = 1e-8 to separate the time-step error)
for e in 0.5 0.9 0.95; do
  $PY run_liggghts.py --model dry --restitution $e --speeds 0.05,0.18,2 --out $R/dry_e$e.csv
  $PY run_liggghts.py --model dry --restitution $e --speeds 0.05,0.18,2 --dt 1e-8 --chunk 10000 \
      --out $R/dry_e${e}_dt1e-8.csv
done

# b. the paper's stainless-steel cases, easo and washino
for m in easo washino; do
  # capillary on (surfaceTension 0.021), S_min 1.01, S_max 1.1 (LIGGGHTS' recommended values)
  $PY run_liggghts.py --model $m --viscosity 3  --film 0.20e-3 --stokes $ST --out $R/${m}_mu3_cap_on.csv
  $PY run_liggghts.py --model $m --viscosity 10 --film 0.28e-3 --stokes $ST --out $R/${m}_mu10_cap_on.csv
  # capillary off (surfaceTension 0), S_min 1.01
  $PY run_liggghts.py --model $m --viscosity 3  --film 0.20e-3 --stokes $ST --capillary off \
      --min-separation-ratio 1.01 --out $R/${m}_mu3_cap_off.csv
  $PY run_liggghts.py --model $m --viscosity 10 --film 0.28e-3 --stokes $ST --capillary off \
      --min-separation-ratio 1.01 --out $R/${m}_mu10_cap_off.csv
done

# extras: true lubrication floor (S_min = 1e-3) and a time-step check (dt = 1e-8)
for m in easo washino; do
  $PY run_liggghts.py --model $m --viscosity 3 --film 0.20e-3 --stokes $ST --min-separation-ratio 0.001 \
      --out $R/${m}_mu3_cap_on_smin1e-3.csv
  $PY run_liggghts.py --model $m --viscosity 3 --film 0.20e-3 --stokes 1,2.7,12 --dt 1e-8 --chunk 10000 \
      --out $R/${m}_mu3_cap_on_dt1e-8.csv
done
