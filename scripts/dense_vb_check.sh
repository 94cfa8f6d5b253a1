#!/usr/bin/env bash
# Is the stretch of a dense aggregate quasi-static at v_b = 0.1 m/s? (issue 4.) At phi_init
# 0.3 and 0.5 the N = 4096 stress peaks within 0.5-1.2% of strain, i.e. before a wave at
# c_s,eff has crossed the box once. This stretches the same compressed aggregates again at
# lower boundary speeds, with short stress windows, and tabulates P_max against v_b.
#   Usage: scripts/dense_vb_check.sh COMPRESSION_DIR SEED ["0.3 0.5"] ["0.1 0.03 0.01"] [AVG=1000]
# COMPRESSION_DIR holds a shared compression of the N = 4096 sweep (compressed_phi0.3.state,
# compressed.state for 0.5). The stretch config is the sweep's (examples/sweep_phi_N4096.toml)
# with boundary_speed and average_steps changed, and stop_phi_fraction 0.9 instead of 0.4 (the
# dense peaks lie within 5% of strain; 11% keeps the slow stretches affordable: at 0.01 m/s a
# stretch to 0.4 phi_init from phi 0.3 would be 15M steps). Cost at N = 4096, to 11% of strain:
# about 0.1M steps x (0.1 / v_b) at phi 0.5 and 0.12M x (0.1 / v_b) at 0.3, i.e. 1-10 min on one
# core. Finished runs are kept in results/dense_vb_N4096/<seed>_phi<phi>_vb<v_b>_w<AVG>/.
set -euo pipefail
cd "$(dirname "$0")/.."
COMP=${1:?compression dir}; SEED=${2:?seed}; PHIS=${3:-"0.3 0.5"}; VBS=${4:-"0.1 0.03 0.01"}; AVG=${5:-1000}
OUT=out/dense_vb_N4096; KEEP=results/dense_vb_N4096
BIN=${BIN:-build/dustagg}
[ -x "$BIN" ] || scripts/setup.sh build
mkdir -p "$OUT" "$KEEP"
REF=results/fig5_N4096/runs/p4_s1/config.in.toml   # the sweep's stretch config
for phi in $PHIS; do
  state="$COMP/compressed_phi$phi.state"; [ "$phi" = 0.5 ] && state="$COMP/compressed.state"
  [ -f "$state" ] || { echo "dense_vb_check: no $state" >&2; exit 1; }
  for vb in $VBS; do
    id="s${SEED}_phi${phi}_vb${vb}_w${AVG}"
    if [ -f "$KEEP/$id/summary.json" ]; then echo "dense_vb_check: $id kept already"; continue; fi
    sed -e "s|^boundary_speed = .*|boundary_speed = $vb|" -e "s|^average_steps = .*|average_steps = $AVG|" \
        -e "s|^stop_phi_fraction = .*|stop_phi_fraction = 0.9|" \
        -e "s|^state = .*|state = \"$(realpath "$state")\"|" "$REF" > "$OUT/$id.toml"
    "$BIN" run "$OUT/$id.toml" -o "$OUT/$id" --resume > "$OUT/$id.log" 2>&1
    mkdir -p "$KEEP/$id"
    cp "$OUT/$id"/{summary.json,stress.csv,config.toml} "$KEEP/$id/"
    echo "dense_vb_check: $id done"
  done
done
/usr/bin/python3 python/dense_vb_table.py "$KEEP"
