#!/usr/bin/env bash
# Runs the parameter study (resumable; keeps finished runs in studies/parameters/<sweep>/),
# then its analysis.
#   bash studies/parameters/run.sh [JOBS]
set -euo pipefail
cd "$(dirname "$0")/../.."
for p in kn kn_strong xi gamma r0 n n_large gamma_phi r0_phi xi_phi; do
  # A sweep with failed runs says so and the next goes on.
  bash studies/lib/run_sweep.sh studies/parameters/sweep_$p.toml studies/parameters/$p "${1:-1}" || echo "parameters: sweep_$p had failed runs"
done
/usr/bin/python3 studies/parameters/analyze.py --png studies/parameters/parameters.png
