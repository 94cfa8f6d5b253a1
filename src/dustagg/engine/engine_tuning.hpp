// How the engine computes a step: options that change its speed and never a bit of its
// results (each is held to the same bits by a test). The model itself is SimulationSettings.
#pragma once

#include <cstddef>

namespace dustagg {

struct EngineTuning {
  double skin_over_radius = 0.1;     // neighbour skin in units of the largest radius (the first build's)
  // The skin follows how fast the list runs out: at each rebuild it moves halfway (in ratio)
  // towards sqrt(K s / I), s the last skin over the largest radius and I the steps the last
  // list lasted, within [skin_over_radius / 2, 4 skin_over_radius]. With a list lasting s/v
  // steps, that skin minimises the cost per step of the builds, B v / s, plus that of the
  // pairs apart a skin of s lists, c s: K = B/c = 14 (N = 4096 on one core: a build B = 3.7
  // steps; each 0.1 of skin 2.6% more pass, c = 0.26). A fast compression then rebuilds less
  // often and a resting or slowly stretched aggregate carries fewer pairs apart
  // (docs/performance.md, "The skin"). Off: the skin stays skin_over_radius.
  bool adaptive_skin = true;
  // Evaluate bonded contacts with the plain composition of the contact-law functions instead
  // of the fused fast path (physics/contact_step.hpp); they agree to rounding. For tests.
  bool plain_contact_pass = false;
  // Step the bonded contacts that take the common path in SIMD batches
  // (physics/contact_step_batch.hpp; same bits as without). Off: one contact at a time. For tests.
  bool batch_contact_pass = true;
  // Unlike monomers (several species) in the batch too, each lane with its own pair's
  // constants (the per-lane batch). Off: their contacts one at a time. For tests and timing.
  bool batch_unlike_monomers = true;
  // Unlike monomers: the neighbour list holds each pair within its own range (radii plus the
  // largest delta_c plus the skin; neighbor/verlet_list.hpp) rather than within the largest
  // monomers'. Off: the largest range for every pair. For tests and timing.
  bool pair_ranges = true;
  // From this many monomers on, the contact pass prefetches the data of each pair's second
  // monomer (which lies anywhere ahead along the Morton curve) into L2, one batch chunk
  // ahead. Below it the data mostly fit in the caches and the prefetches cost more than they
  // save (0.97x at N = 4096, 1.01x at 16384, 1.07x at 32768, 1.11-1.13x at 65536;
  // bench/interleaved_ab.cpp). 0: always; SIZE_MAX: never.
  std::size_t prefetch_second_monomers_from = 16384;
  // Threads: at most OMP's count, and only as many as give each at least this many monomers.
  // A small system stepped by several threads spends its time in barriers (and on a shared
  // machine a descheduled thread stalls all others), so below 2 x this it runs on one.
  std::size_t min_particles_per_thread = 1024;
  // Move the threads' shares of the contact pass (and of the drift) towards their measured
  // speeds: on a virtual machine one vCPU can run 20% slower than the other, and an even
  // split waits for it. The split it picks depends on the clock, so it is not reproducible,
  // and need not be: any split gives the same bits.
  bool balance_threads = true;
  // On several threads, a step runs its drift, the contact pass and the gather of the shared
  // monomers in one parallel region, its parts meeting at barriers, instead of in two: a
  // region's start and end cost more than a barrier (bench/sync_costs.cpp). A step that
  // rebuilds the neighbour list leaves the region after the drift.
  bool one_region_per_step = true;
  // On several threads, a step whose displacements the last step's closing kick bounds within
  // the neighbour skin (Simulation's look-ahead) runs each thread's pass right after its own
  // drift, without the barrier between them. Off: the barrier in every step.
  bool pass_after_own_drift = true;
  // On several threads, the batches read another thread's monomers from a copy (the halo)
  // that their own thread writes after the drift, not from the particle arrays. Off: in place.
  bool halo_copy = true;
  // On several threads, each thread gathers the forces of its own shared monomers (phase 2),
  // whose data it writes next in the drift. Off: the shared monomers split evenly by count.
  bool owner_gathers = true;
  // On several threads (with the halo), a pair whose monomers belong to two threads is stepped
  // by both, each adding its forces to its own monomer only (from a copy of the contact's
  // state that each keeps), so that no monomer is shared: no force slots cross between the
  // cores and no gather follows the pass. Off: the earlier thread alone steps it and the
  // later one gathers its slots (phase 2).
  bool mirror_crossing_pairs = true;
  // On several threads, the halo entries are written with streaming stores, past the caches:
  // the other thread read their lines in the last pass, and an ordinary store must first take
  // each line back from its core, while the reader then takes them from memory
  // (docs/performance.md, "Where a two-thread step goes"). Where the two cores sit on
  // different dies that gains 1.013x (N = 4096) and 1.005x (16384); where they share one it
  // loses 0.964x and 0.974x. Off (the default): ordinary stores, the lines asked for ahead of
  // the fill.
  bool halo_streaming_stores = false;
  // Where every monomer has the same mass, moment of inertia and radius, the drift takes them
  // from registers rather than from per-monomer arrays. Off: always the arrays. For tests.
  bool uniform_monomer_drift = true;
  // A pair apart whose gap at the neighbour list's build exceeds how far any two monomers can
  // have closed since (Simulation::PassPlan::closed_since_build_m) is still apart: its
  // distance is not computed. Off: every pair apart is tested. For tests.
  bool skip_pairs_apart_by_their_gap = true;
};

}  // namespace dustagg
