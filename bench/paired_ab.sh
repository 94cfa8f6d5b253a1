#!/usr/bin/env bash
# Two dustagg binaries against each other on one core each, at the same time: A on one core
# and B on the other, the cores swapped from one repetition to the next, so that both meet
# the same minutes of the machine (a virtual machine's speed can drift by tens of per cent
# between runs a minute apart) and a difference between its two cores cancels in each swap's
# geometric mean. The run is the benchmark aggregate (bench/make_aggregates.sh), stretched as
# bench/compare_lammps.sh stretches it, on one thread; AGGREGATE=file.xyz takes that aggregate
# instead (e.g. a compressed one of unlike monomers, a run's compressed.xyz).
#   Usage: [AGGREGATE=agg.xyz] bench/paired_ab.sh BINARY_A BINARY_B [N=16384] [STEPS=3000] [REPS=12]
# Prints each repetition's speeds and the speed ratio B/A: the median and range of the
# per-swap geometric means, and the geometric mean of all. REPS must be even.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { echo "usage: bench/paired_ab.sh BINARY_A BINARY_B [N] [STEPS] [REPS]"; exit 1; }
N=${3:-16384}; STEPS=${4:-3000}; REPS=${5:-12}
[ $((REPS % 2)) = 0 ] || { echo "REPS must be even (each pair of repetitions swaps the cores), not $REPS"; exit 1; }
[ "$(nproc)" -ge 2 ] || { echo "needs two cores"; exit 1; }
AGG=${AGGREGATE:-}
if [ -z "$AGG" ]; then bash bench/make_aggregates.sh "$N" >/dev/null; AGG=bench/data/agg$N.xyz; fi
W=out/paired_ab; rm -rf $W; mkdir -p $W
cp "$1" $W/a.bin; cp "$2" $W/b.bin   # private copies: rebuilding the tree must not change them mid-run
bash bench/aggregate_run_config.sh $W/a.bin "$AGG" $STEPS 0.05 1000 > $W/run.toml
for r in $(seq $REPS); do
  core_a=$((r % 2)); core_b=$((1 - core_a))
  taskset -c $core_a $W/a.bin run $W/run.toml -o $W/a.$r --threads 1 > /dev/null &
  taskset -c $core_b $W/b.bin run $W/run.toml -o $W/b.$r --threads 1 > /dev/null &
  wait
done
/usr/bin/python3 - "$W" "$REPS" <<'PY'
import json, math, statistics, sys
w, reps = sys.argv[1], int(sys.argv[2])
speed = lambda d: json.load(open(f"{d}/summary.json"))["particle_steps_per_s"]
ratios = []
for r in range(1, reps + 1):
    a, b = speed(f"{w}/a.{r}"), speed(f"{w}/b.{r}")
    ratios.append(b / a)
    print(f"repetition {r} (A on core {r % 2}): A {a:.3e}, B {b:.3e} particle-steps/s, B/A {b / a:.3f}")
swaps = [math.sqrt(x * y) for x, y in zip(ratios[0::2], ratios[1::2])]
print(f"speed B/A per core swap: median {statistics.median(swaps):.3f}, range {min(swaps):.3f}-{max(swaps):.3f} "
      f"({len(swaps)} swaps); geometric mean of all {math.exp(sum(map(math.log, ratios)) / len(ratios)):.3f}")
PY
