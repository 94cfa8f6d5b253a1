#!/usr/bin/env bash
# Runs the fast protocol at N = 4096 (examples/sweep_fast_protocol_N4096.toml: faces at a
# constant 1 m/s at 0.2 t_c, the stretch at 0.3 t_c) on the Fig. 5 sweep's seeds and compares
# it, seed by seed, with that sweep's phi_init = 0.1 runs (results/fig5_N4096, the paper's
# protocol at speed 1.0) and with the floor check's two (results/floor_check_N4096).
#   Usage: scripts/fast_protocol_check_N4096.sh [SEEDS="1 2 3 4 5"] [JOBS=2]
# About 0.9M steps per seed at N = 4096 (12-15 min on one core of this VM). The sweep keeps
# its finished runs, so the script resumes where it was stopped. Results copied to
# results/fast_protocol_N4096/ (summary, stress.csv, compress.tsv, thermo.tsv, config).
set -euo pipefail
cd "$(dirname "$0")/.."
SEEDS=${1:-"1 2 3 4 5"}; JOBS=${2:-2}
OUT=out/fast_protocol_N4096; KEEP=results/fast_protocol_N4096
[ -x build/dustagg ] || scripts/setup.sh build
mkdir -p "$OUT" "$KEEP"
list=$(echo $SEEDS | tr ' ' ,)
sed -e "s|^seeds = .*|seeds = [$list]|" \
    -e "s|^base = .*|base = \"$PWD/examples/tensile_fiducial.toml\"|" \
    examples/sweep_fast_protocol_N4096.toml > "$OUT.toml"
build/dustagg sweep "$OUT.toml" -o "$OUT" -j "$JOBS" > "$OUT.log" 2>&1
for run in "$OUT"/runs/p0_s*; do
  dest="$KEEP/$(basename "$run")"; mkdir -p "$dest"
  cp "$run"/{summary.json,stress.csv,compress.tsv,thermo.tsv,config.toml} "$dest/"
done
cp "$OUT/table.csv" "$KEEP/"
# P_max per seed against the paper's protocol; the floor check has seeds 1 and 2 only, so it
# is compared on its own.
/usr/bin/python3 python/compare_protocols.py --seeds $SEEDS \
  "fig5=results/fig5_N4096/runs/p1_s{seed}" "fast=$KEEP/p0_s{seed}"
/usr/bin/python3 python/compare_protocols.py --seeds 1 2 \
  "fig5=results/fig5_N4096/runs/p1_s{seed}" "floor=results/floor_check_N4096/runs/p0_s{seed}" "fast=$KEEP/p0_s{seed}"
