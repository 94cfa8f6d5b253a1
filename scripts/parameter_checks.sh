#!/usr/bin/env bash
# The paper's parameter checks at phi_init = 0.1 (Tatsuuma et al. 2019, section 3.2), at an
# affordable size: N = 1024, three seeds, compression speed 1.0 (docs/results.md shows it
# gives the strength of 0.25), v_b = 0.1 m/s, one parameter changed at a time:
#   baseline | N = 512 | v_b = 0.3 m/s | r0 = 0.2 um | gamma = 0.2 J/m^2 | k_n = 0.1 |
#   xi_crit = 32 A
# and prints P_max (mean +- sd over seeds) of each against the baseline with the ratio the
# paper's law predicts (P_max ~ gamma / r0, independent of N, v_b, k_n and xi_crit).
# Usage: scripts/parameter_checks.sh [OUT=out/parameter_checks] [JOBS=1]
#        VARIANTS="baseline kn0.1" scripts/parameter_checks.sh   # only these (baseline always)
# Each variant is a resumable sweep in OUT/<variant>/ (kill it and run the script again).
# Cost: about 12 min per variant on one core (session 4: 1 h for the first five).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/parameter_checks}; JOBS=${2:-1}
[ -x build/dustagg ] || scripts/setup.sh build
mkdir -p "$OUT"
BIN="$OUT/dustagg.bin"
[ -x "$BIN" ] || cp build/dustagg "$BIN"   # one binary for all variants, whatever is rebuilt meanwhile
BASE="$(pwd)/examples/tensile_fiducial.toml"
VARIANTS=${VARIANTS:-"baseline n512 vb0.3 r0_0.2um gamma0.2 kn0.1 xi32A"}
case " $VARIANTS " in *" baseline "*) ;; *) VARIANTS="baseline $VARIANTS" ;; esac
variant() {  # name, extra grid line
  case " $VARIANTS " in *" $1 "*) ;; *) return 0 ;; esac
  cat > "$OUT/$1.toml" <<TOML
base = "$BASE"
seeds = [1, 2, 3]
[grid]
"compress.target_filling_factor" = [0.1]
"compress.speed_factor" = [1.0]
$2
TOML
  "$BIN" sweep "$OUT/$1.toml" -o "$OUT/$1" -j "$JOBS" > "$OUT/$1.log" 2>&1 || { echo "sweep failed: $OUT/$1 (see $OUT/$1.log)"; exit 1; }
  echo "done: $1"
}
variant baseline '"generate.n" = [1024]'
variant n512 '"generate.n" = [512]'
variant vb0.3 '"generate.n" = [1024]
"stretch.boundary_speed" = [0.3]'
variant r0_0.2um '"generate.n" = [1024]
"material.radius" = [2e-7]'
variant gamma0.2 '"generate.n" = [1024]
"material.surface_energy" = [0.2]'
variant kn0.1 '"generate.n" = [1024]
"integrator.damping_kn" = [0.1]'
variant xi32A '"generate.n" = [1024]
"material.rolling_critical" = [3.2e-9]'
/usr/bin/python3 - "$OUT" <<'PY'
import csv, math, os, sys
out = sys.argv[1]
def row(name):
    with open(f"{out}/{name}/table.csv") as f:
        r = next(csv.DictReader(f))
    return float(r["P_max_mean_Pa"]), float(r["P_max_std_Pa"]), int(r["n"]), float(r["phi_at_max_mean"])
b = row("baseline")
print(f"{'variant':10s} {'P_max mean +- sd [Pa]':>24s} {'n':>2s} {'phi_at_max':>10s} {'ratio':>6s} {'+-':>5s} {'law':>5s}")
for name, law in [("baseline", 1.0), ("n512", 1.0), ("vb0.3", 1.0), ("r0_0.2um", 0.5), ("gamma0.2", 2.0),
                  ("kn0.1", 1.0), ("xi32A", 1.0)]:
    if not os.path.exists(f"{out}/{name}/table.csv"):
        continue
    m, s, n, phi = row(name)
    ratio = m / b[0]
    # standard errors of the two means, propagated into the ratio
    err = ratio * math.hypot(s / m / math.sqrt(n), b[1] / b[0] / math.sqrt(b[2]))
    print(f"{name:10s} {m:12.0f} +- {s:9.0f} {n:2d} {phi:10.4f} {ratio:6.2f} {err:5.2f} {law:5.2f}")
PY
