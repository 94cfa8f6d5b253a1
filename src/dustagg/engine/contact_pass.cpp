// The contact pass: one pass over the neighbour pairs per step that steps every contact,
// forms new ones, and sums forces, torques, energies, losses, the virial and the boundary
// power, with results that do not depend on the thread count (ARCHITECTURE.md, "The
// contact table" and "Threads").
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <omp.h>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "dustagg/core/prefix_sum.hpp"
#include "dustagg/engine/simulation.hpp"
#include "dustagg/physics/contact_step.hpp"
#include "dustagg/physics/jkr.hpp"

namespace dustagg {

using physics::ContactState;
using physics::PairConstants;
using physics::PairGeometry;

// What a pass that does not look ahead leaves for the look-ahead's speed: none (step() then
// keeps the barrier).
constexpr double kNoLookAhead = std::numeric_limits<double>::quiet_NaN();

namespace {

// The closing half kick of monomers [i_first, i_last), none of them shared with another
// thread, in a loop of its own over restrict pointers: in the pass's loop the compiler
// reloads every array's address after each store (they might alias the Simulation), and the
// kick cost 6% of a step (docs/performance.md). kUniform: every monomer has 1/m = inv_mass[0]
// and 1/I = inv_inertia[0], taken from registers (the same values, so the same bits).
template <bool kUniform>
[[gnu::noinline]] void closing_half_kick(std::size_t i_first, std::size_t i_last, double kick_dt, Particles& p,
                                         const double* __restrict inv_mass, const double* __restrict inv_inertia) {
  Vec3* __restrict v = p.v.data();
  Vec3* __restrict omega = p.omega.data();
  const Vec3* __restrict force = p.force.data();
  const Vec3* __restrict torque = p.torque.data();
  const double same_kick = kick_dt * inv_mass[0], same_spin_kick = kick_dt * inv_inertia[0];
#pragma GCC ivdep
  for (std::size_t i = i_first; i < i_last; ++i) {
    v[i] += force[i] * (kUniform ? same_kick : kick_dt * inv_mass[i]);
    omega[i] += torque[i] * (kUniform ? same_spin_kick : kick_dt * inv_inertia[i]);
  }
}

// The same kick where the look-ahead (step()) needs the speeds of the next drift: after the
// kick, the largest |v + F dt/2m|^2 and |omega + T dt/2I|^2 of the monomers, kept as the
// largest of their bits (NextDriftSpeeds: for non-negative doubles the order of the bits is
// the order of the values, and a NaN or an infinity lies above every finite value). Written
// in the pass's loop the same work took four times the plain kick's time per monomer.
template <bool kUniform>
[[gnu::noinline]] void closing_half_kick_ahead(std::size_t i_first, std::size_t i_last, double kick_dt, Particles& p,
                                               const double* __restrict inv_mass, const double* __restrict inv_inertia,
                                               std::uint64_t& v2_bits, std::uint64_t& omega2_bits) {
  Vec3* __restrict v = p.v.data();
  Vec3* __restrict omega = p.omega.data();
  const Vec3* __restrict force = p.force.data();
  const Vec3* __restrict torque = p.torque.data();
  const double same_kick = kick_dt * inv_mass[0], same_spin_kick = kick_dt * inv_inertia[0];
  std::uint64_t v2_max = v2_bits, omega2_max = omega2_bits;
#pragma GCC ivdep
  for (std::size_t i = i_first; i < i_last; ++i) {
    const Vec3 kick = force[i] * (kUniform ? same_kick : kick_dt * inv_mass[i]);
    const Vec3 spin_kick = torque[i] * (kUniform ? same_spin_kick : kick_dt * inv_inertia[i]);
    v[i] += kick;  // in place, component by component: GCC vectorises this, not a store of a Vec3 copy
    omega[i] += spin_kick;
    v2_max = std::max(v2_max, std::bit_cast<std::uint64_t>(norm2(v[i] + kick)));
    omega2_max = std::max(omega2_max, std::bit_cast<std::uint64_t>(norm2(omega[i] + spin_kick)));
  }
  v2_bits = v2_max;
  omega2_bits = omega2_max;
}

}  // namespace

// Whether pair q of the run, not bonded, lies beyond the distance at which it forms a contact
// (its radii, with the set-up's tolerance in an initial pass): then it adds nothing to the pass.
// A monomer of another thread's is read from the halo: its line in place is the one its own
// thread writes in the next drift, and a read here would pull it across the cores.
template <bool kMirror>
inline bool Simulation::apart(const PairRun& run, std::size_t q, bool initial) const {
  const NeighborPair& pr = run.pairs[q];
  const double reach = (p_.radius[pr.i] + p_.radius[pr.j]) * (1.0 + (initial ? settings_.initial_contact_tolerance : 0.0));
  const HaloEntry* h1 = kMirror ? first_halo_of(run, pr.i) : nullptr;
  const HaloEntry* h2 = halo_of(pr.j, run.remote_from);
  return norm2(box_.minimum_image((h1 ? h1->x : p_.x[pr.i]) - (h2 ? h2->x : p_.x[pr.j])).dr) > reach * reach;
}

// One pair: rotate the pointers of a bonded pair over the drift, break, clamp, form, and
// evaluate its forces. Returns true when the pair contributes forces; `out.lost` is always set.
// Not inlined into the pass: its summation loop then holds no call (contact_pass's chunks).
[[gnu::noinline]] bool Simulation::evaluate_pair(const PairRun& run, std::size_t q, double dt_drift, bool initial,
                                                 PairOutcome& out) {
  out.lost = {};
  const NeighborPair& pr = run.pairs[q];
  ContactTable& contacts = *run.table;
  const std::uint32_t i = pr.i, j = pr.j;
  // Most listed pairs are apart and stay apart: one comparison settles them.
  const bool bonded = contacts.bonded(q);
  if (!bonded && (run.first_from_halo ? apart<true>(run, q, initial) : apart<false>(run, q, initial))) return false;
  const HaloEntry* h1 = first_halo_of(run, i);
  const HaloEntry* h = halo_of(j, run.remote_from);
  const Vec3& x_i = h1 ? h1->x : p_.x[i];
  const Vec3& v_i = h1 ? h1->v : p_.v[i];
  const Vec3& omega_i = h1 ? h1->omega : p_.omega[i];
  const Vec3& x_j = h ? h->x : p_.x[j];
  const Vec3& v_j = h ? h->v : p_.v[j];
  const Vec3& omega_j = h ? h->omega : p_.omega[j];
  const ImageVector im = box_.minimum_image(x_i - x_j);
  const std::size_t table = p_.species[i] * n_species_ + p_.species[j];
  const PairConstants& pc = pair_table_[table];
  const PairGeometry g{im.dr, box_.image_velocity(v_i - v_j, im.shift), p_.radius[i], p_.radius[j]};
  ContactState s = contacts.state(q);  // stored back below wherever the pair stays or becomes a contact
  out.r12 = g.r12;
  out.boundary_power = 0.0;
  const bool across = (im.shift[0] | im.shift[1] | im.shift[2]) != 0;
  auto boundary_power = [&](const Vec3& f) { return boundary_power_of(f, im.shift); };

  if (bonded && !settings_.tuning.plain_contact_pass) {
    // The fast path: the whole step of the contact in one pass (contact_step.hpp).
    const physics::BondedStep r =
        physics::step_bonded_contact(pc, damping_table_[table], g, omega_i, omega_j, dt_drift, s);
    out.lost.sliding = r.loss.sliding;
    out.lost.rolling = r.loss.rolling;
    out.lost.twisting = r.loss.twisting;
    if (r.broken) {
      out.lost.normal = r.normal_loss;
      out.lost.normal_breaking = r.normal_loss;
      out.lost.contacts_broken = 1.0;
      contacts.set_bonded(q, false);
      return false;
    }
    contacts.set_state(q, s);
    out.forces = r.forces;
    out.lost.damping = r.forces.damping_power * dt_drift;
    if (across) out.boundary_power = boundary_power(out.forces.force_on_1);
    return true;
  }

  // The plain path: the pure functions of contact_law.hpp one after another (also how every
  // contact forms).
  const double dist = norm(g.r12);
  const double delta = g.r1 + g.r2 - dist;
  if (bonded) {
    physics::advance_contact_state(s, omega_i, omega_j, physics::midstep_normal(g, dt_drift), dt_drift);
    if (physics::is_broken(pc, delta)) {
      // Breaking releases what the contact held: the JKR energy at the breaking point (the
      // last point of the branch) and whatever the springs stored.
      const physics::ContactEnergy springs = physics::spring_energy(pc, g, s);
      out.lost.normal = pc.F_c * pc.delta_c * physics::jkr::energy_over_Fc_deltac(physics::jkr::kXBreak);
      out.lost.normal_breaking = out.lost.normal;
      out.lost.contacts_broken = 1.0;
      out.lost.sliding = springs.sliding;
      out.lost.rolling = springs.rolling;
      out.lost.twisting = springs.twisting;
      contacts.set_bonded(q, false);
      return false;
    }
    const physics::InelasticLoss loss = physics::apply_inelastic_clamps(pc, g, s);
    out.lost.sliding = loss.sliding;
    out.lost.rolling = loss.rolling;
    out.lost.twisting = loss.twisting;
  } else {
    const double tolerance = initial ? settings_.initial_contact_tolerance * (g.r1 + g.r2) : 0.0;
    if (delta < -tolerance) return false;
    // Forming: the JKR energy drops from 0 (apart) to U(delta) < 0 with no change of kinetic
    // energy; the drop is the snap-in loss.
    s = physics::new_contact_state(g.r12 / dist);
    contacts.set_bonded(q, true);
    out.lost.normal = -physics::jkr_normal_energy(pc, std::max(delta, -pc.delta_c));
    out.lost.contacts_formed = 1.0;
  }
  out.forces = physics::contact_forces(pc, damping_table_[table], g, s);  // updates the JKR warm start
  contacts.set_state(q, s);
  out.lost.damping = out.forces.damping_power * dt_drift;
  if (across) out.boundary_power = boundary_power(out.forces.force_on_1);
  return true;
}

// Thread t owns the particles of a contiguous range of blocks: an even split in blocks, or
// the blocks that hold its share of the pairs. Any split gives the same bits.
std::vector<std::size_t> Simulation::split_blocks(int threads) const {
  const std::size_t nblocks = block_begin_.size() - 1;
  const std::size_t nt = static_cast<std::size_t>(threads);
  std::vector<std::size_t> first_block(nt + 1, 0);
  if (thread_share_.size() != nt) {  // the even split in blocks
    for (std::size_t t = 0; t <= nt; ++t) first_block[t] = nblocks * t / nt;
    return first_block;
  }
  // Thread t ends at the block boundary nearest to where its cumulative share of the pairs
  // ends (never before the previous thread's end).
  const double total = static_cast<double>(block_begin_[nblocks]);
  double cumulative = 0.0;
  for (std::size_t t = 1; t < nt; ++t) {
    cumulative += thread_share_[t - 1];
    const double target = cumulative * total;
    std::size_t b = first_block[t - 1];
    while (b < nblocks && static_cast<double>(block_begin_[b + 1]) <= target) ++b;
    if (b < nblocks && target - static_cast<double>(block_begin_[b]) > static_cast<double>(block_begin_[b + 1]) - target) ++b;
    first_block[t] = b;
  }
  first_block[nt] = nblocks;
  return first_block;
}

// Which particles need the slot gather on `threads` threads. Thread t evaluates the pairs
// whose first particle it owns; a particle is "shared" when some pair whose first particle
// belongs to another thread also touches it. Every other particle receives all its pairs
// from its own thread, in pair order.
// With mirrors (mirror_crossing_pairs) nothing is shared: the thread of a crossing pair's
// second monomer steps the pair again, first in its pass, so that this monomer too receives
// all its pairs from its own thread in pair order (its crossing pairs come first in the list);
// both monomers of a crossing pair get halo entries, for the other thread's reads.
void Simulation::assign_owners(int threads) {
  const std::size_t n = p_.size();
  owners_for_threads_ = threads;
  owned_blocks_ = split_blocks(threads);
  auto owner = [&](std::size_t particle) {
    const std::size_t b = particle / kParticleBlock;
    int t = 0;
    while (owned_blocks_[static_cast<std::size_t>(t) + 1] <= b) ++t;
    return t;
  };
  std::vector<int> owner_of(n);
  for (std::size_t i = 0; i < n; ++i) owner_of[i] = owner(i);
  shared_.assign(n, 0);
  shared_particles_.clear();
  const auto& pairs = neighbors_.pairs();
  mirrors_assigned_ = threads > 1 && settings_.tuning.mirror_crossing_pairs && settings_.tuning.halo_copy;
  std::vector<std::uint8_t> in_halo(mirrors_assigned_ ? n : 0, 0);
  for (const NeighborPair& pr : pairs)
    if (owner_of[pr.i] != owner_of[pr.j]) {
      if (mirrors_assigned_) in_halo[pr.i] = in_halo[pr.j] = 1;
      else shared_[pr.j] = 1;
    }
  const std::vector<std::uint8_t>& has_entry = mirrors_assigned_ ? in_halo : shared_;
  // Where each shared particle (with mirrors: each with a halo entry) is in shared_particles_, plus one.
  shared_index_.resize(n);
  std::uint32_t count = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (has_entry[i]) {
      shared_particles_.push_back(static_cast<std::uint32_t>(i));
      shared_index_[i] = ++count;
    }
  // Each thread's shared particles: shared_particles_[shared_of_thread_[t], shared_of_thread_[t + 1]).
  shared_of_thread_.assign(static_cast<std::size_t>(threads) + 1, 0);
  for (int t = 0; t <= threads; ++t) {
    const std::uint32_t first = static_cast<std::uint32_t>(std::min(owned_blocks_[static_cast<std::size_t>(t)] * kParticleBlock, n));
    shared_of_thread_[static_cast<std::size_t>(t)] = static_cast<std::size_t>(
        std::lower_bound(shared_particles_.begin(), shared_particles_.end(), first) - shared_particles_.begin());
  }
  halo_.resize(shared_particles_.size());
  assign_mirrors(threads, owner_of);
  // Each thread's pairs with a slot, in pair order: a pair's slot is work_[its place here],
  // so that the slots one core writes and the other reads lie in as few lines as they fill
  // (slots by pair index spread them over a line each).
  slot_pairs_.clear();
  slot_pairs_of_thread_.assign(static_cast<std::size_t>(threads) + 1, 0);
  for (int t = 0; t < threads; ++t) {
    for (std::size_t k = block_begin_[owned_blocks_[static_cast<std::size_t>(t)]];
         k < block_begin_[owned_blocks_[static_cast<std::size_t>(t) + 1]]; ++k)
      if (shared_[pairs[k].i] || shared_[pairs[k].j]) slot_pairs_.push_back(static_cast<std::uint32_t>(k));
    slot_pairs_of_thread_[static_cast<std::size_t>(t) + 1] = slot_pairs_.size();
  }
  // For phase 2, each shared particle's pairs in pair order (a CSR over shared_particles_),
  // and slots for the pairs' forces. One thread shares nothing and needs neither.
  shared_pairs_start_.assign(shared_particles_.size() + 1, 0);
  shared_pairs_.clear();
  if (shared_particles_.empty() || mirrors_assigned_) return;
  work_.resize(slot_pairs_.size());
  std::vector<std::uint32_t> slot_of_pair(pairs.size(), UINT32_MAX);
  for (std::size_t w = 0; w < slot_pairs_.size(); ++w) slot_of_pair[slot_pairs_[w]] = static_cast<std::uint32_t>(w);
  for (const NeighborPair& pr : pairs) {
    if (shared_[pr.i]) ++shared_pairs_start_[shared_index_[pr.i]];
    if (shared_[pr.j]) ++shared_pairs_start_[shared_index_[pr.j]];
  }
  prefix_sum(shared_pairs_start_);
  shared_pairs_.resize(shared_pairs_start_.back());
  std::vector<std::uint32_t> fill(shared_pairs_start_.begin(), shared_pairs_start_.end() - 1);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (shared_[pairs[k].i]) shared_pairs_[fill[shared_index_[pairs[k].i] - 1]++] = {slot_of_pair[k], 1};
    if (shared_[pairs[k].j]) shared_pairs_[fill[shared_index_[pairs[k].j] - 1]++] = {slot_of_pair[k], 0};
  }
}

// Thread t's mirrors, in pair order, with their states copied from the table (the copy is
// then stepped in every pass as the table is, from the same values: it stays the same).
void Simulation::assign_mirrors(int threads, const std::vector<int>& owner_of) {
  const auto& pairs = neighbors_.pairs();
  mirrors_of_thread_.assign(static_cast<std::size_t>(threads) + 1, 0);
  mirror_pairs_.clear();
  mirror_k_.clear();
  if (mirrors_assigned_) {
    for (const NeighborPair& pr : pairs)
      if (owner_of[pr.i] != owner_of[pr.j]) ++mirrors_of_thread_[static_cast<std::size_t>(owner_of[pr.j]) + 1];
    for (std::size_t t = 1; t < mirrors_of_thread_.size(); ++t) mirrors_of_thread_[t] += mirrors_of_thread_[t - 1];
    mirror_pairs_.resize(mirrors_of_thread_.back());
    mirror_k_.resize(mirrors_of_thread_.back());
    std::vector<std::size_t> fill(mirrors_of_thread_.begin(), mirrors_of_thread_.end() - 1);
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (owner_of[pairs[k].i] != owner_of[pairs[k].j]) {
        const std::size_t m = fill[static_cast<std::size_t>(owner_of[pairs[k].j])]++;
        mirror_pairs_[m] = pairs[k];
        mirror_k_[m] = static_cast<std::uint32_t>(k);
      }
  }
  mirror_contacts_.assign(mirror_k_.size());
  for (std::size_t m = 0; m < mirror_k_.size(); ++m)
    if (contacts_.bonded(mirror_k_[m])) {
      mirror_contacts_.set_bonded(m, true);
      mirror_contacts_.set_state(m, contacts_.state(mirror_k_[m]));
    }
}

void Simulation::set_thread_shares(std::vector<double> shares) {
  // The split it has already: its owners stand (assigning them again costs O(N + pairs),
  // 63 us at N = 16384, which a caller that restores the split every few steps would pay).
  if (shares == thread_share_) return;
  thread_share_ = std::move(shares);
  owners_for_threads_ = 0;  // assign_owners() again before the next pass
}

// Each thread's speed in a pass is its pairs over its seconds; the new shares go halfway
// from the shares the threads have towards shares proportional to their speeds. A thread's
// speed is the upper quartile of its passes' speeds: the passes in which the OS took its
// vCPU away for a while would otherwise make it look slow, and a thread that is simply
// absent at times gains nothing from less work while the others lose by more.
void Simulation::balance_threads(int threads) {
  const std::size_t nt = static_cast<std::size_t>(threads);
  std::vector<double> speed(nt), passes(kBalanceEvery);
  double pairs_total = 0.0, speed_sum = 0.0;
  std::size_t timed = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    for (int q = 0; q < kBalanceEvery; ++q) passes[static_cast<std::size_t>(q)] = balance_parts_[t].speed[static_cast<std::size_t>(q)];
    std::sort(passes.begin(), passes.end());
    speed[t] = passes[kBalanceEvery * 3 / 4];
    pairs_total += static_cast<double>(balance_parts_[t].pairs);
    if (balance_parts_[t].pairs > 0 && speed[t] > 0.0) {
      speed_sum += speed[t];
      ++timed;
    }
  }
  if (timed == 0) return;  // nothing to go by
  // A thread without pairs (or without a clock reading) is taken as fast as the others' mean,
  // so that it gets work back.
  double speed_total = 0.0;
  for (std::size_t t = 0; t < nt; ++t) {
    if (!(balance_parts_[t].pairs > 0 && speed[t] > 0.0)) speed[t] = speed_sum / static_cast<double>(timed);
    speed_total += speed[t];
  }
  std::vector<double> shares(nt);
  for (std::size_t t = 0; t < nt; ++t)
    shares[t] = 0.5 * (static_cast<double>(balance_parts_[t].pairs) / pairs_total + speed[t] / speed_total);
  thread_share_ = std::move(shares);
  if (split_blocks(threads) != owned_blocks_) assign_owners(threads);  // else the shared particles stay
}

// One pass over the neighbour pairs, accumulating forces, torques, energies and the virial.
double Simulation::boundary_power_of(const Vec3& f, const std::array<int, 3>& shift) const {
  const Vec3& rate = box_.length_rate();
  return f.x * (shift[0] * rate.x) + f.y * (shift[1] * rate.y) + f.z * (shift[2] * rate.z);
}

template <bool kMirror>
void Simulation::step_batch(const PairRun& run, std::size_t k_first, std::size_t k_last, double dt_drift,
                            physics::BondedBatch& batch, physics::BondedBatch& slips, int* slip_lane_of) {
  const NeighborPair* pairs = run.pairs;
  ContactTable& states = *run.table;  // the run's states (the table's or a mirror copy)
  const std::uint32_t remote_from = run.remote_from;
  const int n = static_cast<int>(k_last - k_first);
  // One species: one set of pair constants and equal radii for every lane (set once, in
  // pass_blocks_of); several: each lane its own (the per-lane batch).
  const bool per_lane = n_species_ > 1;
  // The next chunk's states, which the batch reads and writes after this one: a prefetch
  // into the cache while this chunk runs (the table outgrows the cache for N >~ 10^4).
  if (k_last + physics::BondedBatch::kCapacity <= states.size()) {
    const physics::ContactStateArrays next = states.states_from(k_last);
    for (int l = 0; l < physics::BondedBatch::kCapacity; l += 8)
      for (double* a : {next.n1x, next.n1y, next.n1z, next.n2x, next.n2y, next.n2z, next.twist, next.x_jkr})
        __builtin_prefetch(a + l, 1);
  }
  for (int l = 0; l < n; ++l) {
    const std::size_t k = k_first + static_cast<std::size_t>(l);
    // A pair apart keeps its lane, skipped (its state is not touched).
    const bool bonded = states.bonded(k);
    batch.in_contact[l] = bonded ? 1.0 : 0.0;
    if (!bonded) continue;
    const std::uint32_t i = pairs[k].i, j = pairs[k].j;
    // A monomer of another thread's is read from its copy in the halo (the same values).
    const HaloEntry* h1 = kMirror ? first_halo_of(run, i) : nullptr;
    const HaloEntry* h = halo_of(j, remote_from);
    // The batch takes the minimum image and the image velocity as evaluate_pair() does.
    const Vec3 dx = (h1 ? h1->x : p_.x[i]) - (h ? h->x : p_.x[j]);
    const Vec3 dv = (h1 ? h1->v : p_.v[i]) - (h ? h->v : p_.v[j]);
    batch.rx[l] = dx.x; batch.ry[l] = dx.y; batch.rz[l] = dx.z;
    batch.vx[l] = dv.x; batch.vy[l] = dv.y; batch.vz[l] = dv.z;
    const Vec3& w1 = h1 ? h1->omega : p_.omega[i];
    const Vec3& w2 = h ? h->omega : p_.omega[j];
    batch.w1x[l] = w1.x; batch.w1y[l] = w1.y; batch.w1z[l] = w1.z;
    batch.w2x[l] = w2.x; batch.w2y[l] = w2.y; batch.w2z[l] = w2.z;
    if (per_lane) {  // unlike monomers: the lane's radii and its pair's constants
      batch.r1[l] = p_.radius[i];
      batch.r2[l] = p_.radius[j];
      const std::size_t table = p_.species[i] * n_species_ + p_.species[j];
      batch.set_constants(l, pair_table_[table], damping_table_[table]);
    }
  }
  if (per_lane)
    physics::step_bonded_batch_in_box_per_lane(dt_drift, batch, states.states_from(k_first), n, box_.length(), box_.length_rate());
  else
    physics::step_bonded_batch_in_box(pair_table_[0], damping_table_[0], dt_drift, batch, states.states_from(k_first), n,
                                      box_.length(), box_.length_rate());
  // The contacts whose one event is a rolling slip, again from their states before the step
  // (which the batch left in the table).
  int m = 0;
  for (int l = 0; l < n; ++l) {
    if (batch.needs_scalar[l] != 2.0) continue;
    slips.copy_lane_geometry(m, batch, l);
    if (per_lane) slips.copy_lane_constants(m, batch, l);
    slips.set_state(m, states.state(k_first + static_cast<std::size_t>(l)));
    slip_lane_of[l] = m++;
  }
  if (m > 0) {
    if (per_lane) physics::step_rolling_slip_batch_per_lane(dt_drift, slips, m);
    else physics::step_rolling_slip_batch(pair_table_[0], damping_table_[0], dt_drift, slips, m);
  }
}

// The pass's serial set-up: the balancer's step, the ownership where the pairs or the split
// changed, the scratch. Runs before the threads start (in a step's one region, before the
// drift, whose split it may move too).
Simulation::PassPlan Simulation::plan_pass(double dt_drift, bool initial, double kick_dt, bool forces_zeroed, bool timed) {
  const int threads = thread_count();
  // The balancer moves the split between passes, never within one (phase 2 reads the slots
  // that phase 1's split wrote).
  const bool balance = settings_.tuning.balance_threads && threads > 1;
  // Only a step's pass is timed (the setup's passes are no steps). Each thread's busy time
  // takes two clock readings of its own, so only where there are several threads: a reading
  // costs about 40 ns on a virtualised x86 clock, and a step at N = 256 about 15 us.
  const bool time_threads = timed && threads > 1;
  if (timed && timings_.thread_busy_s.size() < static_cast<std::size_t>(threads)) timings_.thread_busy_s.resize(static_cast<std::size_t>(threads), 0.0);
  // Each thread writes its own entries of these per-thread arrays in every pass (no reset here:
  // a line this thread wrote would then cross to the thread that writes it next).
  if (timed) pass_busy_s_.resize(static_cast<std::size_t>(threads));
  if (kick_dt != 0.0) {
    pass_max_v2_.resize(static_cast<std::size_t>(threads));
    gather_max_v2_.resize(static_cast<std::size_t>(threads));
  }
  ++pass_serial_;
  if (balance) {
    if (balance_parts_.size() != static_cast<std::size_t>(threads)) {
      balance_parts_.assign(static_cast<std::size_t>(threads), ThreadBalance{});
      passes_since_balance_ = 0;
    } else if (passes_since_balance_ == kBalanceEvery) {
      balance_threads(threads);
      passes_since_balance_ = 0;
    }
  }
  if (owners_for_threads_ != threads) assign_owners(threads);
  // With mirrors the particles with halo entries are listed as the shared are, but none is
  // shared: nothing to gather.
  const bool mirrors = mirrors_assigned_ && !shared_particles_.empty();
  const bool any_shared = !mirrors_assigned_ && !shared_particles_.empty();
  // The batch path: one species with one set of pair constants, several with each lane's own.
  const bool use_batch = settings_.tuning.batch_contact_pass && !settings_.tuning.plain_contact_pass &&
                         (n_species_ == 1 || settings_.tuning.batch_unlike_monomers);
  if (batches_.size() < 2 * static_cast<std::size_t>(threads)) batches_.resize(2 * static_cast<std::size_t>(threads));

  // Phase 1 (pass_blocks_of), one range of blocks per thread: each pair adds its forces
  // straight into the particles that only this thread touches (the same additions in the same
  // pair order as on one thread) and into its slot where a shared particle needs it; each
  // block sums its pairs' energies, losses and virial in pair order. As each block ends, its
  // unshared particles get their closing half kick. On one thread nothing is shared: a plain
  // scatter.
  const std::size_t nblocks = block_begin_.size() - 1;
  block_sums_.resize(nblocks);
  const bool use_halo = (any_shared && settings_.tuning.halo_copy) || mirrors;
  const bool owner_gathers = any_shared && settings_.tuning.owner_gathers;
  PassPlan plan{threads, balance, timed, time_threads, any_shared, use_batch, use_halo, owner_gathers, initial, forces_zeroed, dt_drift, kick_dt,
                false, pass_serial_};
  plan.mirrors = mirrors;
  return plan;
}

// Phase 1 for the blocks that thread t owns (whichever team member runs it).
void Simulation::pass_blocks_of(const PassPlan& plan, int t) {
  const auto& pairs = neighbors_.pairs();
  const int threads = plan.threads;
  const bool balance = plan.balance, time_threads = plan.time_threads, forces_zeroed = plan.forces_zeroed;
  const bool any_shared = plan.any_shared, use_batch = plan.use_batch, initial = plan.initial, use_halo = plan.use_halo;
  const double dt_drift = plan.dt_drift, kick_dt = plan.kick_dt;
  // An initial pass widens every reach by the set-up's tolerance, which the gaps do not hold.
  const double closed = initial ? std::numeric_limits<double>::infinity() : plan.closed_since_build_m;
  const double t_start = balance || time_threads ? omp_get_wtime() : 0.0;
  const std::size_t b_first = owned_blocks_[static_cast<std::size_t>(t)];
  const std::size_t b_last = owned_blocks_[static_cast<std::size_t>(t) + 1];
  const std::size_t i_first = std::min(b_first * kParticleBlock, p_.size());
  const std::size_t i_last = std::min(b_last * kParticleBlock, p_.size());
  if (!forces_zeroed)
    for (std::size_t i = i_first; i < i_last; ++i) {
      p_.force[i] = Vec3{};
      p_.torque[i] = Vec3{};
    }
  physics::BondedBatch& batch = batches_[2 * static_cast<std::size_t>(t)];
  physics::BondedBatch& slips = batches_[2 * static_cast<std::size_t>(t) + 1];
  if (use_batch && n_species_ == 1)  // one species: every lane has the same radii
    for (int l = 0; l < physics::BondedBatch::kCapacity; ++l)
      batch.r1[l] = batch.r2[l] = slips.r1[l] = slips.r2[l] = p_.radius[0];
  if (plan.mirrors) pass_mirrors_of(plan, t);  // first: they are the first pairs of this thread's monomers
  int slip_lane_of[physics::BondedBatch::kCapacity];
  // Where each lane of a chunk takes its part from, and what the one-contact path found.
  LaneSource source[physics::BondedBatch::kCapacity];
  PairOutcome outcome[physics::BondedBatch::kCapacity];
  // The second monomer of a pair lies anywhere ahead along the Morton curve, and its data
  // (read by the gather, then written by the scatter) are mostly out of L2 by then for
  // N >~ 10^4: each pair fetches them into L2 for the pair one chunk ahead, so that the
  // fetches are spread over the loop. (Written out in the loop, not in a lambda: GCC finds
  // such a lambda free of side effects and drops the call.)
  const std::size_t k_thread_end = block_begin_[b_last];
  const bool prefetch = p_.size() >= settings_.tuning.prefetch_second_monomers_from;
  // Second monomers from here on belong to later threads: the batch reads them from the halo.
  const std::uint32_t remote_from = use_halo ? static_cast<std::uint32_t>(i_last) : UINT32_MAX;
  const PairRun run = list_run(remote_from);
  NextDriftSpeeds next_speeds;  // of this thread's monomers, for the look-ahead
  const bool look_ahead = threads > 1 && settings_.tuning.pass_after_own_drift;  // one thread has no barrier to skip
  std::size_t slot_cursor = any_shared ? slot_pairs_of_thread_[static_cast<std::size_t>(t)] : 0;
  std::size_t slot_next = slot_cursor;  // the next slot this thread's pairs write
  const std::size_t slot_end = any_shared ? slot_pairs_of_thread_[static_cast<std::size_t>(t) + 1] : 0;
  // In chunks of a batch's capacity over the thread's pairs: the bonded pairs of a chunk are
  // stepped together (step_batch), then every pair of the chunk is summed in pair order into
  // its block's sums. A chunk runs on across the end of a block (a block's pairs are rarely a
  // multiple of a chunk): the block is closed (close_block) once its last pair is summed.
  std::size_t b = b_first;  // the block whose pairs are being summed
  std::size_t k_block_end = b_first < b_last ? block_begin_[b_first + 1] : 0;
  BlockSums sums{};
  for (std::size_t k_chunk = block_begin_[b_first]; k_chunk < k_thread_end; k_chunk += physics::BondedBatch::kCapacity) {
    const std::size_t k_chunk_end = std::min(k_chunk + physics::BondedBatch::kCapacity, k_thread_end);
    // The next chunk's lines that another core wrote last: its slots (read by their
    // particle's thread in the last gather) and the halo entries its batch will read. Asked
    // for a chunk ahead, their round trip between the cores overlaps this chunk's work.
    for (const std::size_t ahead_end = k_chunk_end + physics::BondedBatch::kCapacity;
         slot_cursor < slot_end && slot_pairs_[slot_cursor] < ahead_end; ++slot_cursor) {
      const std::uint32_t k_ahead = slot_pairs_[slot_cursor];
      __builtin_prefetch(&work_[slot_cursor], 1, 3);
      const std::uint32_t j_ahead = pairs[k_ahead].j;
      if (j_ahead >= remote_from) __builtin_prefetch(&halo_[shared_index_[j_ahead] - 1], 0, 3);
    }
    if (use_batch) step_batch<false>(run, k_chunk, k_chunk_end, dt_drift, batch, slips, slip_lane_of);
    // First the pairs the batches did not finish, one at a time (their own states only);
    // then every pair of the chunk adds its part in pair order, in a loop without calls,
    // so that the sums stay in registers (a call clobbers every vector register).
    const int lanes = static_cast<int>(k_chunk_end - k_chunk);
    for (int lane = 0; lane < lanes; ++lane) {
      const std::size_t k = k_chunk + static_cast<std::size_t>(lane);
      if (use_batch && batch.needs_scalar[lane] == 0.0) {
        source[lane] = LaneSource::kBatch;
        continue;
      }
      if (use_batch && batch.needs_scalar[lane] == 2.0 && slips.needs_scalar[slip_lane_of[lane]] == 0.0) {
        contacts_.set_state(k, slips.state(slip_lane_of[lane]));
        source[lane] = LaneSource::kSlips;
        continue;
      }
      // Most of the rest are pairs apart that stay apart (evaluate_pair's first test,
      // without the call).
      if (!contacts_.bonded(k)) {
        if (pair_gap_m_[k] > closed) {  // still apart, without computing its distance
          source[lane] = LaneSource::kApart;
          ++sums.apart_skipped;
          continue;
        }
        if (apart<false>(run, k, initial)) {
          source[lane] = LaneSource::kApart;
          continue;
        }
      }
      source[lane] = evaluate_pair(run, k, dt_drift, initial, outcome[lane]) ? LaneSource::kOneActive
                                                                                      : LaneSource::kOneLossesOnly;
    }
    for (int lane = 0; lane < lanes;) {
      // The lanes of block b in this chunk, in a loop without calls; then, where the block's
      // pairs end, its close (and that of any block without pairs after it).
      const int segment_end = static_cast<int>(std::min<std::size_t>(k_chunk_end, k_block_end) - k_chunk);
      for (; lane < segment_end; ++lane) {
        const std::size_t k = k_chunk + static_cast<std::size_t>(lane);
        if (prefetch && k + kPrefetchAhead < k_thread_end && pairs[k + kPrefetchAhead].j < remote_from) {
          const std::uint32_t j_ahead = pairs[k + kPrefetchAhead].j;
          for (const Vec3* a : {&p_.x[j_ahead], &p_.v[j_ahead], &p_.omega[j_ahead]}) __builtin_prefetch(a, 0, 2);
          for (const Vec3* a : {&p_.force[j_ahead], &p_.torque[j_ahead]}) __builtin_prefetch(a, 1, 2);
        }
        const std::uint32_t i = pairs[k].i, j = pairs[k].j;
        const bool shared_i = any_shared && shared_[i], shared_j = any_shared && shared_[j];
        const bool slot = shared_i || shared_j;
        const std::size_t w_index = slot ? slot_next++ : 0;  // its slot: pairs with one come in slot_pairs_ order
        // What a pair that holds a contact after this step adds, in this order.
        auto add_active = [&](const Vec3& r, const Vec3& f, const Vec3& t1, const Vec3& t2,
                              const physics::ContactEnergy& e, double damping_loss, double boundary_power) {
          sums.lost.damping += damping_loss;
          sums.boundary_power += boundary_power;
          sums.energy.normal += e.normal;
          sums.energy.sliding += e.sliding;
          sums.energy.rolling += e.rolling;
          sums.energy.twisting += e.twisting;
          sums.virial[0] += r.x * f.x;
          sums.virial[1] += r.y * f.y;
          sums.virial[2] += r.z * f.z;
          sums.virial[3] += r.x * f.y;
          sums.virial[4] += r.x * f.z;
          sums.virial[5] += r.y * f.z;
          if (!shared_i) {
            p_.force[i] += f;
            p_.torque[i] += t1;
          }
          if (!shared_j && j < remote_from) {  // a later thread's j: its slot, or with mirrors its own thread
            p_.force[j] -= f;
            p_.torque[j] += t2;
          }
          if (slot) {
            PairWork& w = work_[w_index];
            w.force_on_1 = f;
            w.torque_on_1 = t1;
            w.torque_on_2 = t2;
          }
        };
        // A contact stepped by a batch: no losses but the rolling slip's (the one-contact path
        // adds zeros for the others, which leaves sums of non-negative terms bit for bit as
        // they are). Its state is in the table already.
        auto take_lane = [&](const physics::BondedBatch& bb, int l, const std::array<int, 3>& shift) {
          if (slot) work_[w_index].active = 1;
          const Vec3 f{bb.fx[l], bb.fy[l], bb.fz[l]};
          const bool across = (shift[0] | shift[1] | shift[2]) != 0;
          add_active({bb.rx[l], bb.ry[l], bb.rz[l]}, f, {bb.t1x[l], bb.t1y[l], bb.t1z[l]}, {bb.t2x[l], bb.t2y[l], bb.t2z[l]},
                     {bb.e_normal[l], bb.e_sliding[l], bb.e_rolling[l], bb.e_twisting[l]}, bb.damping_power[l] * dt_drift,
                     across ? boundary_power_of(f, shift) : 0.0);
        };
        // The image shift the batch found for lane l (small integers, exact as doubles).
        auto batch_shift = [&](int l) {
          return std::array<int, 3>{static_cast<int>(batch.sx[l]), static_cast<int>(batch.sy[l]), static_cast<int>(batch.sz[l])};
        };
        switch (source[lane]) {
          case LaneSource::kBatch:
            take_lane(batch, lane, batch_shift(lane));
            break;
          case LaneSource::kSlips: {
            const int m = slip_lane_of[lane];
            sums.lost.rolling += slips.loss_rolling[m];
            take_lane(slips, m, batch_shift(lane));
            break;
          }
          case LaneSource::kApart:
            if (slot) work_[w_index].active = 0;
            break;
          case LaneSource::kOneActive:
          case LaneSource::kOneLossesOnly: {
            const PairOutcome& o = outcome[lane];
            sums.lost.normal += o.lost.normal;
            sums.lost.normal_breaking += o.lost.normal_breaking;
            sums.lost.contacts_formed += o.lost.contacts_formed;
            sums.lost.contacts_broken += o.lost.contacts_broken;
            sums.lost.sliding += o.lost.sliding;
            sums.lost.rolling += o.lost.rolling;
            sums.lost.twisting += o.lost.twisting;
            const bool active = source[lane] == LaneSource::kOneActive;
            if (slot) work_[w_index].active = active;
            if (active)
              add_active(o.r12, o.forces.force_on_1, o.forces.torque_on_1, o.forces.torque_on_2, o.forces.energy,
                         o.lost.damping, o.boundary_power);
            break;
          }
        }
      }
      for (; k_chunk + static_cast<std::size_t>(lane) == k_block_end && b + 1 < b_last; k_block_end = block_begin_[b + 1]) {
        block_sums_[b] = sums;
        sums = BlockSums{};
        close_block(plan, b++, look_ahead, next_speeds);
      }
    }
  }
  // The thread's last block, and any without pairs after it.
  for (; b < b_last; ++b) {
    block_sums_[b] = sums;
    sums = BlockSums{};
    close_block(plan, b, look_ahead, next_speeds);
  }
  if (kick_dt != 0.0) pass_max_v2_[static_cast<std::size_t>(t)] = {look_ahead ? next_speeds.max_v2() : kNoLookAhead, plan.serial};
  const double t_end = balance || time_threads ? omp_get_wtime() : 0.0;
  const double seconds = t_end - t_start;
  if (time_threads) pass_busy_s_[static_cast<std::size_t>(t)].s = seconds;
  if (balance) {
    const std::size_t pairs_done = block_begin_[b_last] - block_begin_[b_first];
    ThreadBalance& mine = balance_parts_[static_cast<std::size_t>(t)];
    mine.pairs = pairs_done;
    // Where the pass followed this thread's drift without a barrier, the two together are
    // what the split balances: the time since its drift began.
    const double balanced_s = plan.after_own_drift ? t_end - drift_began_s_[static_cast<std::size_t>(t)].s : seconds;
    mine.speed[static_cast<std::size_t>(passes_since_balance_)] = balanced_s > 0.0 ? static_cast<double>(pairs_done) / balanced_s : 0.0;
  }
}

// Block b's own monomers now have all their pairs (the list pairs i < j, so every pair of a
// monomer lies in its block or an earlier one of this thread, unless it is shared): their
// closing half kick, while their data are still in the cache. On several threads also the
// speed of each one's next drift, for the look-ahead (step()).
void Simulation::close_block(const PassPlan& plan, std::size_t b, bool look_ahead, NextDriftSpeeds& next_speeds) {
  const double kick_dt = plan.kick_dt;
  const bool any_shared = plan.any_shared;
  if (kick_dt != 0.0 && !look_ahead && !any_shared) {
    const std::size_t i_first = b * kParticleBlock, i_end = std::min(i_first + kParticleBlock, p_.size());
    (uniform_ ? closing_half_kick<true> : closing_half_kick<false>)(i_first, i_end, kick_dt, p_, inv_mass_.data(),
                                                                    inv_inertia_.data());
  }
  if (kick_dt != 0.0 && !look_ahead && any_shared)
    for (std::size_t i = b * kParticleBlock, i_end = std::min(i + kParticleBlock, p_.size()); i < i_end; ++i) {
      if (shared_[i]) continue;
      p_.v[i] += p_.force[i] * (kick_dt * inv_mass_[i]);
      p_.omega[i] += p_.torque[i] * (kick_dt * inv_inertia_[i]);
    }
  if (kick_dt != 0.0 && look_ahead && !any_shared) {
    const std::size_t i_first = b * kParticleBlock, i_end = std::min(i_first + kParticleBlock, p_.size());
    (uniform_ ? closing_half_kick_ahead<true> : closing_half_kick_ahead<false>)(
        i_first, i_end, kick_dt, p_, inv_mass_.data(), inv_inertia_.data(), next_speeds.v2_bits, next_speeds.omega2_bits);
  }
  if (kick_dt != 0.0 && look_ahead && any_shared)
    for (std::size_t i = b * kParticleBlock, i_end = std::min(i + kParticleBlock, p_.size()); i < i_end; ++i) {
      if (shared_[i]) continue;
      const Vec3 kick = p_.force[i] * (kick_dt * inv_mass_[i]);
      const Vec3 spin_kick = p_.torque[i] * (kick_dt * inv_inertia_[i]);
      p_.v[i] += kick;
      p_.omega[i] += spin_kick;
      next_speeds.add(p_.v[i] + kick, p_.omega[i] + spin_kick);
    }
}

void Simulation::pass_mirrors_of(const PassPlan& plan, int t) {
  const std::size_t m_first = mirrors_of_thread_[static_cast<std::size_t>(t)];
  const std::size_t m_last = mirrors_of_thread_[static_cast<std::size_t>(t) + 1];
  const PairRun run{mirror_pairs_.data(), &mirror_contacts_, UINT32_MAX, true};
  const double closed = plan.initial ? std::numeric_limits<double>::infinity() : plan.closed_since_build_m;
  physics::BondedBatch& batch = batches_[2 * static_cast<std::size_t>(t)];
  physics::BondedBatch& slips = batches_[2 * static_cast<std::size_t>(t) + 1];
  int slip_lane_of[physics::BondedBatch::kCapacity];
  PairOutcome outcome;
  // The same decisions, lane by lane, as the pass's chunks make for the same pairs (each
  // depends on the pair alone), so that both threads step each contact alike.
  for (std::size_t m_chunk = m_first; m_chunk < m_last; m_chunk += physics::BondedBatch::kCapacity) {
    const std::size_t m_chunk_end = std::min(m_chunk + physics::BondedBatch::kCapacity, m_last);
    if (plan.use_batch) step_batch<true>(run, m_chunk, m_chunk_end, plan.dt_drift, batch, slips, slip_lane_of);
    for (int lane = 0; lane < static_cast<int>(m_chunk_end - m_chunk); ++lane) {
      const std::size_t m = m_chunk + static_cast<std::size_t>(lane);
      const std::uint32_t j = mirror_pairs_[m].j;
      const physics::BondedBatch* from = nullptr;  // the batch whose lane holds the result
      int l = lane;
      if (plan.use_batch && batch.needs_scalar[lane] == 0.0) {
        from = &batch;
      } else if (plan.use_batch && batch.needs_scalar[lane] == 2.0 && slips.needs_scalar[slip_lane_of[lane]] == 0.0) {
        mirror_contacts_.set_state(m, slips.state(slip_lane_of[lane]));
        from = &slips;
        l = slip_lane_of[lane];
      } else if (!mirror_contacts_.bonded(m) && (pair_gap_m_[mirror_k_[m]] > closed || apart<true>(run, m, plan.initial))) {
        continue;  // apart
      } else {
        if (!evaluate_pair(run, m, plan.dt_drift, plan.initial, outcome)) continue;
        p_.force[j] -= outcome.forces.force_on_1;
        p_.torque[j] += outcome.forces.torque_on_2;
        continue;
      }
      p_.force[j] -= Vec3{from->fx[l], from->fy[l], from->fz[l]};
      p_.torque[j] += Vec3{from->t2x[l], from->t2y[l], from->t2z[l]};
    }
  }
}

// Phase 2 (only where particles are shared): each shared particle sums the slots of its
// pairs in pair order, which is again the one-thread order, then gets its half kick.
// Member `member` of a team of `team` threads takes the shared particles of the threads it
// stands for (owner_gathers: the thread that drifts them next writes them), else an even
// share of them by count.
void Simulation::gather_shared(const PassPlan& plan, int member, int team) {
  NextDriftSpeeds max_v2;
  if (plan.owner_gathers) {
    for (int t = member; t < plan.threads; t += team)
      gather_shared_range(plan, shared_of_thread_[static_cast<std::size_t>(t)], shared_of_thread_[static_cast<std::size_t>(t) + 1],
                          max_v2);
  } else {
    const std::size_t n_shared = shared_particles_.size();
    gather_shared_range(plan, n_shared * static_cast<std::size_t>(member) / static_cast<std::size_t>(team),
                        n_shared * static_cast<std::size_t>(member + 1) / static_cast<std::size_t>(team), max_v2);
  }
  if (plan.kick_dt != 0.0) gather_max_v2_[static_cast<std::size_t>(member)] = {plan.threads > 1 ? max_v2.max_v2() : kNoLookAhead, plan.serial};
}

// The gather and the half kick of shared_particles_[s_first, s_last).
void Simulation::gather_shared_range(const PassPlan& plan, std::size_t s_first, std::size_t s_last, NextDriftSpeeds& max_v2) {
  const double kick_dt = plan.kick_dt;
  constexpr std::size_t kAhead = 4;  // the slots of the particle kAhead on, which another core may have written
  for (std::size_t s = s_first; s < s_last; ++s) {
    if (s + kAhead < s_last)
      for (std::uint32_t e = shared_pairs_start_[s + kAhead]; e < shared_pairs_start_[s + kAhead + 1]; ++e)
        __builtin_prefetch(&work_[shared_pairs_[e].slot], 0, 3);
    const std::size_t i = shared_particles_[s];
    Vec3 f, t;
    for (std::uint32_t e = shared_pairs_start_[s]; e < shared_pairs_start_[s + 1]; ++e) {
      const PairWork& w = work_[shared_pairs_[e].slot];
      if (!w.active) continue;
      if (shared_pairs_[e].first) {
        f += w.force_on_1;
        t += w.torque_on_1;
      } else {
        f -= w.force_on_1;
        t += w.torque_on_2;
      }
    }
    p_.force[i] = f;
    p_.torque[i] = t;
    if (kick_dt != 0.0) {
      const Vec3 kick = f * (kick_dt * inv_mass_[i]);
      const Vec3 spin_kick = t * (kick_dt * inv_inertia_[i]);
      p_.v[i] += kick;
      p_.omega[i] += spin_kick;
      max_v2.add(p_.v[i] + kick, p_.omega[i] + spin_kick);
    }
  }
}

// The pass's timings (from timed_from, the pass's start; t_gather, phase 2's start; t_end) and
// phase 3.
void Simulation::end_pass(const PassPlan& plan, double timed_from, double t_gather, double t_end) {
  const bool timed = plan.timed, time_threads = plan.time_threads, any_shared = plan.any_shared;
  if (plan.balance) ++passes_since_balance_;
  if (timed) {
    if (!time_threads) pass_busy_s_[0].s = t_end - timed_from;  // one thread: busy for the whole pass
    double slowest = 0.0;
    for (std::size_t t = 0; t < pass_busy_s_.size(); ++t) {
      timings_.thread_busy_s[t] += pass_busy_s_[t].s;
      slowest = std::max(slowest, pass_busy_s_[t].s);
    }
    timings_.slowest_thread_busy_s += slowest;
    timings_.contact_pass_s += (any_shared ? t_gather : t_end) - timed_from;
    if (any_shared) timings_.shared_gather_s += t_end - t_gather;
  }

  // The look-ahead's speed: the largest over every thread's monomers.
  if (plan.kick_dt != 0.0) {
    auto keep_nan_max = [](double a, double b) { return b > a || b != b ? b : a; };  // a NaN stays
    lookahead_max_v2_ = 0.0;
    for (const ThreadMax& m : pass_max_v2_) lookahead_max_v2_ = m.pass == plan.serial ? keep_nan_max(lookahead_max_v2_, m.v2) : kNoLookAhead;
    for (const ThreadMax& m : gather_max_v2_)  // a member that gathered nothing this pass left none
      if (m.pass == plan.serial) lookahead_max_v2_ = keep_nan_max(lookahead_max_v2_, m.v2);
    lookahead_kick_dt_ = plan.kick_dt;
  }

  // Phase 3: the block sums, in block order (a few dozen blocks: not timed).
  elastic_ = {};
  virial_ = {};
  boundary_power_ = 0.0;
  for (const BlockSums& b : block_sums_) {
    pairs_apart_skipped_ += b.apart_skipped;
    boundary_power_ += b.boundary_power;
    ledger_.normal += b.lost.normal;
    ledger_.normal_breaking += b.lost.normal_breaking;
    ledger_.contacts_formed += b.lost.contacts_formed;
    ledger_.contacts_broken += b.lost.contacts_broken;
    ledger_.sliding += b.lost.sliding;
    ledger_.rolling += b.lost.rolling;
    ledger_.twisting += b.lost.twisting;
    ledger_.damping += b.lost.damping;
    elastic_.normal += b.energy.normal;
    elastic_.sliding += b.energy.sliding;
    elastic_.rolling += b.energy.rolling;
    elastic_.twisting += b.energy.twisting;
    for (int c = 0; c < 6; ++c) virial_[c] += b.virial[c];
  }
}

void Simulation::prefetch_halo_of(int t) const {
  const char* first = reinterpret_cast<const char*>(halo_.data() + shared_of_thread_[static_cast<std::size_t>(t)]);
  const char* last = reinterpret_cast<const char*>(halo_.data() + shared_of_thread_[static_cast<std::size_t>(t) + 1]);
  for (const char* a = first; a < last; a += 64) __builtin_prefetch(a, 1, 3);
}

namespace {

// Nine doubles (a halo entry) written past the caches. A halo entry's lines were read by
// another core in the last pass: an ordinary store must take each line back from that core
// first (0.2-0.4 us a line where the cores sit on different dies, and under x86's store order
// every later store of this thread waits behind it), a streaming store does not; the reader
// then takes the line from memory. The fill ends with a fence (end_halo_fill) that orders
// these stores before the flag or barrier that publishes them.
inline void stream_nine(double* dst, const Vec3& a, const Vec3& b, const Vec3& c) {
  const double values[9] = {a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z};
#if defined(__x86_64__)
  for (int k = 0; k < 9; ++k) {
    long long bits;
    std::memcpy(&bits, &values[k], sizeof bits);
    _mm_stream_si64(reinterpret_cast<long long*>(dst + k), bits);
  }
#else
  std::memcpy(dst, values, sizeof values);
#endif
}

inline void end_halo_fill() {
#if defined(__x86_64__)
  _mm_sfence();
#endif
}

}  // namespace

// The halo entries of the shared particles that thread t owns: their positions, velocities
// and spins as the drift left them, which no thread changes before phase 2.
void Simulation::fill_halo_of(int t) {
  const bool streaming = settings_.tuning.halo_streaming_stores;
  const std::size_t s_last = shared_of_thread_[static_cast<std::size_t>(t) + 1];
  for (std::size_t s = shared_of_thread_[static_cast<std::size_t>(t)]; s < s_last; ++s) {
    const std::uint32_t i = shared_particles_[s];
    if (streaming) stream_nine(&halo_[s].x.x, p_.x[i], p_.v[i], p_.omega[i]);
    else halo_[s] = {p_.x[i], p_.v[i], p_.omega[i]};
  }
  if (streaming) end_halo_fill();
}

void Simulation::fill_halo_ahead_of(int t, double half_dt, double dt) {
  const bool streaming = settings_.tuning.halo_streaming_stores;
  const std::size_t s_last = shared_of_thread_[static_cast<std::size_t>(t) + 1];
  for (std::size_t s = shared_of_thread_[static_cast<std::size_t>(t)]; s < s_last; ++s) {
    const std::uint32_t i = shared_particles_[s];
    // kick_and_drift's operations (simulation.cpp), then PeriodicBox::wrap as the drift's remap.
    Vec3 v = p_.v[i], omega = p_.omega[i], x = p_.x[i];
    v += p_.force[i] * (half_dt * inv_mass_[i]);
    omega += p_.torque[i] * (half_dt * inv_inertia_[i]);
    x += v * dt;
    box_.wrap(x, v);
    if (streaming) stream_nine(&halo_[s].x.x, x, v, omega);
    else halo_[s] = {x, v, omega};
  }
  if (streaming) end_halo_fill();
}

// Phases 1 and 2 for member `member` of a team of `team` threads, inside a parallel region:
// phase 1 for the blocks of the threads this member stands for, then, after a barrier (phase
// 2 reads the slots every thread wrote), its share of the shared particles. Member 0 reads the
// clock as phase 2 starts, into t_gather.
void Simulation::pass_in_team(const PassPlan& plan, int member, int team, double& t_gather, bool halo_filled) {
  if (plan.use_halo && !halo_filled) {
    for (int t = member; t < plan.threads; t += team) fill_halo_of(t);
    ThreadTeam::shared().barrier();
  }
  for (int t = member; t < plan.threads; t += team) pass_blocks_of(plan, t);
  if (!plan.any_shared) return;
  ThreadTeam::shared().barrier();
  if (member == 0 && plan.timed) t_gather = omp_get_wtime();
  gather_shared(plan, member, team);
}

// The pass in a parallel region of its own (a step runs it in the drift's region: step()).
void Simulation::compute_forces(double dt_drift, bool initial, double kick_dt, bool forces_zeroed, double timed_from,
                                double closed_since_build_m) {
  PassPlan plan = plan_pass(dt_drift, initial, kick_dt, forces_zeroed, timed_from >= 0.0);
  if (!initial) plan.closed_since_build_m = closed_since_build_m;
  double t_gather = 0.0;
  ThreadTeam::shared().run(plan.threads, [&](int member, int size) { pass_in_team(plan, member, size, t_gather); });
  end_pass(plan, timed_from, t_gather, plan.timed ? omp_get_wtime() : 0.0);
}

}  // namespace dustagg
