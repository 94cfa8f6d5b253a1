#!/usr/bin/env bash
# Does the compression speed above phi = 0.2 set the strength of the dense aggregates? (issue
# 4.) At N = 1024, phi_init = 0.3 compressed at speed_factor 1.0 is 0.6x as strong as at 0.25
# (examples/sweep_dense_check.toml), while 0.5 is not. The cost of a compression is its
# sparse start (steps ~ L0^4, protocol/compress.hpp): from phi = 0.2 to 0.5 takes about 0.1%
# of it, so the dense part can be run as slowly as needed. This takes one settled state at
# phi = 0.2 (a snapshot of any compression), compresses it on to 0.5 at each speed_factor of
# SPEEDS with a settled snapshot at 0.3, and stretches the 0.3 and 0.5 states at v_b = 0.1 m/s
# with 1,000-step windows (to 11% of strain: stop_phi_fraction 0.9).
#   Usage: scripts/dense_speed_check.sh STATE_AT_0.2 TAG ["1.0 0.25 0.06 0.015"]
# Kept in results/dense_speed/<TAG>_speed<S>/ (the compression's compress.tsv and summary.json,
# and each stretch's summary.json, stress.csv and config.toml in stretch_phi<phi>/).
set -euo pipefail
cd "$(dirname "$0")/.."
SRC=${1:?settled state at phi 0.2}; TAG=${2:?tag}; SPEEDS=${3:-"1.0 0.25 0.06 0.015"}
OUT=out/dense_speed; KEEP=results/dense_speed
BIN=${BIN:-build/dustagg}
[ -x "$BIN" ] || scripts/setup.sh build
mkdir -p "$OUT" "$KEEP"
SRC=$(realpath "$SRC")
for sp in $SPEEDS; do
  id="${TAG}_speed$sp"; d="$OUT/$id"; mkdir -p "$d"
  cat > "$d/compress.toml" <<TOML
[material]
preset = "ice"
[particles]
state = "$SRC"
[integrator]
dt_tc = 0.1
damping_kn = 0.01
[compress]
target_filling_factor = 0.5
snapshot_filling_factors = [0.3]
speed_factor = $sp
settle_steps = 20000
average_steps = 2000
[output]
thermo_every = 100000
TOML
  [ -f "$d/compress/summary.json" ] || "$BIN" run "$d/compress.toml" -o "$d/compress" --resume > "$d/compress.log" 2>&1
  mkdir -p "$KEEP/$id"
  cp "$d/compress"/{compress.tsv,summary.json} "$KEEP/$id/"
  for phi in 0.3 0.5; do
    state="$d/compress/compressed_phi$phi.state"; [ "$phi" = 0.5 ] && state="$d/compress/compressed.state"
    cat > "$d/stretch_$phi.toml" <<TOML
[material]
preset = "ice"
[particles]
state = "$(realpath "$state")"
[integrator]
dt_tc = 0.1
damping_kn = 0.01
[stretch]
boundary_speed = 0.1
average_steps = 1000
stop_phi_fraction = 0.9
stop_stress_fraction = 0.05
[output]
thermo_every = 100000
TOML
    [ -f "$d/stretch_$phi/summary.json" ] || "$BIN" run "$d/stretch_$phi.toml" -o "$d/stretch_$phi" --resume > "$d/stretch_$phi.log" 2>&1
    mkdir -p "$KEEP/$id/stretch_phi$phi"
    cp "$d/stretch_$phi"/{summary.json,stress.csv,config.toml} "$KEEP/$id/stretch_phi$phi/"
  done
  echo "dense_speed_check: $id done"
done
/usr/bin/python3 - "$KEEP" <<'PY'
import csv, glob, json, os, sys
keep = sys.argv[1]
print(f"{'run':24s} {'compression steps':>17s} {'coord. at 0.3':>13s} {'at 0.5':>6s} {'P_max(0.3) [Pa]':>15s} {'P_max(0.5) [Pa]':>15s}")
for d in sorted(glob.glob(os.path.join(keep, "*_speed*"))):
    c = json.load(open(os.path.join(d, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(d, "compress.tsv")), delimiter="\t"))
    def coord(phi):  # at the end of the settling there, else the row nearest to it
        r = [x for x in rows if x["settling"] == "1" and abs(float(x["phi"]) - phi) < 1e-6]
        return float((r[-1] if r else min(rows, key=lambda x: abs(float(x["phi"]) - phi)))["coordination"])
    p = {}
    for phi in ("0.3", "0.5"):
        f = os.path.join(d, f"stretch_phi{phi}", "summary.json")
        p[phi] = json.load(open(f))["tensile_strength_Pa"] if os.path.exists(f) else float("nan")
    print(f"{os.path.basename(d):24s} {int(rows[-1]['step']) - int(rows[0]['step']):17d} {coord(0.3):13.3f} {coord(0.5):6.3f} {p['0.3']:15.0f} {p['0.5']:15.0f}")
PY
