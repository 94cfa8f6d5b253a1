#!/usr/bin/env bash
# Runs the universality study's three single-input silicate variants (resumable; keeps
# finished runs in studies/universality/<variant>/), then its analysis.
#   bash studies/universality/run.sh [JOBS]
set -euo pipefail
cd "$(dirname "$0")/../.."
for v in xi_crit elastic density; do
  bash studies/lib/run_sweep.sh studies/universality/sweep_$v.toml studies/universality/$v "${1:-1}"
done
/usr/bin/python3 studies/universality/analyze.py --png studies/universality/universality.png
