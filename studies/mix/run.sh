#!/usr/bin/env bash
# Runs the mix study (resumable; keeps finished runs in studies/mix/<sweep>/), then its analysis.
#   bash studies/mix/run.sh [JOBS]
set -euo pipefail
cd "$(dirname "$0")/../.."
for s in ends mix; do
  bash studies/lib/run_sweep.sh studies/mix/sweep_$s.toml studies/mix/$s "${1:-1}"
done
/usr/bin/python3 studies/mix/analyze.py --png studies/mix/mix.png
