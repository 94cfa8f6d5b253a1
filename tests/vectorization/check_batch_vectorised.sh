#!/usr/bin/env bash
# Every loop over the lanes in detail::step_batch_lanes (physics/contact_step_batch.hpp) must be
# vectorised in each of the batch's entry points. A loop that GCC leaves scalar gives the same
# bits, so no other test can see it, but the contact pass then runs about twice as slow
# (a reload of the pair constants inside a loop once kept it scalar).
#   Usage: check_batch_vectorised.sh COMPILER SOURCE_DIR WORK_DIR FLAGS...
# compiles batch_loops.cpp once per entry point with FLAGS (the build's) and reads GCC's
# -fopt-info-vec-all report. A loop passes when GCC vectorised it and reported no copy of it
# as missed (GCC may keep several copies of a loop, and vectorise only some of them).
set -euo pipefail
cxx=$1; src=$2; work=$3; shift 3
header=$src/src/dustagg/physics/contact_step_batch.hpp
name=$(basename "$header")
# The lines where the lane loops start, between the function's head and the end of detail.
lines=$(awk '/inline void step_batch_lanes\(/ {inside = 1} inside && /for \(int l = 0; l < n; \+\+l\)/ {print NR}
             /^}  \/\/ namespace detail/ {inside = 0}' "$header")
[ -n "$lines" ] || { echo "no lane loops found in $header (has step_batch_lanes moved?)"; exit 1; }
mkdir -p "$work"
status=0
for entry in 1 2 3 4 5; do
  report=$work/batch_loops_$entry.vec.txt
  rm -f "$report"  # GCC appends to the file
  "$cxx" "$@" -I"$src/src" -DBATCH_ENTRY=$entry -c "$src/tests/vectorization/batch_loops.cpp" \
    -o "$work/batch_loops_$entry.o" -fopt-info-vec-all="$report"
  for line in $lines; do
    missed=$(grep -E "$name:$line:[0-9]+: missed:" "$report" | head -3 || true)
    if grep -Eq "$name:$line:[0-9]+: optimized: loop vectorized" "$report" && [ -z "$missed" ]; then
      echo "ok: $name:$line vectorised (entry point $entry)"
    else
      echo "FAILED: the loop at $name:$line is not vectorised everywhere (entry point $entry): ${missed:-no report of it}"
      status=1
    fi
  done
done
exit $status
