#!/usr/bin/env bash
# How large may the stretch's time step be? Session 14 (scripts/dt_check_N1024.sh) showed the
# strength the same from 0.05 to 0.3 t_c; this takes the stretch to larger steps, on the
# aggregates of the fast compression (examples/sweep_fast_compression_dt0.2_N1024.toml, point
# p2: faces at a constant 1 m/s at 0.2 t_c, seeds 11-20), the compression that makes the
# fiducial run cheap (docs/performance.md, "The fiducial run").
#
# Per seed: (1) the kept run of that protocol (results/fast_compression_N1024/dt0.2/p2_s<seed>,
# stretched at 0.3 t_c) is run again from its resolved config.toml, which gives its
# compressed.state and checks that its stress.csv comes out byte for byte as kept; (2) that
# compressed state is stretched at each of DTS (in t_c), the window kept at the same length in
# time (10,000 steps at 0.1 t_c). Finished runs are kept in results/stretch_dt_check_N1024/ and
# skipped; the comparisons against the 0.2 t_c stretch (python/compare_stretches.py, with the
# energy balance's drift) end the script, the kept 0.3 t_c stretch among them.
#   Usage: scripts/stretch_dt_check_N1024.sh [DTS="0.2 0.4 0.5"] [SEEDS="11 ... 20"] [JOBS=2]
# At N = 1024 a stretch at 0.2 t_c is about 0.7M steps (2-3 min on one core), at 0.5 t_c 0.27M.
set -euo pipefail
cd "$(dirname "$0")/.."
DTS=${1:-"0.2 0.4 0.5"}; SEEDS=${2:-"11 12 13 14 15 16 17 18 19 20"}; JOBS=${3:-2}
KEPT=results/fast_compression_N1024/dt0.2; OUT=out/stretch_dt_check_N1024; KEEP=results/stretch_dt_check_N1024
[ -x build/dustagg ] || scripts/setup.sh build
mkdir -p "$OUT" "$KEEP"

one_seed() {
  local seed=$1 ref="$OUT/ref_s$1"
  if [ ! -f "$ref/summary.json" ]; then
    build/dustagg run "$KEPT/p2_s$seed/config.toml" -o "$ref" --resume > "$ref.log"
    cmp "$ref/stress.csv" "$KEPT/p2_s$seed/stress.csv" ||
      { echo "stretch_dt_check: seed $seed does not reproduce its kept stress.csv" >&2; return 1; }
  fi
  local dt
  for dt in $DTS; do one_stretch "$seed" "$dt"; done
}

one_stretch() {
  local seed=$1 dt=$2 ref="$OUT/ref_s$1" id="s$1_dt$2"
  local window; window=$(/usr/bin/python3 -c "print(round(10000 * 0.1 / $dt))")
  if [ -f "$KEEP/$id/summary.json" ]; then echo "stretch_dt_check: $id kept already"; return; fi
  # The fast protocol's stretch (the [stretch] section of the kept config, without snapshots),
  # from the compressed state, with only dt and the window's steps changed.
  cat > "$OUT/$id.toml" <<EOF
[material]
preset = "ice"

[particles]
state = "$(realpath "$ref/compressed.state")"

[integrator]
dt_tc = 0.2
damping_kn = 0.01

[stretch]
dt_tc = $dt
boundary_speed = 0.1
average_steps = $window
stop_phi_fraction = 0.4
stop_stress_fraction = 0.05

[output]
thermo_every = 20000
EOF
  build/dustagg run "$OUT/$id.toml" -o "$OUT/$id" --resume > "$OUT/$id.log"
  mkdir -p "$KEEP/$id"
  cp "$OUT/$id"/{summary.json,stress.csv,thermo.tsv,config.toml} "$KEEP/$id/"
}

export -f one_seed one_stretch; export DTS OUT KEEP KEPT
printf '%s\n' $SEEDS | xargs -P "$JOBS" -I{} bash -c 'one_seed {}'
for dt in 0.3 $DTS; do
  [ "$dt" = 0.2 ] && continue
  b="$KEEP/s{seed}_dt$dt"; [ "$dt" = 0.3 ] && b="$KEPT/p2_s{seed}"
  echo "== stretch at $dt t_c (B) against 0.2 t_c (A)"
  /usr/bin/python3 python/compare_stretches.py "$KEEP/s{seed}_dt0.2" "$b" $SEEDS
done
