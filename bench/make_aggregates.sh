#!/usr/bin/env bash
# The benchmark aggregates, made by dustagg itself: ice BCCAs of 4096 and 16384 monomers
# compressed to phi = 0.1 (bench/aggregate.toml), in bench/data/ as the compressed state, as
# extended XYZ (aggN.xyz: what bench/dustagg_bench and the dustagg runs of
# bench/compare_lammps.sh read) and as a LAMMPS data file (aggN.data). A few minutes on one
# core; made once.
#   Usage: bench/make_aggregates.sh [N ...]     (default: 4096 16384)
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/dustagg ] || bash scripts/setup.sh build
mkdir -p bench/data
for n in "${@:-4096 16384}"; do
  for n1 in $n; do
    [ -f bench/data/agg$n1.xyz ] && [ -f bench/data/agg$n1.data ] && continue
    sed "s/^n = 4096/n = $n1/" bench/aggregate.toml > bench/data/aggregate$n1.toml
    build/dustagg run bench/data/aggregate$n1.toml -o bench/data/agg$n1 --overwrite > bench/data/agg$n1.log
    build/dustagg convert bench/data/agg$n1/compressed.state -o bench/data/agg$n1.xyz --overwrite
    build/dustagg convert bench/data/agg$n1/compressed.state -o bench/data/agg$n1.data --overwrite
  done
done
ls -la bench/data/*.xyz bench/data/agg*.data
