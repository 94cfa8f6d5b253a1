#!/usr/bin/env bash
# More seeds for the fast protocol's check at N = 4096 (scripts/fast_protocol_check_N4096.sh
# compared seeds 1-5 with the Fig. 5 sweep's phi_init = 0.1 runs). Seeds beyond 5 have no
# Fig. 5 run, so this runs their reference too: the Fig. 5 sweep's protocol
# (examples/sweep_phi_N4096.toml: speed 1.0, no floor, no cap, 0.1 t_c throughout) with its
# grid cut to phi_init = 0.1 (the compression stops there and settles, as the Fig. 5
# compression's settled snapshot at 0.1 did on its way to 0.5), and the fast protocol
# (examples/sweep_fast_protocol_N4096.toml) on the same seeds. Both sweeps keep their finished
# runs, so the script resumes where it was stopped. Results copied to
# results/fast_protocol_N4096/ (ref_s<seed>: the reference, with its compression's files in
# ref_s<seed>/compression; p0_s<seed>: the fast protocol);
# the comparison of every seed kept so far ends the script.
#   Usage: scripts/fast_protocol_more_seeds_N4096.sh [SEEDS="6 7"] [JOBS=2]
# A reference run is about 4M steps at N = 4096 (1.7-2.0M of compression for seeds 6 and 7),
# the fast one 0.9M: seeds 6 and 7 took 22 min on two cores on a fast day of this VM.
set -euo pipefail
cd "$(dirname "$0")/.."
SEEDS=${1:-"6 7"}; JOBS=${2:-2}
OUT=out/fast_protocol_more_N4096; KEEP=results/fast_protocol_N4096
[ -x build/dustagg ] || scripts/setup.sh build
mkdir -p "$OUT" "$KEEP"
list=$(echo $SEEDS | tr ' ' ,)
sed -e "s|^seeds = .*|seeds = [$list]|" \
    -e "s|^base = .*|base = \"$PWD/examples/tensile_fiducial.toml\"|" \
    -e "s|^\"compress.target_filling_factor\" = .*|\"compress.target_filling_factor\" = [0.1]|" \
    examples/sweep_phi_N4096.toml > "$OUT/ref.toml"
sed -e "s|^seeds = .*|seeds = [$list]|" \
    -e "s|^base = .*|base = \"$PWD/examples/tensile_fiducial.toml\"|" \
    examples/sweep_fast_protocol_N4096.toml > "$OUT/fast.toml"
# The references first (six times the steps of the fast runs), then the fast runs.
build/dustagg sweep "$OUT/ref.toml" -o "$OUT/ref" -j "$JOBS" > "$OUT/ref.log" 2>&1
build/dustagg sweep "$OUT/fast.toml" -o "$OUT/fast" -j "$JOBS" > "$OUT/fast.log" 2>&1
for seed in $SEEDS; do
  for pair in "ref/runs/p0_s$seed ref_s$seed" "fast/runs/p0_s$seed p0_s$seed"; do
    set -- $pair
    mkdir -p "$KEEP/$2"
    cp "$OUT/$1"/{summary.json,stress.csv,thermo.tsv,config.toml} "$KEEP/$2/"
    [ -f "$OUT/$1/compress.tsv" ] && cp "$OUT/$1/compress.tsv" "$KEEP/$2/"
  done
  # The reference's compression is shared (a folder of its own): its table and summary too.
  mkdir -p "$KEEP/ref_s$seed/compression"
  cp "$OUT"/ref/compressions/c*_s"$seed"/{compress.tsv,summary.json,config.toml} "$KEEP/ref_s$seed/compression/"
done
kept=$(ls -d "$KEEP"/p0_s* | sed 's|.*p0_s||' | sort -n | tr '\n' ' ')
/usr/bin/python3 python/compare_protocols.py --seeds $kept \
  "ref=results/fig5_N4096/runs/p1_s{seed}|$KEEP/ref_s{seed}" "fast=$KEEP/p0_s{seed}"
