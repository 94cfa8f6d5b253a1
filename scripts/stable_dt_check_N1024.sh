#!/usr/bin/env bash
# The stability bound of the stretch's time step, predicted from the contacts (dustagg run
# prints it at the start of a stretch and keeps it in summary.json as stable_dt_tc:
# 2/omega_max, measure/vibration.hpp), against where the stretches of phi_init = 0.1 blew up
# (scripts/stretch_dt_check_N1024.sh: stable at 0.5 t_c on all ten seeds, blown up at 0.6, 0.7
# and 1.0 t_c on seeds 11, 13, 15).
#
# Per seed of 11-20: the fast compression of results/fast_compression_N1024/dt0.2/p2_s<seed>
# is run again without its stretch (the compressed state does not depend on the stretch that
# follows), and the kept 0.4 t_c stretch (results/stretch_dt_check_N1024/s<seed>_dt0.4) is run
# again from it. Its stress.csv must come out byte for byte as kept: the bound's computation
# changes nothing. Its summary.json, which holds the bound at the start and at the end of the
# stretch (stable_dt_tc, stable_dt_tc_final), is kept in results/stable_dt_check_N1024/; the
# table at the end sets the bounds beside the kept stretches at 0.2-1.0 t_c.
#   Usage: scripts/stable_dt_check_N1024.sh [SEEDS="11 ... 20"] [JOBS=2]
# About 2 min a seed on one core.
set -euo pipefail
cd "$(dirname "$0")/.."
SEEDS=${1:-"11 12 13 14 15 16 17 18 19 20"}; JOBS=${2:-2}
KEPT_C=results/fast_compression_N1024/dt0.2; KEPT_S=results/stretch_dt_check_N1024
OUT=out/stable_dt_check_N1024; KEEP=results/stable_dt_check_N1024
[ -x build/dustagg ] || scripts/setup.sh build
mkdir -p "$OUT" "$KEEP"

one_seed() {
  local seed=$1 c="$OUT/c_s$1" s="$OUT/s$1_dt0.4"
  if [ ! -f "$c/summary.json" ]; then
    # The kept config up to its [stretch] section.
    sed '/^\[stretch\]/,/^\[output\]/{/^\[output\]/!d}' "$KEPT_C/p2_s$seed/config.toml" > "$c.toml"
    build/dustagg run "$c.toml" -o "$c" --resume > "$c.log"
  fi
  if [ ! -f "$s/summary.json" ]; then
    sed "s|^state = .*|state = \"$(realpath "$c/compressed.state")\"|" "$KEPT_S/s${seed}_dt0.4/config.toml" > "$s.toml"
    build/dustagg run "$s.toml" -o "$s" --resume > "$s.log"
  fi
  cmp "$s/stress.csv" "$KEPT_S/s${seed}_dt0.4/stress.csv" ||
    { echo "stable_dt_check: seed $seed does not reproduce its kept stress.csv" >&2; return 1; }
  mkdir -p "$KEEP/s${seed}_dt0.4"
  cp "$s/summary.json" "$KEEP/s${seed}_dt0.4/"
}

export -f one_seed; export OUT KEEP KEPT_C KEPT_S
printf '%s\n' $SEEDS | xargs -P "$JOBS" -I{} bash -c 'one_seed {}'
/usr/bin/python3 python/stable_dt_table.py "$KEPT_S/s{seed}_dt{dt}" "0.2 0.4 0.5 0.6 0.7 1.0" $SEEDS \
  --bound "$KEEP/s{seed}_dt0.4"
