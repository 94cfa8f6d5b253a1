#!/usr/bin/env bash
# Runs the static-stretch study (resumable; keeps finished runs in studies/static_stretch/).
#   bash studies/static_stretch/run.sh [JOBS]
set -euo pipefail
cd "$(dirname "$0")/../.."
for m in ice_r0.1 ice_r0.3 silicate ice_r0.1_low_phi ice_r0.1_paper_v_b; do
  bash studies/lib/run_sweep.sh studies/static_stretch/sweep_$m.toml studies/static_stretch/$m "${1:-1}"
done
/usr/bin/python3 studies/static_stretch/analyze.py --png studies/static_stretch/convergence.png
