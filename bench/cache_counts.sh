#!/usr/bin/env bash
# Counts that do not depend on how busy this VM is: instructions and simulated cache misses
# per particle-step inside Simulation::step() (valgrind's callgrind with its cache model), for
# one or more builds of dustagg on the same run. Wall-clock comparisons on this 2-vCPU VM
# scatter by 20-30% from run to run, so a change that moves data (fewer passes over the
# particle arrays, a different layout) shows here first; its speed still has to be timed.
# Valgrind cannot run AVX-512 code: give it builds configured with -DDUSTAGG_X86_64_V4=OFF.
#
# Usage: bench/cache_counts.sh [N=16384] [STEPS=100] BIN...
#   e.g. cmake -S . -B build-v3 -DCMAKE_BUILD_TYPE=Release -DDUSTAGG_X86_64_V4=OFF
#        cmake --build build-v3 -j2 --target dustagg
#        bash bench/cache_counts.sh 16384 100 build-v3/dustagg other-v3/dustagg
# The run: the benchmark network of N monomers (bench/make_networks.sh) in Morton order,
# stretched along x at 0.05 m/s, one thread. The model's caches: L1d 32 kB (8-way) and, as the
# last level, the 1 MB L2 of this machine's Skylake-SP core (its shared L3 behaves like memory
# here, docs/performance.md); no hardware prefetcher, so a miss in a sequential stream costs
# less in reality than a scattered one.
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-16384}; STEPS=${2:-100}; shift 2 || true
[ $# -ge 1 ] || { echo "usage: bench/cache_counts.sh [N] [STEPS] BIN..." >&2; exit 2; }
command -v valgrind >/dev/null || { echo "cache_counts: needs valgrind (apt-get install valgrind)" >&2; exit 2; }
XYZ=bench/data/agg$N.xyz
[ -f "$XYZ" ] || bash bench/make_networks.sh >/dev/null
W=out/cache_counts; mkdir -p $W
cat > $W/run.toml <<TOML
[particles]
file = "$(realpath "$XYZ")"
order = "spatial"
[integrator]
dt_tc = 0.09811353383083017
damping_kn = 0.01
[dynamics]
steps = $STEPS
boundary_speed = [0.05, 0, 0]
[output]
thermo_every = $STEPS
TOML
printf "%-40s %14s %14s %14s\n" "binary ($N monomers, $STEPS steps)" "instructions" "L1d misses" "L2 misses"
for bin in "$@"; do
  log=$W/$(basename "$(dirname "$bin")")_$(basename "$bin").log
  valgrind --tool=callgrind --cache-sim=yes --D1=32768,8,64 --LL=1048576,16,64 \
    --toggle-collect='dustagg::Simulation::step()' --callgrind-out-file=$W/callgrind.out \
    "$bin" run $W/run.toml -o $W/run --overwrite --threads 1 > /dev/null 2> "$log"
  # Events: Ir Dr Dw I1mr D1mr D1mw ILmr DLmr DLmw
  read -r ir _ _ _ d1r d1w _ dlr dlw < <(grep "Collected :" "$log" | sed 's/.*Collected : //')
  awk -v b="$bin" -v ps=$((N * STEPS)) -v ir="$ir" -v d1="$((d1r + d1w))" -v dl="$((dlr + dlw))" \
    'BEGIN { printf "%-40s %14.1f %14.2f %14.2f   per particle-step\n", b, ir / ps, d1 / ps, dl / ps }'
done
