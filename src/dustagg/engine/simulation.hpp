// The engine: particles in a periodic box, their contacts, and one velocity-Verlet step.
// Each step: half kick -> drift (positions, contact pointers) -> move the faces and remap
// crossings -> neighbour update -> contact law -> half kick. Protocols (dynamics,
// compression, stretching) are loops over step() that set the face speeds.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <atomic>
#include <stdexcept>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "dustagg/box/periodic_box.hpp"
#include "dustagg/core/thread_team.hpp"
#include "dustagg/neighbor/verlet_list.hpp"
#include "dustagg/physics/contact_law.hpp"
#include "dustagg/engine/contact_table.hpp"
#include "dustagg/engine/engine_tuning.hpp"
#include "dustagg/engine/step_timings.hpp"
#include "dustagg/physics/contact_step_batch.hpp"
#include "dustagg/physics/material.hpp"
#include "dustagg/state/energy_ledger.hpp"
#include "dustagg/state/particles.hpp"
#include "dustagg/state/simulation_state.hpp"

namespace dustagg {

// Thrown by step() when a monomer moves more than max_step_displacement_over_radius of its
// radius in one step, or a position or velocity stops being finite: the time step is too large
// for the forces, or the state blew up. The message names the step and the monomer.
class NumericalFault : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The model a simulation integrates: what changes its results.
struct SimulationSettings {
  physics::MaterialInputs material;  // material 0: every monomer's unless a mix names others
  // A mix: materials 1, 2, ... (Particles::material indexes them; at most 255). Each pair
  // takes its constants from its two monomers' materials and radii (docs/physics.md).
  std::vector<physics::MaterialInputs> other_materials;
  const physics::MaterialInputs& material_of(std::uint8_t k) const { return k == 0 ? material : other_materials.at(k - 1u); }
  // The material whose c_s,eff sets the protocols' speeds: material, or a mix's slowest.
  const physics::MaterialInputs& protocol_material() const { return physics::slowest_material(material, other_materials); }
  physics::TwistingModulus twisting = physics::TwistingModulus::Reduced;
  double dt_over_tc = 0.1;           // time step in units of t_c of the base material
  double damping_kn = 0.01;          // k_n of the normal dashpot (0 disables it)
  // Pairs closer than r1 + r2 + tol (tol = this times r1 + r2) are bonded when the run
  // starts: files written with 17 digits place touching monomers within rounding of contact.
  double initial_contact_tolerance = 1e-9;
  // Numerical guard: the largest displacement in one step, in units of the monomer radius.
  double max_step_displacement_over_radius = 0.1;
  // How the engine computes it; none of these changes a bit of any result (tests hold each
  // to the same bits).
  EngineTuning tuning;
};

// Symmetric 3x3 tensor stored as xx, yy, zz, xy, xz, yz.
using Sym3 = std::array<double, 6>;

class Simulation {
 public:
  Simulation(Particles particles, const PeriodicBox& box, const SimulationSettings& settings);
  // Continues from a saved state exactly: forces, contacts and ledger are taken as saved, not
  // re-evaluated, so the next step() is bit for bit the one the saved run would have taken.
  Simulation(const SimulationState& saved, const SimulationSettings& settings);

  SimulationState capture() const;

  void step();
  void run(std::uint64_t steps) { for (std::uint64_t s = 0; s < steps; ++s) step(); }

  // Changes the normal damping k_n from the next step on (e.g. to relax an aggregate).
  void set_damping_kn(double k_n);
  // Changes the time step from the next step on, between two steps (where the velocities are
  // whole-step ones: the next half kick then takes half of the new step).
  void set_dt_over_tc(double dt_over_tc) {
    settings_.dt_over_tc = dt_over_tc;
    dt_ = dt_over_tc * base_.t_c;
    lookahead_step_ = UINT64_MAX;
  }

  // Switches the options that never change a result (the SIMD batch, the prefetch, the
  // thread balancer, one region a step, the halo, the owners' gather, the mirrors, the halo's
  // streaming stores), so that they can be
  // timed against each other on one state (bench/interleaved_ab.cpp).
  void set_result_neutral_options(bool batch_contact_pass, std::size_t prefetch_second_monomers_from,
                                  bool balance_threads = EngineTuning{}.balance_threads,
                                  bool one_region_per_step = EngineTuning{}.one_region_per_step,
                                  bool halo_copy = EngineTuning{}.halo_copy,
                                  bool owner_gathers = EngineTuning{}.owner_gathers,
                                  bool pass_after_own_drift = EngineTuning{}.pass_after_own_drift,
                                  bool mirror_crossing_pairs = EngineTuning{}.mirror_crossing_pairs,
                                  bool halo_streaming_stores = EngineTuning{}.halo_streaming_stores) {
    settings_.tuning.batch_contact_pass = batch_contact_pass;
    settings_.tuning.prefetch_second_monomers_from = prefetch_second_monomers_from;
    settings_.tuning.balance_threads = balance_threads;
    settings_.tuning.one_region_per_step = one_region_per_step;
    settings_.tuning.halo_copy = halo_copy;
    settings_.tuning.owner_gathers = owner_gathers;
    settings_.tuning.pass_after_own_drift = pass_after_own_drift;
    if (settings_.tuning.mirror_crossing_pairs != mirror_crossing_pairs) owners_for_threads_ = 0;  // the ownership changes
    settings_.tuning.mirror_crossing_pairs = mirror_crossing_pairs;
    settings_.tuning.halo_streaming_stores = halo_streaming_stores;
  }

  // Sets dL/dt per axis [m/s]; each face then moves at half of it.
  void set_length_rate(const Vec3& rate) { box_.set_length_rate(rate); }

  const Particles& particles() const { return p_; }
  Particles& mutable_particles() {  // tests and protocols; call refresh() after edits
    kinetic_blocks_step_ = UINT64_MAX;  // the velocities may change
    lookahead_step_ = UINT64_MAX;       // and so may the next drift
    return p_;
  }
  const PeriodicBox& box() const { return box_; }
  const EnergyLedger& ledger() const { return ledger_; }
  const SimulationSettings& settings() const { return settings_; }
  const physics::PairConstants& pair_constants(std::uint16_t si, std::uint16_t sj) const {
    return pair_table_[si * n_species_ + sj];
  }
  // The pair that sets the time unit t_c (dt = dt_over_tc t_c): of the pairs of monomers
  // present, the one with the shortest contact time.
  const physics::PairConstants& base_constants() const { return base_; }
  double dt() const { return dt_; }
  double time() const { return time_; }
  std::uint64_t step_count() const { return step_; }

  // Re-evaluates forces after the particle arrays were edited (no time passes).
  void refresh();

  double translational_kinetic_energy() const;
  double rotational_kinetic_energy() const;
  double kinetic_energy() const { return translational_kinetic_energy() + rotational_kinetic_energy(); }
  double elastic_energy() const { return elastic_.total(); }
  const physics::ContactEnergy& elastic_energy_by_mode() const { return elastic_; }
  // kinetic + elastic + cumulative dissipation: constant in a fixed box, to integrator accuracy.
  double total_energy() const { return kinetic_energy() + elastic_energy() + ledger_.total(); }
  // Work the moving faces have done on the system [J]: through the pair forces across the
  // boundary, sum over pairs of F_on_1 . (k o dL/dt) for the image k the pair uses (integrated
  // by the trapezoid rule), plus the kinetic-energy jumps of the velocity remap at crossings.
  double boundary_work() const { return boundary_work_; }
  // total_energy() - boundary_work(): constant in a deforming box too, to integrator accuracy.
  double energy_balance() const { return total_energy() - boundary_work_; }
  // Sum over pairs of (x_i - x_j)_a f_ij,b (minimum image) [J].
  const Sym3& pair_virial() const { return virial_; }
  // Stress tensor, tension positive: -(sum m v_a v_b + pair virial)/V [Pa]; lab-frame velocities.
  Sym3 stress() const;
  double filling_factor() const;
  std::size_t contact_count() const;
  Vec3 linear_momentum() const;
  Vec3 angular_momentum() const;  // about the origin, orbital + spin (box-free clusters only)

  // Contact table: neighbour pairs, whether each is bonded, and its state.
  const std::vector<NeighborPair>& pairs() const { return neighbors_.pairs(); }
  const ContactTable& contacts() const { return contacts_; }
  // The threads' shares of the pairs as the contact pass splits them (share[t] of thread t,
  // summing to 1), empty while the split is the even one. set_thread_shares imposes a split
  // (tests: with balance_threads off, an odd split must not change a result); shares of
  // another length than the thread count are ignored, as is an empty vector (the even split).
  const std::vector<double>& thread_shares() const { return thread_share_; }
  void set_thread_shares(std::vector<double> shares);
  const VerletList& neighbor_list() const { return neighbors_; }
  // How many tests of a pair apart its gap at the list's build made unneeded, over every pass
  // (EngineTuning::skip_pairs_apart_by_their_gap).
  std::uint64_t pairs_apart_skipped() const { return pairs_apart_skipped_; }
  // The crossing pairs that both of their threads step (mirror_crossing_pairs), in the
  // ownership of the last pass; 0 on one thread.
  std::size_t mirrored_pairs() const { return mirrors_assigned_ ? mirror_k_.size() : 0; }
  // Wall-clock time by part of the step, over every step() this object took (step_timings.hpp).
  const StepTimings& timings() const { return timings_; }
  // Clock readings at each part of each thread's step (StepTimeline), from now on (cleared)
  // or no more. For benchmarks: they cost about 0.5 us a step.
  void time_thread_phases(bool on) {
    time_phases_ = on;
    timeline_ = StepTimeline{};
  }
  const StepTimeline& timeline() const { return timeline_; }

 private:
  [[noreturn]] void report_fault() const;
  int thread_count() const;  // the threads a step uses (see min_particles_per_thread)
  Sym3 kinetic_tensor() const;  // sum_i m_i v_i v_i [J], in a fixed order on any thread count
  Sym3 kinetic_of_block(std::size_t b) const;  // the sum over the monomers of block b
  // The kinetic tensor's blocks as the last step's threads summed them (valid at step
  // kinetic_blocks_step_), and the step at which the stress was last read.
  std::vector<Sym3> kinetic_blocks_;
  std::uint64_t kinetic_blocks_step_ = UINT64_MAX;
  mutable std::uint64_t stress_read_at_step_ = UINT64_MAX;
  void setup_species_and_neighbors();
  void rebuild_neighbors();
  void adapt_skin();
  double max_radius_ = 0.0;             // the largest monomer's radius: the skin's unit
  std::uint64_t last_build_step_ = 0;  // the step of the neighbour list's last build
  // 1/m, 1/I and the solid volume, from the particle arrays (at setup and in refresh()).
  void update_per_particle_constants();
  // Forces, torques, energies and the virial at the current positions; with kick_dt != 0,
  // then v += F kick_dt / m and omega += T kick_dt / I (the integrator's closing half kick).
  // forces_zeroed: every force and torque is zero already (the drift zeroes them).
  // timed_from >= 0: a step's pass, which started at that omp_get_wtime(): timed into timings_.
  void compute_forces(double dt_drift, bool initial, double kick_dt = 0.0, bool forces_zeroed = false, double timed_from = -1.0,
                      double closed_since_build_m = std::numeric_limits<double>::infinity());
  // compute_forces in its parts, so that a step can run them inside one parallel region with
  // its drift: the serial set-up (the balancer, the ownership, the scratch), phase 1 for the
  // blocks of thread t, phase 2 for one member of the team, both for one member of a team
  // inside a region, and the timings with phase 3.
  struct PassPlan {
    int threads = 1;
    bool balance = false, timed = false, time_threads = false, any_shared = false, use_batch = false;
    bool use_halo = false, owner_gathers = false;
    bool initial = false, forces_zeroed = false;
    double dt_drift = 0.0, kick_dt = 0.0;
    bool after_own_drift = false;  // each thread's pass follows its own drift without a barrier (set by step())
    std::uint64_t serial = 0;      // the pass's number (pass_serial_)
    // At most how far any pair has closed since the list's build (VerletList::
    // closing_since_build, widened by a rounding margin): a pair apart whose gap at the build
    // (pair_gap_m_) exceeds it is still apart. Infinity: every pair apart is tested.
    double closed_since_build_m = std::numeric_limits<double>::infinity();
    bool mirrors = false;  // each thread steps the crossing pairs of its monomers first (mirror_crossing_pairs)
  };
  PassPlan plan_pass(double dt_drift, bool initial, double kick_dt, bool forces_zeroed, bool timed);
  void pass_blocks_of(const PassPlan& plan, int t);
  // Thread t's mirrors: the crossing pairs whose second monomer is its own, stepped again from
  // its copy of their states, each adding its force and torque to that monomer only.
  void pass_mirrors_of(const PassPlan& plan, int t);
  void gather_shared(const PassPlan& plan, int member, int team);
  // The largest |v|^2 of the next drift's velocities v a closing kick leaves, and whether every
  // v and omega is finite. Kept as bit patterns: a square is never negative, and the bits of
  // non-negative doubles order as unsigned integers do, with inf and NaN above every finite
  // value, so one integer max holds both (and a NaN cannot slip past it, as it does a
  // comparison of doubles).
  struct NextDriftSpeeds {
    std::uint64_t v2_bits = 0, omega2_bits = 0;
    void add(const Vec3& v, const Vec3& omega) {
      v2_bits = std::max(v2_bits, std::bit_cast<std::uint64_t>(norm2(v)));
      omega2_bits = std::max(omega2_bits, std::bit_cast<std::uint64_t>(norm2(omega)));
    }
    // NaN where any was not finite (the look-ahead then refuses).
    double max_v2() const {
      constexpr std::uint64_t kInf = std::bit_cast<std::uint64_t>(std::numeric_limits<double>::infinity());
      return v2_bits >= kInf || omega2_bits >= kInf ? std::numeric_limits<double>::quiet_NaN() : std::bit_cast<double>(v2_bits);
    }
  };
  void gather_shared_range(const PassPlan& plan, std::size_t s_first, std::size_t s_last, NextDriftSpeeds& max_v2);
  void close_block(const PassPlan& plan, std::size_t b, bool look_ahead, NextDriftSpeeds& next_speeds);
  void fill_halo_of(int t);
  // Thread t's halo entries as its coming drift will leave them (the same kick, drift and
  // remap, in the same operations: the same bits), written before that drift, so that the
  // other threads' passes need not wait for the whole of it.
  void fill_halo_ahead_of(int t, double half_dt, double dt);
  void prefetch_halo_of(int t) const;  // asks for thread t's halo lines, to write, ahead of its fill (ordinary stores)
  // Phases 1 and 2 in a region (and first the halo, unless the caller filled it before a barrier).
  void pass_in_team(const PassPlan& plan, int member, int team, double& t_gather, bool halo_filled = false);
  void end_pass(const PassPlan& plan, double timed_from, double t_gather, double t_end);

  Particles p_;
  PeriodicBox box_;
  SimulationSettings settings_;
  std::uint16_t n_species_ = 0;
  std::vector<physics::PairConstants> pair_table_;
  std::vector<double> damping_table_;  // k_n m_eff/t_c per species pair [kg/s]
  physics::PairConstants base_;
  double dt_ = 0.0, time_ = 0.0;
  std::uint64_t step_ = 0;

  std::vector<double> inv_mass_, inv_inertia_;  // 1/m, 1/I per particle: the kicks multiply
  bool uniform_ = false;  // every monomer has the same 1/m, 1/I and radius (and uniform_monomer_drift is on)
  double min_radius_ = 0.0;  // the smallest monomer's [m]: the step's displacement limit is in its units
  double solid_volume_ = 0.0;  // sum of 4/3 pi r^3 [m^3]: filling_factor() runs every step

  VerletList neighbors_;
  ContactTable contacts_;  // parallel to neighbors_.pairs()
  ContactTable previous_contacts_;  // parallel to neighbors_.previous_pairs(): the carry-over's source

  EnergyLedger ledger_;
  physics::ContactEnergy elastic_;
  Sym3 virial_{};
  double boundary_work_ = 0.0, boundary_power_ = 0.0;
  StepTimings timings_;
  bool time_phases_ = false;
  StepTimeline timeline_;
  struct alignas(64) ThreadClock {  // one thread's number, a cache line each: no thread writes another's line
    double s = 0.0;
  };
  std::vector<ThreadClock> pass_busy_s_;  // this pass: each thread's busy seconds
  std::vector<double> remap_kinetic_;  // per particle, this step's kinetic jump at a crossing
  std::vector<double> drift_disp2_;  // per particle, this step: |x - x_build|^2 [m^2], or -1 if it needs the remap or an image shift
  std::vector<Vec3> no_list_ref_;         // zeros: the drift's reference when the list is not sized
  struct alignas(64) DriftPart {  // one thread's part of the drift's checks (a cache line each)
    int bad = 0;
    int crossed = 0;
    double max_disp2 = 0.0;
    double pass_began_s = 0.0;  // when its pass began (the pass's timing starts at the earliest)
  };
  std::vector<DriftPart> drift_parts_;  // one per thread, for the step's region

  // The look-ahead that lets a step's pass follow each thread's own drift without a barrier
  // (step()): the neighbour list's test needs every monomer's displacement after the drift,
  // which no thread knows before all have drifted, but the closing half kick of the step
  // before knows every next drift's step, dt |v + F dt/(2m)|. With the largest displacement
  // since the build after that step, their sum bounds the next (the triangle inequality):
  // where the bound stays within the skin the list needs no rebuild, and the step's threads
  // go from drift to pass, each waiting only for the halo entries it reads.
  std::uint64_t lookahead_step_ = UINT64_MAX;  // the step the look-ahead is for (UINT64_MAX: none)
  double lookahead_kick_dt_ = 0.0;             // the closing kick's dt/2 it assumed
  double lookahead_max_v2_ = 0.0;              // max |v + F kick_dt/m|^2 over the monomers [m^2/s^2]
  double last_max_disp2_ = 0.0;                // max |x - x_build|^2 after the last drift [m^2]
  struct alignas(64) ThreadMax {  // one thread's part of lookahead_max_v2_ (a cache line each)
    double v2 = 0.0;
    std::uint64_t pass = 0;  // the pass it is from (PassPlan::serial): older parts are left out
  };
  std::vector<ThreadMax> pass_max_v2_, gather_max_v2_;  // by the pass's thread, by the gather's member
  std::vector<ThreadClock> drift_began_s_;  // per thread, in a step without the barrier: omp_get_wtime() as its drift began
  // Per thread: the step whose halo entries it has written ahead (release; the readers acquire).
  struct alignas(64) HaloReady {
    std::atomic<std::uint64_t> step{UINT64_MAX};
    HaloReady() = default;
    HaloReady(const HaloReady& o) : step(o.step.load(std::memory_order_relaxed)) {}
    HaloReady& operator=(const HaloReady& o) {
      step.store(o.step.load(std::memory_order_relaxed), std::memory_order_relaxed);
      return *this;
    }
  };
  std::vector<HaloReady> halo_ready_;

  // The contact pass runs in phases so that results do not depend on the thread count:
  // (1) each thread takes a contiguous range of blocks of pairs: a pair adds its forces
  // directly into the particles no other thread touches and into its own slot where a
  // particle is shared between threads, and each block sums its pairs' energies, losses and
  // virial in pair order; (2) every shared particle sums the slots of its pairs in pair
  // order; either way a particle receives the one-thread sum in the one-thread order (with
  // mirrors nothing is shared and (2) does not run: the thread of a crossing pair's second
  // particle steps the pair again, first in its pass, for that particle);
  // (3) one thread sums the block sums in block order. A block holds the pairs whose first particle lies in a fixed range of
  // kParticleBlock particles: never set by the threads, and not by the neighbour list's
  // extra (far) pairs either, which add nothing, so a restart that rebuilds the list
  // reproduces the sums bit for bit.
  static constexpr std::size_t kParticleBlock = 256;
  // How many pairs ahead the contact pass prefetches the second monomer's data: one batch chunk.
  static constexpr std::size_t kPrefetchAhead = physics::BondedBatch::kCapacity;
  std::vector<std::uint32_t> block_begin_;  // first pair of each block, plus the end
  struct BlockSums {
    EnergyLedger lost;
    physics::ContactEnergy energy;
    Sym3 virial{};
    double boundary_power = 0.0;
    std::uint64_t apart_skipped = 0;  // pairs apart whose gap left them untested
  };
  std::vector<BlockSums> block_sums_;
  // Per pair of the list: its distance at the build less the distance at which it touches
  // (r_i + r_j) [m]; negative for pairs that touched. Read for pairs apart only.
  std::vector<double> pair_gap_m_;
  std::uint64_t pairs_apart_skipped_ = 0;  // pair tests the gaps made unneeded, over every pass
  // The closing bound of a pass after a drift whose largest displacement since the build is
  // sqrt(max_disp2): VerletList::closing_since_build, widened for rounding (infinity when off).
  double closed_since_build(double max_disp2) const;
  struct PairOutcome {  // what evaluate_pair() finds for one pair
    Vec3 r12;
    physics::ContactForces forces;
    EnergyLedger lost;
    double boundary_power = 0.0;  // F_on_1 . (k o dL/dt) of a pair across the boundary [W]
  };
  // A run of pairs and their states: the list's pairs with the contact table (the pass), or a
  // thread's mirrors with its copy of their states. Entry q is pairs[q], its state table[q].
  // Second monomers from `remote_from` on belong to later threads, and a mirror's first monomer
  // to an earlier one: their position, velocity and spin are read from the halo (the same
  // values; UINT32_MAX and false: in place).
  struct PairRun {
    const NeighborPair* pairs;
    ContactTable* table;
    std::uint32_t remote_from = UINT32_MAX;
    bool first_from_halo = false;
  };
  PairRun list_run(std::uint32_t remote_from) { return {neighbors_.pairs().data(), &contacts_, remote_from, false}; }
  // kMirror: the run is a thread's mirrors (first_from_halo), a template argument so that the
  // pass's own loops carry no test for it.
  template <bool kMirror>
  bool apart(const PairRun& run, std::size_t q, bool initial) const;
  bool evaluate_pair(const PairRun& run, std::size_t q, double dt_drift, bool initial, PairOutcome& out);
  // Where a pair of a chunk takes its part of the sums from: a batch's lane, the rolling-slip
  // batch's, nothing (apart), or evaluate_pair with forces or with losses only.
  enum class LaneSource : std::uint8_t { kBatch, kSlips, kApart, kOneActive, kOneLossesOnly };
  // The batch path: the pairs of [k_first, k_last) go into `batch`, pair k in lane k - k_first
  // (a contact where the pair is bonded), and are stepped together, their states in the
  // table in place; the batch takes the minimum image (its lanes' shifts sx, sy, sz).
  // Contacts whose one event is a rolling slip go into `slips` (slip_lane_of[lane] is their
  // lane there) and are stepped through it together.
  template <bool kMirror>
  void step_batch(const PairRun& run, std::size_t k_first, std::size_t k_last, double dt_drift, physics::BondedBatch& batch,
                  physics::BondedBatch& slips, int* slip_lane_of);
  double boundary_power_of(const Vec3& force_on_1, const std::array<int, 3>& shift) const;
  std::vector<physics::BondedBatch> batches_;  // two per thread: the common path, the rolling slips
  struct PairWork {  // a pair's force slot, for the gather of phase 2 (several threads)
    Vec3 force_on_1, torque_on_1, torque_on_2;
    std::uint8_t active = 0;  // bonded after this evaluation: contributes forces
  };
  struct PairRef { std::uint32_t slot; std::uint8_t first; };  // the pair's slot; the particle is its i (first) or its j
  std::vector<PairWork> work_;  // the slots, in the order of slot_pairs_
  // The pairs of each shared particle, in pair order (CSR over shared_particles_), with the
  // ownership.
  std::vector<std::uint32_t> shared_pairs_start_;
  std::vector<PairRef> shared_pairs_;
  // Ownership for the thread count in use (assign_owners): thread t evaluates the pairs of
  // blocks [owned_blocks_[t], owned_blocks_[t + 1]); shared particles gather from slots.
  // The split is even in blocks until the balancer (balance_threads) or set_thread_shares
  // gives shares of the pairs; then thread t takes the blocks that hold its share.
  void assign_owners(int threads);
  std::vector<std::size_t> split_blocks(int threads) const;  // the first block of each thread, plus the end
  // The blocks [first, last) that thread t of a team of nt takes outside the contact pass (the
  // drift, the stress's kinetic sum): the pass's own split where it is current for this team,
  // so that each thread works on the monomers its closing half kick wrote, else an even split
  // in blocks. Any split gives the same bits.
  std::pair<std::size_t, std::size_t> blocks_of_thread(std::size_t t, std::size_t nt) const;
  int owners_for_threads_ = 0;  // 0: to be assigned
  std::vector<std::size_t> owned_blocks_;
  std::vector<double> thread_share_;
  // The balancer (balance_threads): every kBalanceEvery passes the shares move halfway to the
  // threads' measured speeds in phase 1.
  void balance_threads(int threads);
  static constexpr int kBalanceEvery = 16;
  struct alignas(64) ThreadBalance {  // what thread t leaves for the balancer (its own cache lines)
    std::array<double, kBalanceEvery> speed{};  // [pass]: its pairs per second in phase 1
    std::size_t pairs = 0;                     // its pairs in the last pass
  };
  std::vector<ThreadBalance> balance_parts_;
  std::uint64_t pass_serial_ = 0;
  int passes_since_balance_ = 0;
  std::vector<std::uint8_t> shared_;
  std::vector<std::uint32_t> shared_particles_;
  std::vector<std::uint32_t> shared_index_;  // a shared particle's place in shared_particles_, plus one
  std::vector<std::size_t> shared_of_thread_;  // thread t's shared particles begin at shared_particles_[shared_of_thread_[t]]
  // The halo: a copy of each shared particle's position, velocity and spin (in the order of
  // shared_particles_, which with mirrors lists both particles of every crossing pair),
  // written by its own thread after the drift, from which the other threads' batches read it. Read in place, a shared particle's data share cache lines with
  // its neighbours along the curve, which its own thread writes in the same pass (their
  // closing kicks) and in the next drift: every such line crossed between the cores, at
  // 0.2-0.5 us each on a virtual machine whose vCPUs sit on different dies.
  struct HaloEntry {  // nine doubles, written as such (stream_nine in contact_pass.cpp)
    Vec3 x, v, omega;
  };
  static_assert(sizeof(HaloEntry) == 9 * sizeof(double), "a halo entry is nine consecutive doubles");
  std::vector<HaloEntry> halo_;
  // Monomer j's halo entry when j >= remote_from (a later thread's), else null: read in place.
  const HaloEntry* halo_of(std::uint32_t j, std::uint32_t remote_from) const {
    return j >= remote_from ? &halo_[shared_index_[j] - 1] : nullptr;
  }
  // A pair's first monomer's halo entry where the run reads it from the halo (a mirror's), else null.
  const HaloEntry* first_halo_of(const PairRun& run, std::uint32_t i) const {
    return run.first_from_halo ? &halo_[shared_index_[i] - 1] : nullptr;
  }
  // The pairs with a slot, thread by thread in pair order: thread t's are
  // slot_pairs_[slot_pairs_of_thread_[t], slot_pairs_of_thread_[t + 1]).
  std::vector<std::uint32_t> slot_pairs_;
  std::vector<std::size_t> slot_pairs_of_thread_;
  // The mirrors (mirror_crossing_pairs), thread by thread in pair order: thread t's are
  // [mirrors_of_thread_[t], mirrors_of_thread_[t + 1]) of mirror_pairs_ (the pairs),
  // mirror_k_ (their places in the list) and mirror_contacts_ (the thread's copy of their
  // states, taken from the table where the ownership is assigned, then stepped as the table is).
  std::vector<NeighborPair> mirror_pairs_;
  std::vector<std::uint32_t> mirror_k_;
  ContactTable mirror_contacts_;
  std::vector<std::size_t> mirrors_of_thread_;
  bool mirrors_assigned_ = false;  // the ownership has mirrors (then no particle is shared)
  void assign_mirrors(int threads, const std::vector<int>& owner_of);
};

}  // namespace dustagg
