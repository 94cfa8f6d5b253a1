#!/usr/bin/env bash
# Dense silicate: how fast may the faces of the compression and of the stretch move? One N =
# 4096 BCCA of Table 1's silicate (seed 1), compressed to phi = 0.5 by the protocol without
# the v_break cap (faces at c_s,eff(0.05) = 0.079 m/s = 0.79 v_break) and, from its settled
# phi = 0.3 state, again to 0.5 at 0.02 and 0.005 m/s (0.20 and 0.05 v_break); each of the
# three stretched at v_b = 0.1, 0.03 and 0.01 c_s,eff(0.5) (0.79, 0.24 and 0.079 v_break).
# About 45 min of one core; resumable (run it again); keeps the small files in
# studies/static_stretch/dense_silicate/, then the analysis.
#   bash studies/static_stretch/dense_silicate/run.sh
set -euo pipefail
cd "$(dirname "$0")/../../.."
KEEP=studies/static_stretch/dense_silicate
OUT=out/static_stretch/dense_silicate
BIN=${DUSTAGG:-build/dustagg}
[ -x "$BIN" ] || bash scripts/setup.sh build
mkdir -p "$OUT"

# run NAME: dustagg run of $OUT/NAME.toml into $OUT/NAME (resumed where it stopped).
run() {
  "$BIN" run "$OUT/$1.toml" -o "$OUT/$1" --resume > "$OUT/$1.log" 2>&1 || { tail -3 "$OUT/$1.log"; exit 1; }
}

cat > "$OUT/c_0.79.toml" <<TOML
[material]
preset = "silicate"
[generate]
kind = "bcca"
n = 4096
seed = 1
[compress]
target_filling_factor = 0.5
snapshot_filling_factors = [0.1, 0.2, 0.3]
max_speed_over_v_break = 0
[output]
thermo_every = 100000
checkpoint_every_minutes = 20
TOML
run c_0.79
for c in 0.20:0.02 0.05:0.005; do
  cat > "$OUT/c_${c%%:*}.toml" <<TOML
[material]
preset = "silicate"
[particles]
state = "c_0.79/compressed_phi0.3.state"
[compress]
target_filling_factor = 0.5
max_face_speed = ${c##*:}
[output]
thermo_every = 100000
TOML
  run "c_${c%%:*}"
done
for c in 0.79 0.20 0.05; do
  for f in 0.1 0.03 0.01; do
    cat > "$OUT/s_${c}_f$f.toml" <<TOML
[material]
preset = "silicate"
[particles]
state = "c_$c/compressed.state"
[stretch]
boundary_speed_factor = $f
max_speed_over_v_break = 0
stop_stress_fraction = 0.5
stop_windows_below = 100
[output]
thermo_every = 100000
TOML
    run "s_${c}_f$f"
  done
done

# The small files: each compression's record, each stretch's summary and stress record.
for c in 0.79 0.20 0.05; do
  mkdir -p "$KEEP/c_$c"; cp "$OUT/c_$c/summary.json" "$KEEP/c_$c/"; gzip -c "$OUT/c_$c/compress.tsv" > "$KEEP/c_$c/compress.tsv.gz"
done
for s in "$OUT"/s_*/; do
  n=$(basename "$s"); mkdir -p "$KEEP/$n"; cp "$s/summary.json" "$KEEP/$n/"; gzip -c "$s/stress.csv" > "$KEEP/$n/stress.csv.gz"
done
/usr/bin/python3 studies/static_stretch/analyze.py
