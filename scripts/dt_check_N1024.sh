#!/usr/bin/env bash
# Does the time step change the tensile strength? (PHYSICS.md section 3: converge-test dt from
# 0.05 to 0.2 t_c; issue 6: the fiducial run's cost is its steps, so a safe dt of 0.2 t_c
# would halve it.) The compressed aggregates of the floor check at N = 1024
# (examples/sweep_floor_check_N1024.toml, the 0.3 m/s floor, run at dt = 0.1 t_c) are
# stretched again at dt = DT_TC t_c, seed by seed: the same aggregate, only the stretch's dt
# differs. The stress window keeps its length in time and strain (10,000 steps at 0.1 t_c, so
# 10,000 x 0.1 / DT_TC steps), and the stretch otherwise is the fiducial one.
#   Usage: scripts/dt_check_N1024.sh [DT_TC=0.2] [SEEDS="1 2 3 4 5 6 7 8 9 10"]
# Needs out/floor_check_N1024/runs/p1_s<seed>/compressed.state (from the floor check's sweep)
# and that run's summary.json for the comparison. At 0.2 t_c a stretch is about 0.7M steps
# (2-4 min on one core); finished runs are kept in results/dt_check_N1024/ and skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
DT=${1:-0.2}; SEEDS=${2:-"1 2 3 4 5 6 7 8 9 10"}
SWEEP_OUT=out/floor_check_N1024; OUT=out/dt_check_N1024; KEEP=results/dt_check_N1024
[ -x build/dustagg ] || scripts/setup.sh build
mkdir -p "$OUT" "$KEEP"
window=$(/usr/bin/python3 -c "print(round(10000 * 0.1 / $DT))")
for seed in $SEEDS; do
  id="s${seed}_dt${DT}"
  if [ -f "$KEEP/$id/summary.json" ]; then echo "dt_check: $id kept already"; continue; fi
  state="$SWEEP_OUT/runs/p1_s$seed/compressed.state"
  [ -f "$state" ] || { echo "dt_check: no $state (run the floor check's sweep first)" >&2; exit 1; }
  # The floor check's stretch, from its compressed state, with only dt and the window's steps
  # changed (the [stretch] and [output] sections as in examples/tensile_fiducial.toml).
  cat > "$OUT/$id.toml" <<EOF
[material]
preset = "ice"

[particles]
state = "$(realpath "$state")"

[integrator]
dt_tc = $DT
damping_kn = 0.01

[stretch]
boundary_speed = 0.1
average_steps = $window
stop_phi_fraction = 0.4
stop_stress_fraction = 0.05

[output]
thermo_every = 100000
EOF
  build/dustagg run "$OUT/$id.toml" -o "$OUT/$id" --resume > "$OUT/$id.log"
  mkdir -p "$KEEP/$id"
  cp "$OUT/$id"/{summary.json,stress.csv,config.toml} "$KEEP/$id/"
done
# The table: the floor check's stretch at dt = 0.1 t_c (A) against this one (B), per seed:
# the strengths, where the maxima came, how far apart the stress curves lie, the dissipation.
/usr/bin/python3 python/compare_stretches.py "results/floor_check_N1024/runs/p1_s{seed}" "$KEEP/s{seed}_dt$DT" $SEEDS
