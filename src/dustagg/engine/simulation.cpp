#include "dustagg/engine/simulation.hpp"

#include <algorithm>
#include <atomic>
#include <thread>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numbers>
#include <omp.h>
#include <stdexcept>
#include <string>

namespace dustagg {

using physics::PairConstants;

Simulation::Simulation(Particles particles, const PeriodicBox& box, const SimulationSettings& settings)
    : p_(std::move(particles)), box_(box), settings_(settings) {
  setup_species_and_neighbors();
  compute_forces(0.0, true);
}

Simulation::Simulation(const SimulationState& saved, const SimulationSettings& settings)
    : box_(saved.box_length, saved.box_length_rate), settings_(settings) {
  if (!saved.material.empty() && saved.material.size() != saved.x.size())
    throw std::invalid_argument("the saved state's material indices do not match its particles");
  for (std::size_t i = 0; i < saved.x.size(); ++i) {
    const std::uint8_t k = saved.material.empty() ? 0 : saved.material[i];
    if (k > settings.other_materials.size())
      throw std::invalid_argument("the saved state's monomer " + std::to_string(i) + " is of material " + std::to_string(k) +
                                  ", but the run has " + std::to_string(settings.other_materials.size() + 1) + " material(s)");
    p_.add(saved.x[i], saved.v[i], saved.omega[i], saved.radius[i], settings.material_of(k).density_kg_m3, k);
  }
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
  if (std::any_of(p_.material.begin(), p_.material.end(), [](std::uint8_t k) { return k != 0; })) s.material = p_.material;
  const auto& pairs = neighbors_.pairs();
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (contacts_.bonded(k)) s.contacts.push_back({pairs[k].i, pairs[k].j, contacts_.state(k)});
  return s;
}

void Simulation::setup_species_and_neighbors() {
  for (std::size_t k = 0; k <= settings_.other_materials.size(); ++k) {
    const auto errors = physics::validate(settings_.material_of(static_cast<std::uint8_t>(k)));
    if (!errors.empty()) throw std::invalid_argument("material " + std::to_string(k) + ": " + errors.front());
  }
  if (settings_.other_materials.size() > 254) throw std::invalid_argument("a mix has at most 255 materials");
  if (p_.size() == 0) throw std::invalid_argument("no particles");
  if (p_.material.size() != p_.size()) p_.material.assign(p_.size(), 0);

  // One species per distinct (material, radius), each that material at that radius.
  std::map<std::pair<std::uint8_t, double>, std::uint16_t> species_of;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (!(p_.radius[i] > 0.0)) throw std::invalid_argument("particle radius must be positive");
    if (p_.material[i] > settings_.other_materials.size())
      throw std::invalid_argument("monomer " + std::to_string(i) + " is of material " + std::to_string(p_.material[i]) +
                                  ", but the run has " + std::to_string(settings_.other_materials.size() + 1) + " material(s)");
    species_of.emplace(std::make_pair(p_.material[i], p_.radius[i]), 0);
  }
  if (species_of.size() > 256)
    throw std::invalid_argument("more than 256 distinct (material, radius) species: bin the radii first");
  std::vector<physics::MaterialInputs> species;
  double r_max = 0.0;
  for (auto& [key, id] : species_of) {
    id = static_cast<std::uint16_t>(species.size());
    physics::MaterialInputs m = settings_.material_of(key.first);
    m.radius_m = key.second;
    species.push_back(m);
    r_max = std::max(r_max, key.second);
  }
  n_species_ = static_cast<std::uint16_t>(species.size());
  for (std::size_t i = 0; i < p_.size(); ++i) p_.species[i] = species_of.at({p_.material[i], p_.radius[i]});
  update_per_particle_constants();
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
  // The time unit t_c: that of the species pair with the shortest contact time, so that a
  // step in units of t_c resolves the fastest contact present. For identical monomers of the
  // material's radius it is the material's own t_c.
  base_ = pair_table_[0];
  for (const PairConstants& pc : pair_table_)
    if (pc.t_c < base_.t_c) base_ = pc;
  dt_ = settings_.dt_over_tc * base_.t_c;

  // Unlike monomers: each pair listed within its own range r_i + r_j + (the largest delta_c)
  // + skin, not within the largest monomers' (with log-normal radii of relative sd 0.47, 34
  // listed pairs per contact, each stepped for nothing; the pairs left out never touch
  // before the next build, so the results keep their bits).
  const bool pair_ranges = n_species_ > 1 && settings_.tuning.pair_ranges;
  double max_delta_c = 0.0;
  for (const PairConstants& pc : pair_table_) max_delta_c = std::max(max_delta_c, pc.delta_c);
  if (pair_ranges) max_cut = std::max(max_cut, 2.0 * r_max + max_delta_c);
  max_radius_ = r_max;
  neighbors_ = VerletList(max_cut, settings_.tuning.skin_over_radius * r_max);
  if (pair_ranges) neighbors_.set_reach(p_.radius, max_delta_c);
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

// The skin of the coming build (EngineTuning::adaptive_skin): halfway, in ratio, from the
// last skin towards the one that balances a build against the pairs apart it adds.
void Simulation::adapt_skin() {
  const double base = settings_.tuning.skin_over_radius * max_radius_;
  const std::uint64_t lasted = step_ - last_build_step_;
  const bool measured = neighbors_.build_count() > 0 && lasted > 0;
  last_build_step_ = step_;
  if (!settings_.tuning.adaptive_skin || !measured) return;
  constexpr double kBuildOverPairsApart = 14.0;  // K: a build's steps over a unit of skin's share of a step
  const double s = neighbors_.skin() / max_radius_;
  const double target = std::sqrt(kBuildOverPairsApart * s / static_cast<double>(lasted));
  const double next = std::clamp(std::sqrt(s * target) * max_radius_, 0.5 * base, 4.0 * base);
  neighbors_.set_skin_for_next_build(next);
}

void Simulation::rebuild_neighbors() {
  // The table of before the build stays as the source of the carry-over (and its memory is
  // reused by the next build's table, as the list reuses its own).
  std::swap(contacts_, previous_contacts_);
  adapt_skin();
  neighbors_.build(p_.x, box_, thread_count());
  const auto& pairs = neighbors_.pairs();
  const auto& old_pairs = neighbors_.previous_pairs();
  const ContactTable& old_contacts = previous_contacts_;
  const std::size_t np = pairs.size();
  contacts_.resize(np);
  pair_gap_m_.resize(np);
  // Both lists are sorted by (i, j): each thread carries over the contacts of its range of
  // the new pairs in one merge, from the old pairs of the same span of (i, j) (the first
  // thread's span open below, the last's above), and takes its pairs' gaps. Each entry is
  // written alike on any thread count; on several, each range lands in the cache of a thread
  // (on one, a serial merge and the serial sweeps of the gaps took 0.3 ms of a rebuild at N =
  // 16384, on two threads 0.5 ms, their data written by both cores).
  std::atomic<bool> lost{false};
  auto carry_over = [&](int member, int size) {
    const std::size_t k_first = np * static_cast<std::size_t>(member) / static_cast<std::size_t>(size);
    const std::size_t k_last = np * static_cast<std::size_t>(member + 1) / static_cast<std::size_t>(size);
    contacts_.clear(k_first, k_last);
    auto old_from = [&](std::size_t k) {  // the first old pair at or after new pair k
      return k < np ? static_cast<std::size_t>(std::lower_bound(old_pairs.begin(), old_pairs.end(), pairs[k]) - old_pairs.begin())
                    : old_pairs.size();
    };
    const std::size_t o_last = member + 1 == size ? old_pairs.size() : old_from(k_last);
    std::size_t k = k_first;
    for (std::size_t o = member == 0 ? 0 : old_from(k_first); o < o_last; ++o) {
      if (!old_contacts.bonded(o)) continue;
      while (k < k_last && pairs[k] < old_pairs[o]) ++k;
      if (k == k_last || !(pairs[k] == old_pairs[o])) {
        lost.store(true, std::memory_order_relaxed);
        return;
      }
      contacts_.set_bonded(k, true);
      contacts_.set_state(k, old_contacts.state(o));
    }
    for (std::size_t q = k_first; q < k_last; ++q)
      pair_gap_m_[q] = norm(box_.minimum_image(p_.x[pairs[q].i] - p_.x[pairs[q].j]).dr) - (p_.radius[pairs[q].i] + p_.radius[pairs[q].j]);
  };
  ThreadTeam::shared().run(thread_count(), carry_over);
  if (lost.load(std::memory_order_relaxed)) throw std::logic_error("neighbour rebuild lost a bonded pair: skin criterion violated");
  const std::size_t n = p_.size();
  owners_for_threads_ = 0;  // the pairs changed: assign_owners() again before the next pass
  const std::size_t nblocks = (n + kParticleBlock - 1) / kParticleBlock;
  block_begin_.resize(nblocks + 1);
  for (std::size_t b = 0; b <= nblocks; ++b) {
    const std::uint32_t first = static_cast<std::uint32_t>(std::min(b * kParticleBlock, n));
    block_begin_[b] = static_cast<std::uint32_t>(
        std::lower_bound(pairs.begin(), pairs.end(), NeighborPair{first, 0}) - pairs.begin());
  }
}

void Simulation::update_per_particle_constants() {
  inv_mass_.resize(p_.size());
  inv_inertia_.resize(p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i) {
    inv_mass_[i] = 1.0 / p_.mass[i];
    inv_inertia_[i] = 1.0 / p_.inertia[i];
  }
  solid_volume_ = 0.0;
  for (double r : p_.radius) solid_volume_ += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  min_radius_ = p_.radius.empty() ? 0.0 : *std::min_element(p_.radius.begin(), p_.radius.end());
  uniform_ = !p_.radius.empty() && settings_.tuning.uniform_monomer_drift;
  for (std::size_t i = 0; i < p_.size() && uniform_; ++i)
    uniform_ = inv_mass_[i] == inv_mass_[0] && inv_inertia_[i] == inv_inertia_[0] && p_.radius[i] == p_.radius[0];
}

void Simulation::refresh() {
  kinetic_blocks_step_ = UINT64_MAX;
  lookahead_step_ = UINT64_MAX;
  update_per_particle_constants();
  for (std::size_t i = 0; i < p_.size(); ++i) box_.wrap(p_.x[i], p_.v[i]);
  rebuild_neighbors();
  compute_forces(0.0, false);
}

double Simulation::closed_since_build(double max_disp2) const {
  if (!settings_.tuning.skip_pairs_apart_by_their_gap) return std::numeric_limits<double>::infinity();
  // The margin covers the rounding of the gaps and of the distances the tests would compute
  // (a few ulp of coordinates of at most a box's length), far below a millionth of a radius.
  return neighbors_.closing_since_build(max_disp2, box_) * (1.0 + 1e-9) + 1e-6 * min_radius_;
}

int Simulation::thread_count() const {
  const std::size_t per = std::max<std::size_t>(settings_.tuning.min_particles_per_thread, 1);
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
// kUniform: every monomer has the 1/m, 1/I and radius of `same` (the usual single-size
// aggregate), which the loop then takes from registers instead of three arrays: the same
// values, so the same bits, for 24 bytes less to read per monomer (the loop is bound by
// memory; 1.07x at N = 4096 and 1.03x at 16384 on one thread, docs/performance.md).
struct UniformMonomer {
  double inv_mass = 0.0, inv_inertia = 0.0, radius = 0.0;
};
template <bool kUniform>
[[gnu::noinline]] int kick_and_drift(std::int64_t i_first, std::int64_t i_last, double half_dt, double dt, double limit2,
                                     const Vec3& length, Particles& p, const double* __restrict inv_mass,
                                     const double* __restrict inv_inertia, const UniformMonomer same, const Vec3* x_ref,
                                     double* __restrict disp2) {
  Vec3* __restrict x = p.x.data();
  Vec3* __restrict v = p.v.data();
  Vec3* __restrict omega = p.omega.data();
  Vec3* __restrict force = p.force.data();
  Vec3* __restrict torque = p.torque.data();
  const double* __restrict radius = p.radius.data();
  const Vec3 half_length = {0.5 * length.x, 0.5 * length.y, 0.5 * length.z};
  int bad = 0;
#pragma GCC ivdep
  for (std::int64_t i = i_first; i < i_last; ++i) {
    v[i] += force[i] * (half_dt * (kUniform ? same.inv_mass : inv_mass[i]));
    omega[i] += torque[i] * (half_dt * (kUniform ? same.inv_inertia : inv_inertia[i]));
    // The kick was the last use of the force: zero it for the contact pass to add into
    // (here, while it is in the cache, rather than in a pass of its own).
    force[i] = Vec3{};
    torque[i] = Vec3{};
    const Vec3 dx = v[i] * dt;
    const double r = kUniform ? same.radius : radius[i];
    bad |= static_cast<int>(!(norm2(dx) <= limit2 * r * r)) | static_cast<int>(!std::isfinite(norm2(omega[i])));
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
    disp2[i] = (outside | far) ? -1.0 : norm2(d);  // -1: marked (a norm is never negative, nor NaN unmarked)
  }
  return bad;
}

}  // namespace

void Simulation::step() {
  const double t_start = omp_get_wtime();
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
  // Each member writes its own entry (no reset here: a line written by this thread would then
  // cross to the thread that writes it next).
  if (drift_parts_.size() != static_cast<std::size_t>(threads)) drift_parts_.assign(static_cast<std::size_t>(threads), DriftPart{});
  drift_disp2_.resize(p_.size());
  // Without a valid list there is no displacement to measure (the list is rebuilt anyway):
  // measure from the origin, into an array of its own (x_ref must not alias the positions).
  if (!list_sized) no_list_ref_.assign(p_.size(), Vec3{});
  const Vec3* x_ref = list_sized ? x_build.data() : no_list_ref_.data();
  // On several threads with a list to test, the contact pass follows the drift in the same
  // region unless the list must be rebuilt (settings: one_region_per_step). Its set-up comes
  // first, serially: the threads' split it may move is the drift's split too.
  const bool one_region = settings_.tuning.one_region_per_step && threads > 1 && list_sized;
  PassPlan plan;
  if (one_region) {
    plan = plan_pass(dt_, false, half, true, true);
  }
  // Where the look-ahead (simulation.hpp) bounds this step's displacements within the skin,
  // the pass follows each thread's drift without a barrier, and the halo entries are written
  // before the drift. The box's change over the step widens the bound (a remap moves a monomer
  // by the box's length, which changes by that much). The look-ahead must also pass the
  // drift's own check (no monomer over the step's limit, every speed finite): the passes must
  // not meet a state that the step then refuses.
  bool without_barrier = false;
  double moved = 0.0;  // the look-ahead's bound on this step's largest displacement since the build [m]
  if (one_region && settings_.tuning.pass_after_own_drift && (plan.use_halo || !plan.any_shared) &&
      lookahead_step_ == step_ && lookahead_kick_dt_ == half && std::isfinite(lookahead_max_v2_) &&
      dt_ * dt_ * lookahead_max_v2_ < limit * limit * min_radius_ * min_radius_ * (1.0 - 1e-6)) {
    moved = (std::sqrt(last_max_disp2_) + dt_ * std::sqrt(lookahead_max_v2_)) * (1.0 + 1e-9) + dt_ * norm(box_.length_rate());
    without_barrier = !neighbors_.exceeds_skin(moved * moved, box_);
  }
  if (without_barrier) {
    plan.closed_since_build_m = closed_since_build(moved * moved);
    if (halo_ready_.size() < static_cast<std::size_t>(threads)) halo_ready_ = std::vector<HaloReady>(static_cast<std::size_t>(threads));
    if (plan.balance) drift_began_s_.resize(static_cast<std::size_t>(threads));
    plan.after_own_drift = plan.balance;
  }
  bool passed = false;  // the pass ran in the region
  // Where the stress was read after the last step (a stretch or a compression reads it every
  // step), each thread sums the kinetic tensor of its own blocks at the end of the pass, in
  // this region, rather than in a region of its own when the stress is read. Its blocks'
  // velocities are final there: it kicked all of them itself (the owners' gather).
  const bool kinetic_wanted = one_region && stress_read_at_step_ == step_ && (plan.owner_gathers || !plan.any_shared);
  bool kinetic_done = false;
  if (kinetic_wanted) kinetic_blocks_.resize(block_begin_.size() - 1);
  double t_pass = 0.0, t_gather = 0.0;
  const double power_before = boundary_power_;
  // The timeline's readings (time_thread_phases), in the steps whose passes follow the drifts.
  const bool time_phases = time_phases_ && without_barrier;
  if (time_phases && timeline_.threads.size() < static_cast<std::size_t>(threads)) timeline_.threads.resize(static_cast<std::size_t>(threads));
  int team_size = 1;  // the threads the region got (a busy team gives one; the timeline then skips the step)
  const double t_requested = time_phases ? omp_get_wtime() : 0.0;
  ThreadTeam::shared().run(threads, [&](int member, int size) {
    const std::int64_t nt = size, t = member;
    // This thread's checks, combined after the region (| and max: the same in any order).
    DriftPart& mine = drift_parts_[static_cast<std::size_t>(t)];
    int bad = 0, crossed = 0;
    double max_disp2 = 0.0;
    auto leave_checks = [&] {
      mine.bad = bad;
      mine.crossed = crossed;
      mine.max_disp2 = max_disp2;
    };
    if (t == 0) team_size = size;
    ThreadPhases* phases = time_phases && nt == threads ? &timeline_.threads[static_cast<std::size_t>(t)] : nullptr;
    if (phases) phases->entered_s += omp_get_wtime() - t_start;
    const auto [b_first, b_last] = blocks_of_thread(static_cast<std::size_t>(t), static_cast<std::size_t>(nt));
    const std::int64_t i_first = std::min<std::int64_t>(static_cast<std::int64_t>(b_first * kParticleBlock), n);
    const std::int64_t i_last = std::min<std::int64_t>(static_cast<std::int64_t>(b_last * kParticleBlock), n);
    // The kicks and the drift of this thread's monomers in one vectorised loop, which also
    // marks the few that crossed a face or moved by over half a box since the list's build.
    // With ordinary stores, this thread's halo lines, which another core read in the last
    // pass: asked for now, to write, all at once, rather than each by its store in turn.
    if (one_region && plan.use_halo && nt == plan.threads && !settings_.tuning.halo_streaming_stores)
      prefetch_halo_of(static_cast<int>(t));
    const bool ahead = without_barrier && nt == plan.threads;  // the same for every thread of the team
    if (ahead && plan.after_own_drift) drift_began_s_[static_cast<std::size_t>(t)].s = omp_get_wtime();
    if (ahead && plan.use_halo) {
      fill_halo_ahead_of(static_cast<int>(t), half, dt_);
      halo_ready_[static_cast<std::size_t>(t)].step.store(step_, std::memory_order_release);
    }
    if (phases) phases->halo_written_s += omp_get_wtime() - t_start;
    const UniformMonomer same = uniform_ ? UniformMonomer{inv_mass_[0], inv_inertia_[0], p_.radius[0]} : UniformMonomer{};
    auto drift = uniform_ ? kick_and_drift<true> : kick_and_drift<false>;
    // In pieces of a block (the same bits): 1.00-1.02x of one loop over the range in the same
    // build; builds differ by more than that with where their code lies (docs/performance.md,
    // "Code placement").
    const std::int64_t piece = static_cast<std::int64_t>(kParticleBlock);
    for (std::int64_t from = i_first; from < i_last; from += piece)
      bad |= drift(from, std::min(i_last, from + piece), half, dt_, limit * limit, box_.length(), p_, inv_mass_.data(),
                   inv_inertia_.data(), same, x_ref, drift_disp2_.data());
    // Then, one by one, what the marked ones need: the remap into the box (and its kinetic
    // jump) and the minimum-image displacement; the others' displacement is already known.
    for (std::int64_t i = i_first; i < i_last; ++i) {
      if (drift_disp2_[i] >= 0.0) {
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
    if (phases) phases->drifted_s += omp_get_wtime() - t_start;
    if (ahead) {
      // The pass reads the later threads' monomers from their halo entries only (with mirrors
      // also the earlier threads').
      const int me = static_cast<int>(t), team = static_cast<int>(nt);
      // A short spin (that thread writes them first thing), then yielding the CPU: where another
      // job shares it, that thread may be waiting for this one's CPU.
      if (plan.use_halo) {
        for (int u = plan.mirrors ? 0 : me + 1; u < team; ++u)
          for (int spins = 0; u != me && halo_ready_[static_cast<std::size_t>(u)].step.load(std::memory_order_acquire) != step_; ++spins) {
            if (spins < 4096) __builtin_ia32_pause();
            else std::this_thread::yield();
          }
      }
      if (phases) phases->halo_read_s += omp_get_wtime() - t_start;
      if (me == 0 || plan.time_threads) mine.pass_began_s = omp_get_wtime();
      pass_in_team(plan, me, team, t_gather, true);
      if (kinetic_wanted)
        for (std::size_t kb = b_first; kb < b_last; ++kb) kinetic_blocks_[kb] = kinetic_of_block(kb);
      if (phases) phases->passed_s += omp_get_wtime() - t_start;
      if (me == 0) {
        passed = true;
        kinetic_done = kinetic_wanted;
      }
    } else if (one_region) {
      // Every thread needs the whole step's checks before the pass: each leaves its own,
      // and after the barrier each reads them all, so that all decide alike. Its halo
      // entries go before the same barrier (unused if the pass does not follow).
      const int me = static_cast<int>(t), team = static_cast<int>(nt);
      const bool halo_now = plan.use_halo && team == plan.threads;  // each fills what it drifted
      if (halo_now) fill_halo_of(me);
      leave_checks();
      ThreadTeam::shared().barrier();
      int any_bad = 0;
      double largest = 0.0;
      for (int u = 0; u < team; ++u) {
        any_bad |= drift_parts_[static_cast<std::size_t>(u)].bad;
        largest = std::max(largest, drift_parts_[static_cast<std::size_t>(u)].max_disp2);
      }
      const bool pass_now = !any_bad && !neighbors_.exceeds_skin(largest, box_);
      if (pass_now) {
        if (me == 0 || plan.time_threads) mine.pass_began_s = omp_get_wtime();
        pass_in_team(plan, me, team, t_gather, halo_now);
        if (kinetic_wanted && team == plan.threads) {
          const auto [kb_first, kb_last] = blocks_of_thread(static_cast<std::size_t>(t), static_cast<std::size_t>(nt));
          for (std::size_t kb = kb_first; kb < kb_last; ++kb) kinetic_blocks_[kb] = kinetic_of_block(kb);
        }
      }
      if (me == 0) {
        passed = pass_now;
        kinetic_done = pass_now && kinetic_wanted && team == plan.threads;
      }
    }
    if (ahead || !one_region) leave_checks();  // (one region without the look-ahead: before its barrier)
  });
  for (int u = 0; u < team_size; ++u) {
    const DriftPart& part = drift_parts_[static_cast<std::size_t>(u)];
    bad |= part.bad;
    crossed |= part.crossed;
    max_disp2 = std::max(max_disp2, part.max_disp2);
  }
  // The pass began with the first thread's (where each thread timed its own, every thread's
  // busy time then lies within the pass's; a thread may start before the first member).
  if (passed) {
    t_pass = drift_parts_[0].pass_began_s;
    if (plan.time_threads)
      for (int u = 1; u < team_size; ++u) t_pass = std::min(t_pass, drift_parts_[static_cast<std::size_t>(u)].pass_began_s);
  }
  const bool timed_step = time_phases && passed && team_size == threads;
  if (timed_step) {
    timeline_.requested_s += t_requested - t_start;
    timeline_.joined_s += omp_get_wtime() - t_start;
  }
  if (bad) report_fault();
  // The bound held (it cannot fail: the triangle inequality); were it to, the pass would
  // have used a list the one-thread run rebuilds first.
  if (without_barrier && passed && neighbors_.exceeds_skin(max_disp2, box_))
    throw std::logic_error("step: the displacement look-ahead did not bound the drift");
  double remap_work = 0.0;
  if (crossed)  // rare: summed in particle order, so the thread count cannot change it
    for (double& e : remap_kinetic_) {
      remap_work += e;
      e = 0.0;
    }
  const double t_drifted = passed ? t_pass : omp_get_wtime();
  timings_.drift_s += t_drifted - t_start;
  if (passed) {
    end_pass(plan, t_pass, t_gather, omp_get_wtime());
  } else {
    double t_forces = t_drifted;
    if (!list_sized || neighbors_.exceeds_skin(max_disp2, box_)) {
      rebuild_neighbors();
      max_disp2 = 0.0;  // the list's positions are these
      t_forces = omp_get_wtime();
      timings_.neighbor_s += t_forces - t_drifted;
    }
    // Includes the second half kick (and times its phases).
    compute_forces(dt_, false, half, true, t_forces, closed_since_build(max_disp2));
  }
  ++timings_.steps;
  if (without_barrier && passed) ++timings_.steps_after_own_drift;
  kinetic_blocks_step_ = kinetic_done ? step_ + 1 : UINT64_MAX;
  // The pass's closing kick left the next drift's speeds (end_pass): the look-ahead for the next step.
  last_max_disp2_ = max_disp2;
  lookahead_step_ = neighbors_.valid_for(p_.size()) ? step_ + 1 : UINT64_MAX;
  boundary_work_ += 0.5 * (power_before + boundary_power_) * dt_ + remap_work;
  ++step_;
  time_ += dt_;
  if (timed_step) {
    ++timeline_.steps;
    timeline_.done_s += omp_get_wtime() - t_start;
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

namespace {

// sum_i m_i v_i v_i (xx, yy, zz, xy, xz, yz) over the monomers [first, last) in eight
// interleaved partial sums (lane l takes the monomers i = first + l mod 8 in order, the last
// (last - first) mod 8 go to lane 0), added pairwise at the end. A single running sum would
// make each addition wait for the one before.
// The eight lanes are two registers of four: lanes 0-3 and 4-7 never meet before the end, so
// each group of four monomers is loaded as the 12 doubles it is (three loads) and turned into
// x, y and z lanes by selections. The same additions in the same order as eight-wide lanes
// filled one element at a time, which needed 12 registers for the sums alone and spilled them
// on AVX2: 88 us against 20 us at N = 16384, 4.5% of a compression step
// (measured with GCC 12 on a Zen 3).
Sym3 kinetic_tensor_of(const Particles& p, std::size_t first, std::size_t last) {
  using Lanes4 = double __attribute__((vector_size(4 * sizeof(double))));
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "a group of four velocities is 12 consecutive doubles");
  Lanes4 xx[2]{}, yy[2]{}, zz[2]{}, xy[2]{}, xz[2]{}, yz[2]{};  // [0]: lanes 0-3, [1]: lanes 4-7
  const Vec3* __restrict v = p.v.data();
  const double* __restrict mass = p.mass.data();
  std::size_t i = first;
  for (; i + 8 <= last; i += 8)
    for (int h = 0; h < 2; ++h) {
      const std::size_t q = i + 4 * static_cast<std::size_t>(h);
      Lanes4 a, b, c, m;  // a = x0 y0 z0 x1, b = y1 z1 x2 y2, c = z2 x3 y3 z3
      std::memcpy(&a, reinterpret_cast<const char*>(v + q), sizeof a);
      std::memcpy(&b, reinterpret_cast<const char*>(v + q) + sizeof a, sizeof b);
      std::memcpy(&c, reinterpret_cast<const char*>(v + q) + 2 * sizeof a, sizeof c);
      std::memcpy(&m, mass + q, sizeof m);
      const Lanes4 vx = {a[0], a[3], b[2], c[1]}, vy = {a[1], b[0], b[3], c[2]}, vz = {a[2], b[1], c[0], c[3]};
      const Lanes4 mvx = m * vx, mvy = m * vy, mvz = m * vz;
      xx[h] += mvx * vx;
      yy[h] += mvy * vy;
      zz[h] += mvz * vz;
      xy[h] += mvx * vy;
      xz[h] += mvx * vz;
      yz[h] += mvy * vz;
    }
  for (; i < last; ++i) {
    const Vec3 u = v[i];
    const double m = mass[i];
    xx[0][0] += (m * u.x) * u.x;
    yy[0][0] += (m * u.y) * u.y;
    zz[0][0] += (m * u.z) * u.z;
    xy[0][0] += (m * u.x) * u.y;
    xz[0][0] += (m * u.x) * u.z;
    yz[0][0] += (m * u.y) * u.z;
  }
  auto total = [](const Lanes4* a) { return ((a[0][0] + a[0][1]) + (a[0][2] + a[0][3])) + ((a[1][0] + a[1][1]) + (a[1][2] + a[1][3])); };
  return {total(xx), total(yy), total(zz), total(xy), total(xz), total(yz)};
}

}  // namespace

std::pair<std::size_t, std::size_t> Simulation::blocks_of_thread(std::size_t t, std::size_t nt) const {
  const std::size_t nblocks = (p_.size() + kParticleBlock - 1) / kParticleBlock;
  if (owners_for_threads_ == static_cast<int>(nt) && owned_blocks_.size() == nt + 1 && owned_blocks_.back() == nblocks)
    return {owned_blocks_[t], owned_blocks_[t + 1]};
  return {nblocks * t / nt, nblocks * (t + 1) / nt};
}

Sym3 Simulation::kinetic_of_block(std::size_t b) const {
  return kinetic_tensor_of(p_, b * kParticleBlock, std::min((b + 1) * kParticleBlock, p_.size()));
}

// sum_i m_i v_i v_i per block of the contact pass's kParticleBlock monomers, the blocks then
// added in block order: a fixed order, so the same bits on any thread count (and, for up to
// one block, the bits of one sum over all monomers). On several threads each thread sums the
// blocks of blocks_of_thread(), whose velocities its closing half kick just wrote:
// summed on one thread, every step of a compression or a stretch pulled the other thread's
// velocities into its cache, and the other thread's next drift then waited for them (on two
// threads, the drift of the N = 16384 compression's first 20,000 steps took 2.4 s, 1.0 s
// without that sum).
Sym3 Simulation::kinetic_tensor() const {
  stress_read_at_step_ = step_;
  const std::size_t n = p_.size();
  const std::size_t nblocks = (n + kParticleBlock - 1) / kParticleBlock;
  if (nblocks <= 1) return kinetic_tensor_of(p_, 0, n);
  // This step's blocks, summed by their threads in the step's region (step()).
  if (kinetic_blocks_step_ == step_ && kinetic_blocks_.size() == nblocks) {
    Sym3 total = kinetic_blocks_[0];
    for (std::size_t b = 1; b < nblocks; ++b)
      for (int c = 0; c < 6; ++c) total[c] += kinetic_blocks_[b][c];
    return total;
  }
  std::vector<Sym3> block(nblocks);
  auto sum_blocks = [&](std::size_t b_first, std::size_t b_last) {
    for (std::size_t b = b_first; b < b_last; ++b) block[b] = kinetic_of_block(b);
  };
  const int threads = thread_count();
  if (threads > 1) {
    ThreadTeam::shared().run(threads, [&](int member, int size) {
      const auto [b_first, b_last] = blocks_of_thread(static_cast<std::size_t>(member), static_cast<std::size_t>(size));
      sum_blocks(b_first, b_last);
    });
  } else {
    sum_blocks(0, nblocks);
  }
  Sym3 total = block[0];
  for (std::size_t b = 1; b < nblocks; ++b)
    for (int c = 0; c < 6; ++c) total[c] += block[b][c];
  return total;
}

Sym3 Simulation::stress() const {
  const Sym3 kin = kinetic_tensor();
  Sym3 s{};
  const double V = box_.volume();
  for (int c = 0; c < 6; ++c) s[c] = -(kin[c] + virial_[c]) / V;
  return s;
}

double Simulation::filling_factor() const { return solid_volume_ / box_.volume(); }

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
