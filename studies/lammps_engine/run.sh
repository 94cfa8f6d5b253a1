#!/usr/bin/env bash
# Runs the LAMMPS-engine study: per seed, one compression by dustagg, then the same stretch by
# dustagg and by LAMMPS (dustagg-lammps on RANKS MPI ranks), then the analysis. Resumable: a
# seed whose results are kept in studies/lammps_engine/runs/ is skipped.
#   bash studies/lammps_engine/run.sh [RANKS=2]        (SEEDS="1 2 3" to choose seeds)
set -euo pipefail
cd "$(dirname "$0")/../.."
S=studies/lammps_engine; W=out/lammps_engine; RANKS=${1:-2}
[ -x build/dustagg-lammps ] || bash scripts/setup.sh build
[ -x build/dustagg-lammps ] || { echo "lammps_engine: build/dustagg-lammps is not built (liblammps-dev)"; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
for seed in ${SEEDS:-1 2 3 4 5}; do
  keep=$S/runs/s$seed
  [ -f $keep/lammps_stress.txt.gz ] && [ -f $keep/dustagg_summary.json ] && continue
  d=$W/s$seed; mkdir -p $d
  sed "s/^seed = .*/seed = $seed/" $S/compress.toml > $d/compress.toml
  [ -f $d/compress/summary.json ] || build/dustagg run $d/compress.toml -o $d/compress --overwrite > $d/compress.log
  build/dustagg convert $d/compress/compressed.state -o $d/compressed.xyz --overwrite > /dev/null
  build/dustagg convert $d/compress/compressed.state -o $d/compressed.data --overwrite > /dev/null
  cp $S/stretch.toml $d/stretch.toml
  build/dustagg run $d/stretch.toml -o $d/dustagg --overwrite > $d/dustagg.log
  start=$(date +%s.%N)
  ( cd $d && mpirun --oversubscribe -np "$RANKS" "$OLDPWD/build/dustagg-lammps" -in "$OLDPWD/examples/lammps/in.stretch" \
      -var data compressed.data -log lammps.log -screen none )
  end=$(date +%s.%N)
  mkdir -p $keep
  cp $d/dustagg/summary.json $keep/dustagg_summary.json
  cut -d, -f1,4,5 $d/dustagg/stress.csv | gzip -9 > $keep/dustagg_stress.csv.gz   # step, phi, P_x
  gzip -9 -c $d/stress.txt > $keep/lammps_stress.txt.gz
  grep -E "^Loop time|Nlocal|stretch:" $d/lammps.log > $keep/lammps_log_excerpt.txt || true
  awk -v a="$start" -v b="$end" -v r="$RANKS" 'BEGIN { printf "ranks %s wall_s %.1f\n", r, b - a }' >> $keep/lammps_log_excerpt.txt
  echo "lammps_engine: seed $seed kept in $keep"
done
/usr/bin/python3 $S/analyze.py
