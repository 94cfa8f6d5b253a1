#!/usr/bin/env bash
# How large may the stretch's time step be for dense aggregates? At phi_init = 0.1 the
# stretch gives the same strength at 0.4 t_c as at 0.2 t_c and blows up at 0.6 t_c
# (scripts/stretch_dt_check_N1024.sh); the unstable motion is thought to be a monomer's spin
# against its contacts' springs, whose frequency grows with the coordination, so the bound may
# fall at the dense points (mean coordination 3.3 at phi = 0.3, 5.1 at 0.5, against 2.2 at 0.1).
#
# Per seed (BCCA of N = 1024): (1) one compression to phi = 0.5 at speed_factor 0.25 (which
# converges the strength at 0.3, docs/results.md, "Why the dense points are low (2)") with a
# floor of 1 m/s for the sparse start, at 0.2 t_c, with a settled snapshot at 0.3; (2) the 0.3
# and the 0.5 state are stretched at each of DTS (in t_c) at v_b = 0.1 m/s to 11% of strain
# (stop_phi_fraction 0.9), with windows of the same length in time, 126 t_c (1,260 steps at
# 0.1 t_c, about the 1,000 of the dense checks of issue 4; 126 t_c is a whole number of steps
# at 0.1 t_c and at every dt from 0.2 to 0.5 in steps of 0.05, so that the windows match). A stretch that fails (the energy guard stops a run that blows
# up) is kept as its log in unstable/ and left out of the comparison. Finished runs are kept in
# results/dense_stretch_dt_check_N1024/ and skipped; the comparisons against the stretch at the
# first of DTS (python/compare_stretches.py, with the energy balance's drift) and the table of
# the runs against their stability bounds (python/stable_dt_table.py) end the script.
#   Usage: scripts/dense_stretch_dt_check_N1024.sh [DTS="0.1 0.2 0.3 0.35 0.4 0.45 0.5"] [SEEDS="1 ... 10"] [JOBS=2]
# BIN= picks another binary (a scratch build with a wider bound on [stretch] dt_tc, to see
# where the stretch blows up). At N = 1024 a seed takes about 2-3 min on one core.
set -euo pipefail
cd "$(dirname "$0")/.."
DTS=${1:-"0.1 0.2 0.3 0.35 0.4 0.45 0.5"}; SEEDS=${2:-"1 2 3 4 5 6 7 8 9 10"}; JOBS=${3:-2}
BIN=${BIN:-build/dustagg}
OUT=out/dense_stretch_dt_check_N1024; KEEP=results/dense_stretch_dt_check_N1024
[ -x "$BIN" ] || scripts/setup.sh build
mkdir -p "$OUT" "$KEEP/unstable"

one_seed() {
  local seed=$1 c="$OUT/c_s$1"
  if [ ! -f "$c/summary.json" ]; then
    cat > "$c.toml" <<EOF
[material]
preset = "ice"

[generate]
kind = "bcca"
n = 1024
seed = $seed

[integrator]
dt_tc = 0.2
damping_kn = 0.01

[compress]
target_filling_factor = 0.5
snapshot_filling_factors = [0.3]
speed_factor = 0.25
min_face_speed = 1.0
settle_steps = 10000
average_steps = 1000

[output]
thermo_every = 100000
EOF
    "$BIN" run "$c.toml" -o "$c" --resume > "$c.log"
  fi
  mkdir -p "$KEEP/c_s$seed"
  cp "$c"/{compress.tsv,summary.json,config.toml} "$KEEP/c_s$seed/"
  local phi dt
  for phi in 0.3 0.5; do
    for dt in $DTS; do one_stretch "$seed" "$phi" "$dt"; done
  done
}

one_stretch() {
  local seed=$1 phi=$2 dt=$3 id="phi$2_s$1_dt$3"
  local state="$OUT/c_s$1/compressed.state"; [ "$phi" = 0.3 ] && state="$OUT/c_s$1/compressed_phi0.3.state"
  local window; window=$(/usr/bin/python3 -c "w = 126 / $dt; assert abs(w - round(w)) < 1e-9, 'dt must divide 126 t_c'; print(round(w))")
  if [ -f "$KEEP/$id/summary.json" ] || [ -f "$KEEP/unstable/$id.log" ]; then echo "dense_stretch_dt_check: $id kept already"; return; fi
  cat > "$OUT/$id.toml" <<EOF
[material]
preset = "ice"

[particles]
state = "$(realpath "$state")"

[integrator]
dt_tc = 0.2
damping_kn = 0.01

[stretch]
dt_tc = $dt
boundary_speed = 0.1
average_steps = $window
stop_phi_fraction = 0.9
stop_stress_fraction = 0.05

[output]
thermo_every = 2000
EOF
  if "$BIN" run "$OUT/$id.toml" -o "$OUT/$id" --resume > "$OUT/$id.log" 2>&1; then
    mkdir -p "$KEEP/$id"
    cp "$OUT/$id"/{summary.json,stress.csv,thermo.tsv,config.toml} "$KEEP/$id/"
  else
    echo "dense_stretch_dt_check: $id failed (kept its log in $KEEP/unstable/)" >&2
    cp "$OUT/$id.log" "$KEEP/unstable/$id.log"
  fi
}

export -f one_seed one_stretch; export DTS OUT KEEP BIN
printf '%s\n' $SEEDS | xargs -P "$JOBS" -I{} bash -c 'one_seed {}'
REF=${DTS%% *}
for phi in 0.3 0.5; do
  for dt in $DTS; do
    [ "$dt" = "$REF" ] && continue
    ok=""; for s in $SEEDS; do [ -f "$KEEP/phi${phi}_s${s}_dt$dt/summary.json" ] && ok="$ok $s"; done
    echo "== phi_init = $phi: stretch at $dt t_c (B) against $REF t_c (A), seeds:${ok:- none}"
    if [ -n "$ok" ]; then
      /usr/bin/python3 python/compare_stretches.py "$KEEP/phi${phi}_s{seed}_dt$REF" "$KEEP/phi${phi}_s{seed}_dt$dt" $ok
    fi
  done
  echo "== phi_init = $phi: the runs against their stability bounds"
  /usr/bin/python3 python/stable_dt_table.py "$KEEP/phi${phi}_s{seed}_dt{dt}" "$DTS" $SEEDS
done
