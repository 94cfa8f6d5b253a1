#!/usr/bin/env bash
# Fig. 11's silicate runs (about 1.5 h of one core; resumable: finished runs are kept in
# studies/fig11_12_laboratory/silicate/), then the analysis.
#   bash studies/fig11_12_laboratory/run.sh [JOBS]
set -euo pipefail
cd "$(dirname "$0")/../.."
bash studies/lib/run_sweep.sh studies/fig11_12_laboratory/sweep_silicate.toml studies/fig11_12_laboratory/silicate "${1:-1}"
/usr/bin/python3 studies/fig11_12_laboratory/analyze.py --png studies/fig11_12_laboratory/fig11_12.png
