#!/usr/bin/env bash
# dustagg against LAMMPS's GRANULAR package (Debian's lammps) on the same aggregate, the same
# number of steps and the same time step (1.9e-11 s), alternating the two codes REPS times,
# with and without the x-stretch; prints the median particle-steps per second of each and
# their ratio (dustagg / LAMMPS), for 1 and 2 threads/ranks.
# Usage: [ORDER=input|spatial|morton] bench/compare_lammps.sh [N=4096] [STEPS=20000] [REPS=3]
# The network's generator numbers its monomers at random. LAMMPS sorts its atoms spatially by
# itself (atom_modify sort, on by default); dustagg keeps the file's order (ORDER=input) unless
# told to renumber it ([particles] order = "spatial": ORDER=spatial). ORDER=morton gives both
# codes the network renumbered beforehand by bench/sort_network.py.
# PAIRED=1 runs the two codes at the same time instead, one rank / thread each, each pinned to
# its own core (swapping cores from one repetition to the next), so that both meet the same
# minute of this VM, whose speed drifts by tens of per cent between runs a minute apart; each
# repetition then gives one ratio, and two repetitions (the codes on one core, then on the
# other) their geometric mean, which cancels a difference between the cores' speeds: REPS
# must be even. (They share the L3 cache and the memory bandwidth.) Either way the script
# also prints the median and range of the per-repetition ratios (with PAIRED=1, of the
# per-swap ones).
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-4096}; STEPS=${2:-20000}; REPS=${3:-3}; ORDER=${ORDER:-input}; PAIRED=${PAIRED:-0}
case $PAIRED in 0|1) ;; *) echo "PAIRED must be 0 or 1, not '$PAIRED'"; exit 1 ;; esac
[ "$PAIRED" = 0 ] || [ "$(nproc)" -ge 2 ] || { echo "PAIRED=1 needs two cores"; exit 1; }
[ "$PAIRED" = 0 ] || [ $((REPS % 2)) = 0 ] || { echo "PAIRED=1 needs an even REPS (each pair swaps the cores), not $REPS"; exit 1; }
command -v lmp >/dev/null || { echo "needs LAMMPS: apt-get install lammps"; exit 1; }
bash bench/make_networks.sh >/dev/null
NET=agg$N
ORDER_KEY=""
case $ORDER in
  input) ;;
  spatial) ORDER_KEY='order = "spatial"' ;;
  morton)
    NET=agg${N}_morton
    [ -f bench/data/$NET.xyz ] || python3 bench/sort_network.py bench/data/agg$N.xyz bench/data/$NET.xyz
    [ -f bench/data/data.$NET ] || python3 bench/sort_network.py bench/data/data.agg$N bench/data/data.$NET ;;
  *) echo "ORDER must be input, spatial or morton, not '$ORDER'"; exit 1 ;;
esac
W=out/compare_lammps; rm -rf $W; mkdir -p $W
cp build/dustagg $W/dustagg.bin   # a private copy: rebuilding the tree must not change it mid-run
for deform in 0 1; do
  vb=0; [ $deform = 1 ] && vb=0.05   # LAMMPS VBOX = dLx/dt = 0.1 m/s, i.e. v_b = 0.05 m/s per face
  bash bench/network_config.sh $W/dustagg.bin bench/data/$NET.xyz $STEPS $vb 2000 "$ORDER_KEY" > $W/dustagg_$deform.toml
  for r in $(seq $REPS); do
    if [ "$PAIRED" = 1 ]; then
      core_l=$((r % 2)); core_d=$((1 - core_l))
      ( cd $W && mpirun --allow-run-as-root --oversubscribe --bind-to none -np 1 taskset -c $core_l lmp \
          -in ../../../shared/bench/lammps/in.jkr_bench -var DATA ../../bench/data/data.$NET -var NSTEP $STEPS \
          -var DEFORM $deform -log none -screen lmp_${deform}_np1.$r.log >/dev/null 2>&1 ) &
      taskset -c $core_d $W/dustagg.bin run $W/dustagg_$deform.toml -o $W/d_${deform}_t1.$r --overwrite --threads 1 > /dev/null &
      wait
      continue
    fi
    for np in 1 2; do
      ( cd $W && mpirun --allow-run-as-root --oversubscribe -np $np lmp -in ../../../shared/bench/lammps/in.jkr_bench \
          -var DATA ../../bench/data/data.$NET -var NSTEP $STEPS -var DEFORM $deform -log none \
          -screen lmp_${deform}_np$np.$r.log >/dev/null 2>&1 ) || true
      $W/dustagg.bin run $W/dustagg_$deform.toml -o $W/d_${deform}_t$np.$r --overwrite --threads $np > /dev/null
    done
  done
done
/usr/bin/python3 - "$W" "$N" "$STEPS" "$REPS" "$ORDER" "$PAIRED" <<'PY'
import glob, json, os, re, statistics, sys
w, n, steps, reps, order, paired = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5], sys.argv[6] == "1"
def lammps_speed(f):
    if not os.path.exists(f): return None
    m = re.search(r"Loop time of ([0-9.eE+-]+) on", open(f).read())
    return n * steps / float(m.group(1)) if m else None
def dustagg_speed(d):
    f = f"{d}/summary.json"
    return json.load(open(f))["particle_steps_per_s"] if os.path.exists(f) else None
for deform in (0, 1):
  for np_ in ((1,) if paired else (1, 2)):
    lmp = [lammps_speed(f"{w}/lmp_{deform}_np{np_}.{r}.log") for r in range(1, reps + 1)]
    dus = [dustagg_speed(f"{w}/d_{deform}_t{np_}.{r}") for r in range(1, reps + 1)]
    pairs = [d / l if l and d else None for l, d in zip(lmp, dus)]
    if paired:  # the geometric mean of the two repetitions of a core swap
        pairs = [(a * b) ** 0.5 if a and b else None for a, b in zip(pairs[0::2], pairs[1::2])]
    pairs = [x for x in pairs if x]
    lmp, dus = [x for x in lmp if x], [x for x in dus if x]
    if not lmp or not dus:
        print(f"deform={deform} np={np_}: missing results (lammps {len(lmp)}, dustagg {len(dus)})"); continue
    ml, md = statistics.median(lmp), statistics.median(dus)
    how = "at the same time, one core each" if paired else "alternating"
    print(f"N={n} ({order} order) steps={steps} {'stretch' if deform else 'fixed box'}, {np_} rank(s)/thread(s), {how}: "
          f"LAMMPS {ml:.3g}, dustagg {md:.3g} particle-steps/s (medians of {len(lmp)}/{len(dus)}); ratio dustagg/LAMMPS = {md/ml:.2f}; "
          f"per {'core swap' if paired else 'repetition'}: median {statistics.median(pairs):.2f}, range {min(pairs):.2f}-{max(pairs):.2f} ({len(pairs)})")
PY
