#!/usr/bin/env bash
# Runs a study's sweep in as many sittings as it takes, keeping what it finishes in the
# repository. Usage (from a study's run.sh):
#   bash studies/lib/run_sweep.sh SWEEP.toml KEEP_DIR [JOBS] [-- extra dustagg sweep options]
#   bash studies/lib/run_sweep.sh SWEEP.toml KEEP_DIR keep      # only copy what is finished
# The sweep runs into out/<KEEP_DIR without "studies/"> (scratch: resumable, never committed);
# stop it with SIGTERM or Ctrl-C and run the same command again. What it finished is copied
# into KEEP_DIR, which is meant to be committed, so that a fresh machine continues from it:
#   - every finished run's small files (summary.json, config.toml, stress.csv, compress.tsv,
#     gzipped when large), in KEEP_DIR/runs/<id>/;
#   - a finished compression whose runs are not all done: its settled states (gzipped), in
#     KEEP_DIR/compressions/<id>/, so the next sitting stretches from them;
#   - a job stopped midway: its newest checkpoint (gzipped), in KEEP_DIR/unfinished/.
# At the start KEEP_DIR is copied back into out/. Then KEEP_DIR/table.csv and fit.json are
# the sweep's, rebuilt from every finished run. DUSTAGG=path/to/dustagg picks the binary.
set -euo pipefail
cd "$(dirname "$0")/../.."
SWEEP=$1; KEEP=$2; JOBS=${3:-1}
shift $(( $# < 3 ? $# : 3 ))
[ "${1:-}" = "--" ] && shift
KEEP_ONLY=0; [ "$JOBS" = keep ] && KEEP_ONLY=1 && JOBS=1
OUT=out/${KEEP#studies/}
[ -x build/dustagg ] || bash scripts/setup.sh build
mkdir -p "$OUT/runs" "$OUT/compressions" "$KEEP"

# A kept file back into out/ (gunzipped if it was kept gzipped).
restore() {  # SRC_DIR DEST_DIR
  mkdir -p "$2"
  for f in "$1"/*; do
    [ -f "$f" ] || continue
    case "$f" in
      *.gz) gunzip -c "$f" > "$2/$(basename "$f" .gz)" ;;
      *) cp "$f" "$2/" ;;
    esac
  done
}
for d in "$KEEP"/runs/*/; do
  [ -d "$d" ] || continue
  id=$(basename "$d"); [ -f "$OUT/runs/$id/summary.json" ] || restore "$d" "$OUT/runs/$id"
done
for d in "$KEEP"/compressions/*/; do
  [ -d "$d" ] || continue
  id=$(basename "$d"); [ -f "$OUT/compressions/$id/summary.json" ] || restore "$d" "$OUT/compressions/$id"
done
for d in "$KEEP"/unfinished/*/*/; do
  [ -d "$d" ] || continue
  sub=$(basename "$(dirname "$d")"); id=$(basename "$d")
  [ -f "$OUT/$sub/$id/summary.json" ] && continue
  ls "$OUT/$sub/$id"/checkpoint_*.ckpt > /dev/null 2>&1 && continue
  restore "$d" "$OUT/$sub/$id"
done

BIN=$OUT.bin
[ -x "$BIN" ] || BIN=${DUSTAGG:-build/dustagg}
# A file into KEEP, gzipped above 64 kB.
keep_file() {  # FILE DEST_DIR
  [ -f "$1" ] || return 0
  if [ "$(stat -c %s "$1")" -gt 65536 ]; then gzip -9nc "$1" > "$2/$(basename "$1").gz"; else cp "$1" "$2/"; fi
}
keep_finished() {
  mkdir -p "$KEEP/runs"
  for d in "$OUT"/runs/*/; do
    [ -f "$d/summary.json" ] || continue
    id=$(basename "$d")
    [ -f "$KEEP/runs/$id/summary.json" ] && cmp -s "$d/summary.json" "$KEEP/runs/$id/summary.json" && continue
    rm -rf "$KEEP/runs/$id"; mkdir -p "$KEEP/runs/$id"
    for f in summary.json config.toml config.in.toml stress.csv compress.tsv; do keep_file "$d/$f" "$KEEP/runs/$id"; done
  done
  rm -rf "$KEEP/compressions"
  status=$("$BIN" sweep "$SWEEP" -o "$OUT" --status || true)
  for id in $(awk '$1 == "compression" && $3 == "finished," && $4 == "needed" {print $2}' <<< "$status"); do
    d="$OUT/compressions/$id"
    mkdir -p "$KEEP/compressions/$id"
    for f in summary.json compress.tsv config.toml config.in.toml; do keep_file "$d/$f" "$KEEP/compressions/$id"; done
    for f in "$d"/compressed*.state; do [ -f "$f" ] && gzip -9nc "$f" > "$KEEP/compressions/$id/$(basename "$f").gz"; done
  done
  rm -rf "$KEEP/unfinished"
  awk '$3 ~ /^checkpointed/ {print $1, $2}' <<< "$status" | while read -r kind id; do
    [ "$kind" = run ] && sub=runs || sub=compressions
    d="$OUT/$sub/$id"
    newest=$(ls "$d"/checkpoint_*.ckpt 2>/dev/null | sort | tail -1)
    [ -n "$newest" ] || continue
    mkdir -p "$KEEP/unfinished/$sub/$id"
    for f in "$d"/*; do
      case "$(basename "$f")" in
        *.state|*.xyz|*.ckpt|.dustagg.lock) ;;
        *) cp "$f" "$KEEP/unfinished/$sub/$id/" ;;
      esac
    done
    gzip -9nc "$newest" > "$KEEP/unfinished/$sub/$id/$(basename "$newest").gz"
  done
  # The table and fit from every run finished so far (a binary from before --table skips it).
  "$BIN" sweep "$SWEEP" -o "$OUT" --table > /dev/null 2>&1 || "${DUSTAGG:-build/dustagg}" sweep "$SWEEP" -o "$OUT" --table > /dev/null 2>&1 || true
  [ -f "$OUT/table.csv" ] && cp "$OUT/table.csv" "$OUT/fit.json" "$KEEP/"
  echo "$(basename "$KEEP"): $(ls -d "$KEEP"/runs/*/ 2>/dev/null | wc -l) finished runs kept in $KEEP/"
}
if [ $KEEP_ONLY -eq 1 ]; then keep_finished; exit 0; fi
trap keep_finished EXIT
# A private copy of the binary, so that a rebuild of the tree does not change a sweep midway.
[ -x "$OUT.bin" ] || cp "${DUSTAGG:-build/dustagg}" "$OUT.bin"
BIN=$OUT.bin
"$BIN" sweep "$SWEEP" -o "$OUT" -j "$JOBS" "$@"
