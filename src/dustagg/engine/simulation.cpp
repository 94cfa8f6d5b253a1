#include "dustagg/engine/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <omp.h>
#include <stdexcept>
#include <string>

#include "dustagg/physics/contact_step.hpp"
#include "dustagg/physics/jkr.hpp"

namespace dustagg {

using physics::ContactState;
using physics::PairConstants;
using physics::PairGeometry;

Simulation::Simulation(Particles particles, const PeriodicBox& box, const SimulationSettings& settings)
    : p_(std::move(particles)), box_(box), settings_(settings) {
  setup_species_and_neighbors();
  compute_forces(0.0, true);
}

Simulation::Simulation(const SimulationState& saved, const SimulationSettings& settings)
    : box_(saved.box_length, saved.box_length_rate), settings_(settings) {
  for (std::size_t i = 0; i < saved.x.size(); ++i)
    p_.add(saved.x[i], saved.v[i], saved.omega[i], saved.radius[i], settings.material.density_kg_m3);
  p_.force = saved.force;
  p_.torque = saved.torque;
  setup_species_and_neighbors();
  const auto& pairs = neighbors_.pairs();
  for (const SavedContact& c : saved.contacts) {
    const auto it = std::lower_bound(pairs.begin(), pairs.end(), NeighborPair{c.i, c.j});
    if (it == pairs.end() || !(*it == NeighborPair{c.i, c.j}))
      throw std::invalid_argument("saved contact " + std::to_string(c.i) + "-" + std::to_string(c.j) +
                                  " is not within the contact range: the state is inconsistent");
    const std::size_t k = static_cast<std::size_t>(it - pairs.begin());
    contacts_.set_bonded(k, true);
    contacts_.set_state(k, c.state);
  }
  ledger_ = saved.ledger;
  elastic_ = saved.elastic;
  virial_ = saved.virial;
  boundary_work_ = saved.boundary_work_J;
  boundary_power_ = saved.boundary_power_W;
  step_ = saved.step;
  time_ = saved.time_s;
}

SimulationState Simulation::capture() const {
  SimulationState s;
  s.step = step_;
  s.time_s = time_;
  s.box_length = box_.length();
  s.box_length_rate = box_.length_rate();
  s.ledger = ledger_;
  s.elastic = elastic_;
  s.virial = virial_;
  s.boundary_work_J = boundary_work_;
  s.boundary_power_W = boundary_power_;
  s.x = p_.x; s.v = p_.v; s.omega = p_.omega; s.force = p_.force; s.torque = p_.torque; s.radius = p_.radius;
  const auto& pairs = neighbors_.pairs();
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (contacts_.bonded(k)) s.contacts.push_back({pairs[k].i, pairs[k].j, contacts_.state(k)});
  return s;
}

void Simulation::setup_species_and_neighbors() {
  const auto errors = physics::validate(settings_.material);
  if (!errors.empty()) throw std::invalid_argument("material: " + errors.front());
  if (p_.size() == 0) throw std::invalid_argument("no particles");

  // One species per distinct radius, each the base material at that radius.
  std::map<double, std::uint16_t> species_of_radius;
  for (double r : p_.radius) {
    if (!(r > 0.0)) throw std::invalid_argument("particle radius must be positive");
    species_of_radius.emplace(r, 0);
  }
  if (species_of_radius.size() > 256)
    throw std::invalid_argument("more than 256 distinct radii: bin them first");
  std::vector<physics::MaterialInputs> species;
  for (auto& [r, id] : species_of_radius) {
    id = static_cast<std::uint16_t>(species.size());
    physics::MaterialInputs m = settings_.material;
    m.radius_m = r;
    species.push_back(m);
  }
  n_species_ = static_cast<std::uint16_t>(species.size());
  for (std::size_t i = 0; i < p_.size(); ++i) p_.species[i] = species_of_radius.at(p_.radius[i]);
  update_inverse_masses();
  pair_table_.resize(n_species_ * n_species_);
  damping_table_.resize(n_species_ * n_species_);
  double max_cut = 0.0;
  for (std::uint16_t a = 0; a < n_species_; ++a)
    for (std::uint16_t b = 0; b < n_species_; ++b) {
      const PairConstants pc = physics::derive_pair_constants(species[a], species[b], settings_.twisting);
      pair_table_[a * n_species_ + b] = pc;
      damping_table_[a * n_species_ + b] = physics::damping_coefficient(pc, settings_.damping_kn);
      max_cut = std::max(max_cut, species[a].radius_m + species[b].radius_m + pc.delta_c);
    }
  base_ = physics::derive_pair_constants(settings_.material, settings_.material, settings_.twisting);
  dt_ = settings_.dt_over_tc * base_.t_c;

  const double r_max = species_of_radius.rbegin()->first;
  neighbors_ = VerletList(max_cut, settings_.skin_over_radius * r_max);
  for (std::size_t i = 0; i < p_.size(); ++i) box_.wrap(p_.x[i], p_.v[i]);
  rebuild_neighbors();
}

void Simulation::report_fault() const {
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double moved = norm(p_.v[i]) * dt_ / p_.radius[i];
    if (moved <= settings_.max_step_displacement_over_radius && std::isfinite(norm2(p_.omega[i])) &&
        std::isfinite(norm2(p_.x[i])))
      continue;
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "numerical fault at step %llu: monomer %zu moved %.3g radii in one step (limit %.3g), "
                  "speed %.3g m/s: the time step is too large for the forces, or monomers overlap far "
                  "beyond the JKR range",
                  static_cast<unsigned long long>(step_ + 1), i, moved, settings_.max_step_displacement_over_radius,
                  norm(p_.v[i]));
    throw NumericalFault(buf);
  }
  throw NumericalFault("numerical fault at step " + std::to_string(step_ + 1) + ": a non-finite state");
}

void Simulation::set_damping_kn(double k_n) {
  settings_.damping_kn = k_n;
  for (std::size_t t = 0; t < pair_table_.size(); ++t) damping_table_[t] = physics::damping_coefficient(pair_table_[t], k_n);
}

void Simulation::rebuild_neighbors() {
  const std::vector<NeighborPair> old_pairs = neighbors_.pairs();
  const ContactTable old_contacts = std::move(contacts_);
  neighbors_.build(p_.x, box_);
  const auto& pairs = neighbors_.pairs();
  contacts_.assign(pairs.size());
  // Both lists are sorted by (i, j): carry every contact over in one merge.
  std::size_t k = 0;
  for (std::size_t o = 0; o < old_pairs.size(); ++o) {
    if (!old_contacts.bonded(o)) continue;
    while (k < pairs.size() && pairs[k] < old_pairs[o]) ++k;
    if (k == pairs.size() || !(pairs[k] == old_pairs[o]))
      throw std::logic_error("neighbour rebuild lost a bonded pair: skin criterion violated");
    contacts_.set_bonded(k, true);
    contacts_.set_state(k, old_contacts.state(o));
  }
  // Per-particle lists of pairs, each in increasing pair order.
  const std::size_t n = p_.size();
  pairs_of_start_.assign(n + 1, 0);
  for (const auto& pr : pairs) {
    ++pairs_of_start_[pr.i + 1];
    ++pairs_of_start_[pr.j + 1];
  }
  for (std::size_t i = 0; i < n; ++i) pairs_of_start_[i + 1] += pairs_of_start_[i];
  pairs_of_.resize(pairs_of_start_[n]);
  std::vector<std::uint32_t> fill(pairs_of_start_.begin(), pairs_of_start_.end() - 1);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    pairs_of_[fill[pairs[k].i]++] = {static_cast<std::uint32_t>(k), 1};
    pairs_of_[fill[pairs[k].j]++] = {static_cast<std::uint32_t>(k), 0};
  }
  work_.resize(pairs.size());
  owners_for_threads_ = 0;  // the pairs changed: assign_owners() again before the next pass
  const std::size_t nblocks = (n + kParticleBlock - 1) / kParticleBlock;
  block_begin_.resize(nblocks + 1);
  for (std::size_t b = 0; b <= nblocks; ++b) {
    const std::uint32_t first = static_cast<std::uint32_t>(std::min(b * kParticleBlock, n));
    block_begin_[b] = static_cast<std::uint32_t>(
        std::lower_bound(pairs.begin(), pairs.end(), NeighborPair{first, 0}) - pairs.begin());
  }
}

void Simulation::update_inverse_masses() {
  inv_mass_.resize(p_.size());
  inv_inertia_.resize(p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i) {
    inv_mass_[i] = 1.0 / p_.mass[i];
    inv_inertia_[i] = 1.0 / p_.inertia[i];
  }
}

void Simulation::refresh() {
  update_inverse_masses();
  for (std::size_t i = 0; i < p_.size(); ++i) box_.wrap(p_.x[i], p_.v[i]);
  rebuild_neighbors();
  compute_forces(0.0, false);
}

int Simulation::thread_count() const {
  const std::size_t per = std::max<std::size_t>(settings_.min_particles_per_thread, 1);
  const std::size_t fit = std::max<std::size_t>(p_.size() / per, 1);
  return static_cast<int>(std::min<std::size_t>(fit, static_cast<std::size_t>(omp_get_max_threads())));
}

namespace {

// Half kick of v and omega, the displacement guard, and the drift of monomers [i_first,
// i_last), in a loop that the compiler vectorises (no branches; -fno-trapping-math lets it
// compute both sides of a selection). Marks (flag = 1) a monomer that now lies outside the
// box (box_.wrap will move it) or whose displacement from x_ref is over half a box in some
// axis (minimum_image would shift it); for the others it stores |x - x_ref|^2, which is then
// exactly what minimum_image would give. Returns 1 when a step moved a monomer by more than
// sqrt(limit2) radii or made its spin non-finite (NaN fails both tests).
[[gnu::noinline]] int kick_and_drift(std::int64_t i_first, std::int64_t i_last, double half_dt, double dt, double limit2,
                                     const Vec3& length, Particles& p, const double* __restrict inv_mass,
                                     const double* __restrict inv_inertia, const Vec3* x_ref,
                                     std::int64_t* __restrict flag, double* __restrict disp2) {
  Vec3* __restrict x = p.x.data();
  Vec3* __restrict v = p.v.data();
  Vec3* __restrict omega = p.omega.data();
  const Vec3* __restrict force = p.force.data();
  const Vec3* __restrict torque = p.torque.data();
  const double* __restrict radius = p.radius.data();
  const Vec3 half_length = {0.5 * length.x, 0.5 * length.y, 0.5 * length.z};
  int bad = 0;
#pragma GCC ivdep
  for (std::int64_t i = i_first; i < i_last; ++i) {
    v[i] += force[i] * (half_dt * inv_mass[i]);
    omega[i] += torque[i] * (half_dt * inv_inertia[i]);
    const Vec3 dx = v[i] * dt;
    bad |= static_cast<int>(!(norm2(dx) <= limit2 * radius[i] * radius[i])) | static_cast<int>(!std::isfinite(norm2(omega[i])));
    x[i] += dx;
    const Vec3 y = x[i];
    // PeriodicBox::wrap moves a monomer when x >= L/2 or x < -L/2 in an axis.
    const std::int64_t outside = static_cast<std::int64_t>(y.x >= half_length.x) | static_cast<std::int64_t>(y.x < -half_length.x) |
                                 static_cast<std::int64_t>(y.y >= half_length.y) | static_cast<std::int64_t>(y.y < -half_length.y) |
                                 static_cast<std::int64_t>(y.z >= half_length.z) | static_cast<std::int64_t>(y.z < -half_length.z);
    // PeriodicBox::minimum_image leaves an axis alone when |d| <= L/2.
    const Vec3 d = y - x_ref[i];
    const std::int64_t far = static_cast<std::int64_t>(!(std::abs(d.x) <= half_length.x)) |
                             static_cast<std::int64_t>(!(std::abs(d.y) <= half_length.y)) |
                             static_cast<std::int64_t>(!(std::abs(d.z) <= half_length.z));
    flag[i] = outside | far;
    disp2[i] = norm2(d);
  }
  return bad;
}

}  // namespace

void Simulation::step() {
  const double half = 0.5 * dt_;
  const std::int64_t n = static_cast<std::int64_t>(p_.size());
  box_.advance(dt_);  // the faces move over the step; crossings are remapped after the drift
  const double limit = settings_.max_step_displacement_over_radius;
  int bad = 0, crossed = 0;
  remap_kinetic_.resize(p_.size(), 0.0);
  const int threads = thread_count();
  // The neighbour list's validity test rides along: the largest displacement since its build.
  const bool list_sized = neighbors_.valid_for(p_.size());
  const std::vector<Vec3>& x_build = neighbors_.positions_at_build();
  double max_disp2 = 0.0;  // a max: the same whatever the order, so threads cannot change it
  drift_flag_.resize(p_.size());
  drift_disp2_.resize(p_.size());
  // Without a valid list there is no displacement to measure (the list is rebuilt anyway):
  // measure from the origin, into an array of its own (x_ref must not alias the positions).
  if (!list_sized) no_list_ref_.assign(p_.size(), Vec3{});
  const Vec3* x_ref = list_sized ? x_build.data() : no_list_ref_.data();
#pragma omp parallel num_threads(threads) reduction(| : bad, crossed) reduction(max : max_disp2)
  {
    const std::int64_t nt = omp_get_num_threads(), t = omp_get_thread_num();
    const std::int64_t i_first = n * t / nt, i_last = n * (t + 1) / nt;
    // The kicks and the drift of this thread's monomers in one vectorised loop, which also
    // marks the few that crossed a face or moved by over half a box since the list's build.
    bad |= kick_and_drift(i_first, i_last, half, dt_, limit * limit, box_.length(), p_, inv_mass_.data(),
                          inv_inertia_.data(), x_ref, drift_flag_.data(), drift_disp2_.data());
    // Then, one by one, what the marked ones need: the remap into the box (and its kinetic
    // jump) and the minimum-image displacement; the others' displacement is already known.
    for (std::int64_t i = i_first; i < i_last; ++i) {
      if (drift_flag_[i] == 0) {
        if (list_sized) max_disp2 = std::max(max_disp2, drift_disp2_[i]);
        continue;
      }
      const Vec3 v_before = p_.v[i];
      if (box_.wrap(p_.x[i], p_.v[i])) {
        // The image that enters moves with the face: the remap changes the kinetic energy.
        remap_kinetic_[i] = 0.5 * p_.mass[i] * (norm2(p_.v[i]) - norm2(v_before));
        crossed = 1;
      }
      if (list_sized) max_disp2 = std::max(max_disp2, norm2(box_.minimum_image(p_.x[i] - x_build[i]).dr));
    }
  }
  if (bad) report_fault();
  double remap_work = 0.0;
  if (crossed)  // rare: summed in particle order, so the thread count cannot change it
    for (double& e : remap_kinetic_) {
      remap_work += e;
      e = 0.0;
    }
  if (!list_sized || neighbors_.exceeds_skin(max_disp2, box_)) rebuild_neighbors();
  const double power_before = boundary_power_;
  compute_forces(dt_, false, half);  // includes the second half kick
  boundary_work_ += 0.5 * (power_before + boundary_power_) * dt_ + remap_work;
  ++step_;
  time_ += dt_;
}

// One pair: rotate the pointers of a bonded pair over the drift, break, clamp, form, and
// evaluate its forces. Returns true when the pair contributes forces; `out.lost` is always set.
// Always inlined into the pass, for the same reason as step_bonded_contact.
[[gnu::always_inline]] inline bool Simulation::evaluate_pair(std::size_t k, double dt_drift, bool initial, PairOutcome& out) {
  out.lost = {};
  const NeighborPair& pr = neighbors_.pairs()[k];
  const std::uint32_t i = pr.i, j = pr.j;
  const ImageVector im = box_.minimum_image(p_.x[i] - p_.x[j]);
  // Most listed pairs are apart and stay apart: one comparison settles them.
  const bool bonded = contacts_.bonded(k);
  if (!bonded) {
    const double reach = (p_.radius[i] + p_.radius[j]) * (1.0 + (initial ? settings_.initial_contact_tolerance : 0.0));
    if (norm2(im.dr) > reach * reach) return false;
  }
  const std::size_t table = p_.species[i] * n_species_ + p_.species[j];
  const PairConstants& pc = pair_table_[table];
  const PairGeometry g{im.dr, box_.image_velocity(p_.v[i] - p_.v[j], im.shift), p_.radius[i], p_.radius[j]};
  ContactState s = contacts_.state(k);  // stored back below wherever the pair stays or becomes a contact
  out.r12 = g.r12;
  out.boundary_power = 0.0;
  const bool across = (im.shift[0] | im.shift[1] | im.shift[2]) != 0;
  auto boundary_power = [&](const Vec3& f) { return boundary_power_of(f, im.shift); };

  if (bonded && !settings_.plain_contact_pass) {
    // The fast path: the whole step of the contact in one pass (contact_step.hpp).
    const physics::BondedStep r =
        physics::step_bonded_contact(pc, damping_table_[table], g, p_.omega[i], p_.omega[j], dt_drift, s);
    out.lost.sliding = r.loss.sliding;
    out.lost.rolling = r.loss.rolling;
    out.lost.twisting = r.loss.twisting;
    if (r.broken) {
      out.lost.normal = r.normal_loss;
      contacts_.set_bonded(k, false);
      return false;
    }
    contacts_.set_state(k, s);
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
    physics::advance_contact_state(s, p_.omega[i], p_.omega[j], physics::midstep_normal(g, dt_drift), dt_drift);
    if (physics::is_broken(pc, delta)) {
      // Breaking releases what the contact held: the JKR energy at the breaking point (the
      // last point of the branch) and whatever the springs stored.
      const physics::ContactEnergy springs = physics::spring_energy(pc, g, s);
      out.lost.normal = pc.F_c * pc.delta_c * physics::jkr::energy_over_Fc_deltac(physics::jkr::kXBreak);
      out.lost.sliding = springs.sliding;
      out.lost.rolling = springs.rolling;
      out.lost.twisting = springs.twisting;
      contacts_.set_bonded(k, false);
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
    contacts_.set_bonded(k, true);
    out.lost.normal = -physics::jkr_normal_energy(pc, std::max(delta, -pc.delta_c));
  }
  out.forces = physics::contact_forces(pc, damping_table_[table], g, s);  // updates the JKR warm start
  contacts_.set_state(k, s);
  out.lost.damping = out.forces.damping_power * dt_drift;
  if (across) out.boundary_power = boundary_power(out.forces.force_on_1);
  return true;
}

// Which particles need the slot gather on `threads` threads. Thread t owns the particles of
// a contiguous range of blocks and evaluates the pairs whose first particle it owns; a
// particle is "shared" when some pair whose first particle belongs to another thread also
// touches it. Every other particle receives all its pairs from its own thread, in pair order.
void Simulation::assign_owners(int threads) {
  const std::size_t n = p_.size();
  const std::size_t nblocks = block_begin_.size() - 1;
  owners_for_threads_ = threads;
  owned_blocks_.assign(static_cast<std::size_t>(threads) + 1, 0);
  for (int t = 0; t <= threads; ++t)
    owned_blocks_[static_cast<std::size_t>(t)] = nblocks * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads);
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
  for (const NeighborPair& pr : neighbors_.pairs())
    if (owner_of[pr.i] != owner_of[pr.j]) shared_[pr.j] = 1;
  for (std::size_t i = 0; i < n; ++i)
    if (shared_[i]) shared_particles_.push_back(static_cast<std::uint32_t>(i));
}

// One pass over the neighbour pairs, accumulating forces, torques, energies and the virial.
double Simulation::boundary_power_of(const Vec3& f, const std::array<int, 3>& shift) const {
  const Vec3& rate = box_.length_rate();
  return f.x * (shift[0] * rate.x) + f.y * (shift[1] * rate.y) + f.z * (shift[2] * rate.z);
}

void Simulation::step_batch(std::size_t k_first, std::size_t k_last, double dt_drift, physics::BondedBatch& batch,
                            physics::BondedBatch& slips, int* slip_lane_of) {
  const auto& pairs = neighbors_.pairs();
  const int n = static_cast<int>(k_last - k_first);
  // The next chunk's states, which the batch reads and writes after this one: a prefetch
  // into the cache while this chunk runs (the table outgrows the cache for N >~ 10^4).
  if (k_last + physics::BondedBatch::kCapacity <= contacts_.size()) {
    const physics::ContactStateArrays next = contacts_.states_from(k_last);
    for (int l = 0; l < physics::BondedBatch::kCapacity; l += 8)
      for (double* a : {next.n1x, next.n1y, next.n1z, next.n2x, next.n2y, next.n2z, next.twist, next.x_jkr})
        __builtin_prefetch(a + l, 1);
  }
  for (int l = 0; l < n; ++l) {
    const std::size_t k = k_first + static_cast<std::size_t>(l);
    // A pair apart keeps its lane, skipped (its state is not touched).
    const bool bonded = contacts_.bonded(k);
    batch.in_contact[l] = bonded ? 1.0 : 0.0;
    if (!bonded) continue;
    const std::uint32_t i = pairs[k].i, j = pairs[k].j;
    // The batch takes the minimum image and the image velocity as evaluate_pair() does.
    const Vec3 dx = p_.x[i] - p_.x[j];
    const Vec3 dv = p_.v[i] - p_.v[j];
    batch.rx[l] = dx.x; batch.ry[l] = dx.y; batch.rz[l] = dx.z;
    batch.vx[l] = dv.x; batch.vy[l] = dv.y; batch.vz[l] = dv.z;
    const Vec3& w1 = p_.omega[i];
    const Vec3& w2 = p_.omega[j];
    batch.w1x[l] = w1.x; batch.w1y[l] = w1.y; batch.w1z[l] = w1.z;
    batch.w2x[l] = w2.x; batch.w2y[l] = w2.y; batch.w2z[l] = w2.z;
  }
  physics::step_bonded_batch_in_box(pair_table_[0], damping_table_[0], dt_drift, batch, contacts_.states_from(k_first), n,
                                    box_.length(), box_.length_rate());
  // The contacts whose one event is a rolling slip, again from their states before the step
  // (which the batch left in the table).
  int m = 0;
  for (int l = 0; l < n; ++l) {
    if (batch.needs_scalar[l] != 2.0) continue;
    slips.rx[m] = batch.rx[l]; slips.ry[m] = batch.ry[l]; slips.rz[m] = batch.rz[l];
    slips.vx[m] = batch.vx[l]; slips.vy[m] = batch.vy[l]; slips.vz[m] = batch.vz[l];
    slips.w1x[m] = batch.w1x[l]; slips.w1y[m] = batch.w1y[l]; slips.w1z[m] = batch.w1z[l];
    slips.w2x[m] = batch.w2x[l]; slips.w2y[m] = batch.w2y[l]; slips.w2z[m] = batch.w2z[l];
    slips.set_state(m, contacts_.state(k_first + static_cast<std::size_t>(l)));
    slip_lane_of[l] = m++;
  }
  if (m > 0) physics::step_rolling_slip_batch(pair_table_[0], damping_table_[0], dt_drift, slips, m);
}

void Simulation::compute_forces(double dt_drift, bool initial, double kick_dt) {
  const auto& pairs = neighbors_.pairs();
  const int threads = thread_count();
  if (owners_for_threads_ != threads) assign_owners(threads);
  const bool any_shared = !shared_particles_.empty();
  // The batch path needs one set of pair constants for the whole batch: one species.
  const bool use_batch = settings_.batch_contact_pass && !settings_.plain_contact_pass && n_species_ == 1;
  if (batches_.size() < 2 * static_cast<std::size_t>(threads)) batches_.resize(2 * static_cast<std::size_t>(threads));

  // Phase 1, one range of blocks per thread: each pair adds its forces straight into the
  // particles that only this thread touches (the same additions in the same pair order as on
  // one thread) and into its slot where a shared particle needs it; each block sums its pairs'
  // energies, losses and virial in pair order. Then the thread's own particles get their
  // closing half kick. On one thread nothing is shared: a plain scatter.
  const std::size_t nblocks = block_begin_.size() - 1;
  block_sums_.resize(nblocks);
#pragma omp parallel num_threads(threads)
  for (int t = omp_get_thread_num(); t < threads; t += omp_get_num_threads()) {
    const std::size_t b_first = owned_blocks_[static_cast<std::size_t>(t)];
    const std::size_t b_last = owned_blocks_[static_cast<std::size_t>(t) + 1];
    const std::size_t i_first = std::min(b_first * kParticleBlock, p_.size());
    const std::size_t i_last = std::min(b_last * kParticleBlock, p_.size());
    for (std::size_t i = i_first; i < i_last; ++i) {
      p_.force[i] = Vec3{};
      p_.torque[i] = Vec3{};
    }
    physics::BondedBatch& batch = batches_[2 * static_cast<std::size_t>(t)];
    physics::BondedBatch& slips = batches_[2 * static_cast<std::size_t>(t) + 1];
    if (use_batch)  // one species: every lane has the same radii
      for (int l = 0; l < physics::BondedBatch::kCapacity; ++l)
        batch.r1[l] = batch.r2[l] = slips.r1[l] = slips.r2[l] = p_.radius[0];
    int slip_lane_of[physics::BondedBatch::kCapacity];
    for (std::size_t b = b_first; b < b_last; ++b) {
      BlockSums sums{};
      const std::size_t k_end = block_begin_[b + 1];
      // In chunks of a batch's capacity: the bonded pairs of a chunk are stepped together
      // (step_batch), then every pair of the chunk is summed in pair order as before.
      for (std::size_t k_chunk = block_begin_[b]; k_chunk < k_end; k_chunk += physics::BondedBatch::kCapacity) {
        const std::size_t k_chunk_end = std::min(k_chunk + physics::BondedBatch::kCapacity, k_end);
        if (use_batch) step_batch(k_chunk, k_chunk_end, dt_drift, batch, slips, slip_lane_of);
        for (std::size_t k = k_chunk; k < k_chunk_end; ++k) {
          const std::uint32_t i = pairs[k].i, j = pairs[k].j;
          const bool shared_i = any_shared && shared_[i], shared_j = any_shared && shared_[j];
          const bool slot = shared_i || shared_j;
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
            if (!shared_j) {
              p_.force[j] -= f;
              p_.torque[j] += t2;
            }
            if (slot) {
              PairWork& w = work_[k];
              w.force_on_1 = f;
              w.torque_on_1 = t1;
              w.torque_on_2 = t2;
            }
          };
          // A contact stepped by a batch: no losses but the rolling slip's (the one-contact path
          // adds zeros for the others, which leaves sums of non-negative terms bit for bit as
          // they are). Its state is in the table already.
          auto take_lane = [&](const physics::BondedBatch& bb, int l, const std::array<int, 3>& shift) {
            if (slot) work_[k].active = 1;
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
          // Lanes of pairs apart are marked 1, and go through evaluate_pair (which forms contacts).
          const int lane = static_cast<int>(k - k_chunk);
          if (use_batch && batch.needs_scalar[lane] == 0.0) {
            take_lane(batch, lane, batch_shift(lane));
            continue;
          }
          if (use_batch && batch.needs_scalar[lane] == 2.0 && slips.needs_scalar[slip_lane_of[lane]] == 0.0) {
            const int m = slip_lane_of[lane];
            sums.lost.rolling += slips.loss_rolling[m];
            contacts_.set_state(k, slips.state(m));
            take_lane(slips, m, batch_shift(lane));
            continue;
          }
          PairOutcome o;
          const bool active = evaluate_pair(k, dt_drift, initial, o);
          sums.lost.normal += o.lost.normal;
          sums.lost.sliding += o.lost.sliding;
          sums.lost.rolling += o.lost.rolling;
          sums.lost.twisting += o.lost.twisting;
          if (slot) work_[k].active = active;
          if (!active) continue;
          add_active(o.r12, o.forces.force_on_1, o.forces.torque_on_1, o.forces.torque_on_2, o.forces.energy, o.lost.damping,
                     o.boundary_power);
        }
      }
      block_sums_[b] = sums;
    }
    if (kick_dt != 0.0)
      for (std::size_t i = i_first; i < i_last; ++i) {
        if (any_shared && shared_[i]) continue;
        p_.v[i] += p_.force[i] * (kick_dt * inv_mass_[i]);
        p_.omega[i] += p_.torque[i] * (kick_dt * inv_inertia_[i]);
      }
  }

  // Phase 2 (only where particles are shared): each shared particle sums the slots of its
  // pairs in pair order, which is again the one-thread order, then gets its half kick.
  if (any_shared) {
    const std::int64_t n_shared = static_cast<std::int64_t>(shared_particles_.size());
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t s = 0; s < n_shared; ++s) {
      const std::size_t i = shared_particles_[static_cast<std::size_t>(s)];
      Vec3 f, t;
      for (std::uint32_t e = pairs_of_start_[i]; e < pairs_of_start_[i + 1]; ++e) {
        const PairWork& w = work_[pairs_of_[e].pair];
        if (!w.active) continue;
        if (pairs_of_[e].first) {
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
        p_.v[i] += f * (kick_dt * inv_mass_[i]);
        p_.omega[i] += t * (kick_dt * inv_inertia_[i]);
      }
    }
  }

  // Phase 3: the block sums, in block order.
  elastic_ = {};
  virial_ = {};
  boundary_power_ = 0.0;
  for (const BlockSums& b : block_sums_) {
    boundary_power_ += b.boundary_power;
    ledger_.normal += b.lost.normal;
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

double Simulation::translational_kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) e += 0.5 * p_.mass[i] * norm2(p_.v[i]);
  return e;
}

double Simulation::rotational_kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) e += 0.5 * p_.inertia[i] * norm2(p_.omega[i]);
  return e;
}

Sym3 Simulation::stress() const {
  Sym3 kin{};
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const Vec3& v = p_.v[i];
    const double m = p_.mass[i];
    kin[0] += m * v.x * v.x;
    kin[1] += m * v.y * v.y;
    kin[2] += m * v.z * v.z;
    kin[3] += m * v.x * v.y;
    kin[4] += m * v.x * v.z;
    kin[5] += m * v.y * v.z;
  }
  Sym3 s{};
  const double V = box_.volume();
  for (int c = 0; c < 6; ++c) s[c] = -(kin[c] + virial_[c]) / V;
  return s;
}

double Simulation::filling_factor() const {
  double solid = 0.0;
  for (double r : p_.radius) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return solid / box_.volume();
}

std::size_t Simulation::contact_count() const {
  return contacts_.bonded_count();
}

Vec3 Simulation::linear_momentum() const {
  Vec3 P;
  for (std::size_t i = 0; i < p_.size(); ++i) P += p_.mass[i] * p_.v[i];
  return P;
}

Vec3 Simulation::angular_momentum() const {
  Vec3 L;
  for (std::size_t i = 0; i < p_.size(); ++i)
    L += p_.mass[i] * cross(p_.x[i], p_.v[i]) + p_.inertia[i] * p_.omega[i];
  return L;
}

}  // namespace dustagg
