#!/usr/bin/env bash
# Runs the which-radius study (resumable; keeps finished runs in studies/which_radius/<sweep>/),
# then its radii table and its analysis.
#   bash studies/which_radius/run.sh [JOBS]
set -euo pipefail
cd "$(dirname "$0")/../.."
for s in monodisperse lognormal speed_monodisperse speed_sd0.2 speed_sd0.47 stretch_speed monodisperse_n4096 lognormal_n4096; do
  bash studies/lib/run_sweep.sh studies/which_radius/sweep_$s.toml studies/which_radius/$s "${1:-1}"
done
/usr/bin/python3 studies/which_radius/measure_radii.py
/usr/bin/python3 studies/which_radius/analyze.py --png studies/which_radius/which_radius.png
