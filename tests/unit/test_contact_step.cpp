// The fast path of the contact pass (physics/contact_step.hpp) against the plain composition
// of the contact-law functions: contact by contact over random geometries that exercise every
// branch (elastic, each clamp, breaking, the JKR fold), and over whole runs of the engine.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <omp.h>

#include "dustagg/box/periodic_box.hpp"
#include "dustagg/core/random.hpp"
#include "dustagg/engine/contact_table.hpp"
#include "dustagg/generate/aggregate.hpp"
#include "dustagg/generate/small_cluster.hpp"
#include "dustagg/io/checksum.hpp"
#include "dustagg/io/state_file.hpp"
#include "dustagg/physics/contact_step.hpp"
#include "dustagg/physics/contact_step_batch.hpp"
#include "support/fixtures.hpp"
#include "support/same_bits.hpp"

using namespace dustagg;
using namespace dustagg::physics;
using dustagg::fixtures::same_bits;

namespace {

struct Plain {  // what the engine's plain path computes for one bonded pair
  bool broken = false;
  ContactForces forces;
  InelasticLoss loss;
};

Plain plain_step(const PairConstants& pc, double damping, const PairGeometry& g, const Vec3& w1,
                 const Vec3& w2, double dt, ContactState& s) {
  Plain out;
  advance_contact_state(s, w1, w2, midstep_normal(g, dt), dt);
  if (is_broken(pc, overlap(g))) {
    const ContactEnergy e = spring_energy(pc, g, s);
    out.broken = true;
    out.loss = {e.sliding, e.rolling, e.twisting};
    return out;
  }
  out.loss = apply_inelastic_clamps(pc, g, s);
  out.forces = contact_forces(pc, damping, g, s);
  return out;
}

// |a - b| <= tol scale, per component.
void expect_close(const Vec3& a, const Vec3& b, double scale, double tol, const char* what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], tol * scale) << what << " component " << c;
}

Vec3 random_unit(RandomGenerator& rng) { return rng.unit_vector(); }

// A bonded contact before its step: overlaps from beyond breaking to strong compression,
// pointers displaced by up to `displacement` critical displacements, twists up to twice
// critical, spins and relative velocities of a ringing contact (spins up to `omega_max`).
struct RandomContact {
  PairGeometry g;
  ContactState s;
  Vec3 w1, w2;
};
// (rolling_displacement, when given, adds a rolling displacement of up to that many critical;
// r2, when given, is the second monomer's radius, else r.)
RandomContact random_contact(RandomGenerator& rng, const PairConstants& pc, double r, double displacement = 3.0,
                             double omega_max = 1e7, double rolling_displacement = -1.0, double r2 = -1.0) {
  if (r2 < 0) r2 = r;
  const Vec3 n_c = random_unit(rng);
  const double delta = pc.delta_c * (-1.05 + 4.0 * rng.uniform() * rng.uniform());
  RandomContact c{{n_c * (r + r2 - delta), random_unit(rng) * (3.0 * rng.uniform()), r, r2}, new_contact_state(n_c), {}, {}};
  ContactState& s = c.s;
  const double tilt = displacement * pc.xi_r_crit / pc.R * rng.uniform();
  s.n1 = normalized(s.n1 + tilt * random_unit(rng));
  if (rolling_displacement >= 0) {
    // Both pointers turned the same way, their tips by the same distance (r1 dn1 = r2 dn2):
    // rolling (xi = R (n1 + n2)) without sliding (w = r1 n1 - r2 n2).
    const Vec3 a = (rolling_displacement * pc.xi_r_crit / (2.0 * pc.R) * rng.uniform()) * random_unit(rng);
    s.n1 = normalized(s.n1 + a);
    s.n2 = normalized(s.n2 + (r / r2) * a);
  }
  s.n2 = normalized(s.n2 + displacement * pc.xi_s_crit / r * rng.uniform() * random_unit(rng));
  const double twist = 2.0 * displacement / 3.0;  // in units of phi_t_crit: 2 for displacement 3
  s.twist_rad = pc.phi_t_crit * (2.0 * twist * rng.uniform() - twist);
  // Warm start: the root of a nearby overlap, as after a step of a ringing contact.
  s.x_jkr = jkr::contact_radius_ratio(std::max(-1.0, delta / pc.delta_c + 0.02 * (rng.uniform() - 0.5)));
  c.w1 = random_unit(rng) * (omega_max * rng.uniform());
  c.w2 = random_unit(rng) * (omega_max * rng.uniform());
  return c;
}

// The pair constants of two ice monomers, the fiducial time step and damping.
struct IceContacts {
  MaterialInputs ice = ice_preset();
  PairConstants pc = derive_pair_constants(ice, ice);
  double r = ice.radius_m;
  double dt = 0.1 * pc.t_c;
  double damping = damping_coefficient(pc, 0.01);
};

// A jostled cluster (contacts form, break, slide, roll and twist) in a box stretching in x and
// shrinking in z, on the settings `tweak` makes.
template <class Tweak>
Simulation stretching_cluster(std::size_t n, std::uint64_t seed, double box_r0, Tweak tweak) {
  Simulation sim = fixtures::jostled_cluster(n, 2.0, 8e6, 0.01, seed, box_r0, false);
  SimulationSettings s = sim.settings();
  tweak(s);
  Simulation out(sim.capture(), s);
  out.set_length_rate({0.4, 0.0, -0.2});
  return out;
}

}  // namespace

// 20,000 random bonded contacts: overlaps from beyond breaking to strong compression, pointers
// displaced up to several critical displacements (so that each clamp acts in part of them),
// twists up to twice critical, spins and relative velocities of a ringing contact.
TEST(ContactStep, AgreesWithThePlainCompositionToRounding) {
  const IceContacts ice;
  const PairConstants& pc = ice.pc;
  const double r = ice.r, dt = ice.dt, damping = ice.damping;
  RandomGenerator rng(2024, RandomStream::TestCluster);
  int broken = 0, slid = 0, rolled = 0, twisted = 0, near_fold = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const RandomContact c = random_contact(rng, pc, r);
    const PairGeometry& g = c.g;
    const ContactState& s = c.s;
    const Vec3 &w1 = c.w1, &w2 = c.w2;
    const double delta = overlap(g);
    ContactState s_plain = s, s_fast = s;
    const Plain p = plain_step(pc, damping, g, w1, w2, dt, s_plain);
    const BondedStep f = step_bonded_contact(pc, damping, g, w1, w2, dt, s_fast);
    ASSERT_EQ(p.broken, f.broken) << "trial " << trial;
    const double E = pc.F_c * pc.delta_c;
    EXPECT_NEAR(p.loss.sliding, f.loss.sliding, 1e-12 * E);
    EXPECT_NEAR(p.loss.rolling, f.loss.rolling, 1e-12 * E);
    EXPECT_NEAR(p.loss.twisting, f.loss.twisting, 1e-12 * E);
    expect_close(s_plain.n1, s_fast.n1, 1.0, 1e-14, "n1");
    expect_close(s_plain.n2, s_fast.n2, 1.0, 1e-14, "n2");
    EXPECT_NEAR(s_plain.twist_rad, s_fast.twist_rad, 1e-14 * pc.phi_t_crit);
    if (p.broken) {
      ++broken;
      continue;
    }
    slid += p.loss.sliding > 0;
    rolled += p.loss.rolling > 0;
    twisted += p.loss.twisting > 0;
    near_fold += delta < -0.9 * pc.delta_c;
    EXPECT_NEAR(s_plain.x_jkr, s_fast.x_jkr, 1e-14);
    expect_close(p.forces.force_on_1, f.forces.force_on_1, pc.F_c, 1e-12, "force");
    expect_close(p.forces.torque_on_1, f.forces.torque_on_1, pc.F_c * r, 1e-12, "torque 1");
    expect_close(p.forces.torque_on_2, f.forces.torque_on_2, pc.F_c * r, 1e-12, "torque 2");
    EXPECT_NEAR(p.forces.energy.normal, f.forces.energy.normal, 1e-12 * E);
    EXPECT_NEAR(p.forces.energy.sliding, f.forces.energy.sliding, 1e-12 * E);
    EXPECT_NEAR(p.forces.energy.rolling, f.forces.energy.rolling, 1e-12 * E);
    EXPECT_NEAR(p.forces.energy.twisting, f.forces.energy.twisting, 1e-12 * E);
    EXPECT_NEAR(p.forces.damping_power, f.forces.damping_power, 1e-12 * std::max(1e-300, p.forces.damping_power));
  }
  // Every branch was exercised.
  EXPECT_GT(broken, 100);
  EXPECT_GT(slid, 1000);
  EXPECT_GT(rolled, 1000);
  EXPECT_GT(twisted, 1000);
  EXPECT_GT(near_fold, 100);
}

// Whole runs: a jostled cluster in a stretching box (contacts form, break, slide and roll)
// on the fast and on the plain path stay together to rounding, amplified only by the
// dynamics over the run.
TEST(ContactStep, EngineRunsOnBothPathsAgree) {
  auto make = [](bool plain) { return stretching_cluster(300, 31, 60.0, [&](SimulationSettings& s) { s.tuning.plain_contact_pass = plain; }); };
  Simulation fast = make(false), plain = make(true);
  const double e0 = plain.kinetic_energy();
  for (int chunk = 0; chunk < 8; ++chunk) {
    fast.run(100);
    plain.run(100);
    ASSERT_EQ(fast.contact_count(), plain.contact_count()) << "after " << (chunk + 1) * 100 << " steps";
  }
  const Particles& a = fast.particles();
  const Particles& b = plain.particles();
  double max_dx = 0.0, max_dv = 0.0, v_scale = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    max_dx = std::max(max_dx, norm(a.x[i] - b.x[i]));
    max_dv = std::max(max_dv, norm(a.v[i] - b.v[i]));
    v_scale = std::max(v_scale, norm(b.v[i]));
  }
  const double r0 = a.radius[0];
  std::printf("after 800 steps: max |dx| = %.2e r0, max |dv| = %.2e of max |v|, ledger %.17g vs %.17g\n",
              max_dx / r0, max_dv / v_scale, fast.ledger().total(), plain.ledger().total());
  EXPECT_LT(max_dx, 1e-9 * r0);
  EXPECT_LT(max_dv, 1e-6 * v_scale);
  EXPECT_NEAR(fast.ledger().total(), plain.ledger().total(), 1e-9 * e0);
  EXPECT_NEAR(fast.elastic_energy(), plain.elastic_energy(), 1e-9 * e0);
}

// The SIMD batches (contact_step_batch.hpp) against the one-contact step, bit for bit: every
// contact they do not hand back gets exactly the one-contact result, and they hand back every
// contact that breaks, clamps otherwise, needs more JKR iterations or turns a pointer by a
// large angle. Contacts: calm ones (displacements below critical: the common path) and
// restless ones (up to 3 critical in every mode), rolling ones (up to 3 critical in rolling
// alone), a few spinning fast enough for the exact rotation.
namespace {
void expect_same_step(const BondedBatch& b, int l, const BondedStep& one, const ContactState& s, double loss_rolling) {
  const ContactState bs = b.state(l);
  EXPECT_TRUE(same_bits(bs.n1, s.n1) && same_bits(bs.n2, s.n2)) << l;
  EXPECT_TRUE(same_bits(bs.twist_rad, s.twist_rad) && same_bits(bs.x_jkr, s.x_jkr)) << l;
  const ContactForces f = b.forces(l);
  EXPECT_TRUE(same_bits(f.force_on_1, one.forces.force_on_1)) << l;
  EXPECT_TRUE(same_bits(f.torque_on_1, one.forces.torque_on_1)) << l;
  EXPECT_TRUE(same_bits(f.torque_on_2, one.forces.torque_on_2)) << l;
  EXPECT_TRUE(same_bits(f.energy.normal, one.forces.energy.normal) && same_bits(f.energy.sliding, one.forces.energy.sliding) &&
              same_bits(f.energy.rolling, one.forces.energy.rolling) && same_bits(f.energy.twisting, one.forces.energy.twisting))
      << l;
  EXPECT_TRUE(same_bits(f.damping_power, one.forces.damping_power)) << l;
  EXPECT_TRUE(same_bits(loss_rolling, one.loss.rolling)) << l;
}
void load_lane(BondedBatch& b, int l, const RandomContact& c) {
  b.rx[l] = c.g.r12.x; b.ry[l] = c.g.r12.y; b.rz[l] = c.g.r12.z;
  b.vx[l] = c.g.v12.x; b.vy[l] = c.g.v12.y; b.vz[l] = c.g.v12.z;
  b.r1[l] = c.g.r1; b.r2[l] = c.g.r2;
  b.w1x[l] = c.w1.x; b.w1y[l] = c.w1.y; b.w1z[l] = c.w1.z;
  b.w2x[l] = c.w2.x; b.w2y[l] = c.w2.y; b.w2z[l] = c.w2.z;
  b.set_state(l, c.s);
}
}  // namespace

TEST(ContactStep, BatchEqualsTheOneContactStepBitForBit) {
  const IceContacts ice;
  const PairConstants& pc = ice.pc;
  const double r = ice.r, dt = ice.dt, damping = ice.damping;
  RandomGenerator rng(77, RandomStream::TestCluster);
  int common = 0, slipped = 0, handed_back = 0, fast_spins_handed_back = 0, turning_handed_back = 0;
  BondedBatch batch, slips;
  for (int round = 0; round < 400; ++round) {
    RandomContact c[BondedBatch::kCapacity];
    bool turning[BondedBatch::kCapacity];
    const int n = round % 7 == 0 ? 37 : BondedBatch::kCapacity;  // partial batches too
    for (int l = 0; l < n; ++l) {
      const double u = rng.uniform();
      c[l] = random_contact(rng, pc, r, u < 0.6 ? (u < 0.3 ? 0.3 : 0.9) : 3.0, u > 0.95 ? 3e9 : 1e7, u < 0.3 ? 3.0 : -1.0);
      turning[l] = u > 0.55 && u < 0.6;
      if (turning[l]) {
        // The pair turning as one body by 0.006-0.009 rad a step, and twisting from zero by
        // half the critical angle: no slip, but the midstep normal, along which the twist
        // grows, is off unit by 1e-5, past the series' range (the exact renormalisation).
        const Vec3 omega = normalized(cross(c[l].g.r12, random_unit(rng))) * ((0.006 + 0.003 * rng.uniform()) / dt);
        const Vec3 twist = normalized(c[l].g.r12) * (0.25 * pc.phi_t_crit / dt);
        c[l].w1 = omega + twist;
        c[l].w2 = omega - twist;
        c[l].g.v12 = cross(omega, c[l].g.r12);
        c[l].s.n1 = rotate(c[l].s.n1, -dt * c[l].w1);  // where the step turns them to
        c[l].s.n2 = rotate(c[l].s.n2, -dt * c[l].w2);
        c[l].s.twist_rad = 0.0;
      }
      load_lane(batch, l, c[l]);
    }
    step_bonded_batch(pc, damping, dt, batch, n);
    int slip_of[BondedBatch::kCapacity], m = 0;
    for (int l = 0; l < n; ++l)
      if (batch.needs_scalar[l] == 2.0) {
        load_lane(slips, m, c[l]);  // from the state before the step, as the engine does
        slip_of[l] = m++;
      }
    step_rolling_slip_batch(pc, damping, dt, slips, m);
    for (int l = 0; l < n; ++l) {
      ContactState s = c[l].s;
      const BondedStep one = step_bonded_contact(pc, damping, c[l].g, c[l].w1, c[l].w2, dt, s);
      const bool other_event = one.broken || one.loss.sliding > 0 || one.loss.twisting > 0;
      if (batch.needs_scalar[l] == 0.0) {
        ASSERT_FALSE(other_event || one.loss.rolling > 0) << "round " << round << " lane " << l << ": an event was not handed back";
        ++common;
        expect_same_step(batch, l, one, s, 0.0);
      } else if (batch.needs_scalar[l] == 2.0 && slips.needs_scalar[slip_of[l]] == 0.0) {
        ASSERT_FALSE(other_event) << "round " << round << " lane " << l << ": a slip batch took more than a rolling slip";
        ASSERT_GT(one.loss.rolling, 0.0);
        ++slipped;
        expect_same_step(slips, slip_of[l], one, s, slips.loss_rolling[slip_of[l]]);
      } else {
        ++handed_back;
        fast_spins_handed_back += norm(c[l].w1) > 1e8 || norm(c[l].w2) > 1e8;
        turning_handed_back += turning[l] && !other_event && one.loss.rolling == 0.0;
      }
    }
  }
  std::printf("batch: %d contacts on the common path, %d through a rolling slip, %d handed back (%d of them spinning fast, "
              "%d turning as one body with no event)\n",
              common, slipped, handed_back, fast_spins_handed_back, turning_handed_back);
  EXPECT_GT(common, 3000);
  EXPECT_GT(slipped, 1000);
  EXPECT_GT(handed_back, 4000);
  EXPECT_GT(fast_spins_handed_back, 200);
  EXPECT_GT(turning_handed_back, 100);
}

// The per-lane batch (unlike monomers: each lane its own radii, constants and damping, its
// rolling slip D/r_i) against the one-contact step with each lane's own constants, bit for
// bit, with four kinds of pair mixed in every batch: ice 0.1 on 0.1 um, ice 0.1 on 0.3 um,
// ice 0.1 on silicate 0.6 um, silicate on silicate.
TEST(ContactStep, ThePerLaneBatchEqualsTheOneContactStepBitForBit) {
  MaterialInputs ice = ice_preset(), ice3 = ice_preset(), sil = silicate_preset();
  ice3.radius_m = 3e-7;
  struct Kind { PairConstants pc; double damping, r1, r2; int common = 0, slipped = 0; };
  std::vector<Kind> kinds;
  for (const auto& [a, b] : {std::pair{ice, ice}, std::pair{ice, ice3}, std::pair{ice, sil}, std::pair{sil, sil}}) {
    const PairConstants pc = derive_pair_constants(a, b);
    kinds.push_back({pc, damping_coefficient(pc, 0.01), a.radius_m, b.radius_m});
  }
  double t_c = kinds[0].pc.t_c;
  for (const Kind& k : kinds) t_c = std::min(t_c, k.pc.t_c);
  const double dt = 0.1 * t_c;
  RandomGenerator rng(91, RandomStream::TestCluster);
  BondedBatch batch, slips;
  int handed_back = 0;
  for (int round = 0; round < 400; ++round) {
    RandomContact c[BondedBatch::kCapacity];
    int kind_of[BondedBatch::kCapacity];
    const int n = round % 7 == 0 ? 37 : BondedBatch::kCapacity;
    for (int l = 0; l < n; ++l) {
      kind_of[l] = static_cast<int>(rng.uniform() * 4.0);
      const Kind& k = kinds[static_cast<std::size_t>(kind_of[l])];
      const double u = rng.uniform();
      c[l] = random_contact(rng, k.pc, k.r1, u < 0.6 ? (u < 0.3 ? 0.3 : 0.9) : 3.0, 1e7, u < 0.3 ? 3.0 : -1.0, k.r2);
      load_lane(batch, l, c[l]);
      batch.set_constants(l, k.pc, k.damping);
      batch.in_contact[l] = 1.0;
    }
    // A box far larger than any pair: no image shifts, the geometry as loaded.
    step_bonded_batch_in_box_per_lane(dt, batch, batch.own_states(), n, {1.0, 1.0, 1.0}, {});
    int slip_of[BondedBatch::kCapacity], m = 0;
    for (int l = 0; l < n; ++l)
      if (batch.needs_scalar[l] == 2.0) {
        slips.copy_lane_geometry(m, batch, l);
        slips.copy_lane_constants(m, batch, l);
        slips.set_state(m, c[l].s);  // from the state before the step, as the engine does
        slip_of[l] = m++;
      }
    step_rolling_slip_batch_per_lane(dt, slips, m);
    for (int l = 0; l < n; ++l) {
      Kind& k = kinds[static_cast<std::size_t>(kind_of[l])];
      ContactState s = c[l].s;
      const BondedStep one = step_bonded_contact(k.pc, k.damping, c[l].g, c[l].w1, c[l].w2, dt, s);
      const bool other_event = one.broken || one.loss.sliding > 0 || one.loss.twisting > 0;
      if (batch.needs_scalar[l] == 0.0) {
        ASSERT_FALSE(other_event || one.loss.rolling > 0) << "round " << round << " lane " << l;
        ++k.common;
        expect_same_step(batch, l, one, s, 0.0);
      } else if (batch.needs_scalar[l] == 2.0 && slips.needs_scalar[slip_of[l]] == 0.0) {
        ASSERT_FALSE(other_event) << "round " << round << " lane " << l;
        ++k.slipped;
        expect_same_step(slips, slip_of[l], one, s, slips.loss_rolling[slip_of[l]]);
      } else {
        ++handed_back;
      }
    }
  }
  for (const Kind& k : kinds) {
    std::printf("per-lane batch, r1 = %.2g m, r2 = %.2g m: %d on the common path, %d through a rolling slip\n", k.r1, k.r2,
                k.common, k.slipped);
    EXPECT_GT(k.common, 250);
    EXPECT_GT(k.slipped, 100);
  }
  EXPECT_GT(handed_back, 3000);
}

// The engine's batch takes the minimum image itself: given x1 - x2 and v1 - v2 of a pair
// whose second monomer is any of 27 images away in a moving box, it finds the image, the shift
// and the image velocity PeriodicBox finds, and then steps the contact to the bits of the
// one-contact step on that geometry. Lanes that hold no contact are skipped: their states
// stay as they were. Handed-back lanes keep their states from before the step too.
TEST(ContactStep, BatchInABoxTakesTheMinimumImageOfThePeriodicBox) {
  const IceContacts ice;
  const PairConstants& pc = ice.pc;
  const double r = ice.r, dt = ice.dt, damping = ice.damping;
  const PeriodicBox box({13.7 * r, 9.1 * r, 11.3 * r}, {0.3, -0.1, 0.05});
  RandomGenerator rng(78, RandomStream::TestCluster);
  BondedBatch batch;
  ContactTable table;  // the engine's table: the batch steps its states in place
  table.assign(BondedBatch::kCapacity);
  ContactState before[BondedBatch::kCapacity];
  int stepped = 0, shifted = 0, skipped = 0, handed_back_far = 0;
  for (int round = 0; round < 100; ++round) {
    RandomContact c[BondedBatch::kCapacity];
    std::array<int, 3> k[BondedBatch::kCapacity];
    bool far[BondedBatch::kCapacity];
    for (int l = 0; l < BondedBatch::kCapacity; ++l) {
      c[l] = random_contact(rng, pc, r, rng.uniform() < 0.5 ? 0.3 : 3.0);
      load_lane(batch, l, c[l]);
      before[l] = c[l].s;
      table.set_state(static_cast<std::size_t>(l), c[l].s);
      batch.in_contact[l] = rng.uniform() < 0.1 ? 0.0 : 1.0;
      // Both monomers inside the box, as the engine keeps them, the pair through a random
      // image k (+-1 where r12 points the other way, so that both fit): x1 - x2 and v1 - v2
      // as the engine has them.
      const Vec3 L = box.length(), Ldot = box.length_rate();
      Vec3 dx;
      for (int a = 0; a < 3; ++a) {
        const double r12 = c[l].g.r12[a];
        int ka = static_cast<int>(std::floor(3.0 * rng.uniform())) - 1;
        if (ka * r12 > 0.0) ka = -ka;
        if (r12 == 0.0) ka = 0;
        const double lo = std::max(-0.5 * L[a], -0.5 * L[a] - r12 - ka * L[a]);
        const double hi = std::min(0.5 * L[a], 0.5 * L[a] - r12 - ka * L[a]);
        double x1, x2;
        do {
          x2 = lo + rng.uniform() * (hi - lo);
          x1 = x2 + r12 + ka * L[a];
        } while (!(x1 >= -0.5 * L[a] && x1 < 0.5 * L[a] && x2 >= -0.5 * L[a] && x2 < 0.5 * L[a]));
        dx[a] = x1 - x2;
        k[l][a] = ka;
      }
      // One lane in 16 a whole box further: no pair in the engine is (|x1 - x2| < L), and the
      // batch must hand it back rather than guess its image.
      far[l] = rng.uniform() < 1.0 / 16.0;
      if (far[l]) dx.y += (dx.y > 0.0 ? 1.0 : -1.0) * L.y;
      const Vec3 dv = c[l].g.v12 + Vec3{k[l][0] * Ldot.x, k[l][1] * Ldot.y, k[l][2] * Ldot.z};
      batch.rx[l] = dx.x; batch.ry[l] = dx.y; batch.rz[l] = dx.z;
      batch.vx[l] = dv.x; batch.vy[l] = dv.y; batch.vz[l] = dv.z;
      // What the engine's one-contact path sees for this pair.
      const ImageVector im = box.minimum_image(dx);
      c[l].g.r12 = im.dr;
      c[l].g.v12 = box.image_velocity(dv, im.shift);
      k[l] = im.shift;
    }
    step_bonded_batch_in_box(pc, damping, dt, batch, table.states_from(0), BondedBatch::kCapacity, box.length(), box.length_rate());
    for (int l = 0; l < BondedBatch::kCapacity; ++l) {
      const ContactState after = table.state(static_cast<std::size_t>(l));
      if (far[l]) {  // handed back, whatever image it guessed
        EXPECT_EQ(batch.needs_scalar[l], 1.0) << l;
        ++handed_back_far;
      } else {
        EXPECT_TRUE(same_bits(Vec3{batch.rx[l], batch.ry[l], batch.rz[l]}, c[l].g.r12)) << l;
        EXPECT_TRUE(same_bits(Vec3{batch.vx[l], batch.vy[l], batch.vz[l]}, c[l].g.v12)) << l;
        EXPECT_EQ(batch.sx[l], k[l][0]);
        EXPECT_EQ(batch.sy[l], k[l][1]);
        EXPECT_EQ(batch.sz[l], k[l][2]);
        shifted += (k[l][0] | k[l][1] | k[l][2]) != 0;
        if (batch.in_contact[l] == 0.0) {
          ASSERT_EQ(batch.needs_scalar[l], 1.0);
          ++skipped;
        }
      }
      if (batch.needs_scalar[l] != 0.0) {  // skipped or handed back: the state as it was
        EXPECT_TRUE(same_bits(after.n1, before[l].n1) && same_bits(after.n2, before[l].n2) &&
                    same_bits(after.twist_rad, before[l].twist_rad) && same_bits(after.x_jkr, before[l].x_jkr)) << l;
        continue;
      }
      ContactState s = before[l];
      const BondedStep one = step_bonded_contact(pc, damping, c[l].g, c[l].w1, c[l].w2, dt, s);
      ASSERT_FALSE(one.broken);
      batch.set_state(l, after);  // expect_same_step reads the batch's own state arrays, unused here
      expect_same_step(batch, l, one, s, 0.0);
      ++stepped;
    }
  }
  std::printf("in a box: %d contacts stepped, %d lanes with an image shift, %d lanes skipped, %d a box too far\n", stepped,
              shifted, skipped, handed_back_far);
  EXPECT_GT(stepped, 1500);
  EXPECT_GT(handed_back_far, 200);
  EXPECT_GT(shifted, 5000);
  EXPECT_GT(skipped, 300);
}

// Whole runs: with and without the batch the engine writes the same bits (the jostled cluster
// in a stretching box: contacts form, break, slide, roll and twist).
TEST(ContactStep, EngineWithAndWithoutTheBatchGivesTheSameBits) {
  auto make = [](bool batch) { return stretching_cluster(700, 21, 80.0, [&](SimulationSettings& s) { s.tuning.batch_contact_pass = batch; }); };
  Simulation with = make(true), without = make(false);
  with.run(600);
  without.run(600);
  fixtures::expect_identical(with.capture(), without.capture());
  EXPECT_TRUE(same_bits(with.elastic_energy(), without.elastic_energy()));
  for (int c = 0; c < 6; ++c) EXPECT_TRUE(same_bits(with.pair_virial()[c], without.pair_virial()[c])) << c;
  const EnergyLedger& a = with.ledger();
  const EnergyLedger& b = without.ledger();
  EXPECT_TRUE(same_bits(a.total(), b.total()));
  EXPECT_GT(a.sliding, 0.0);
  EXPECT_GT(a.rolling, 0.0);
}

// Unlike monomers in the engine: a BCCA of 512 with log-normal radii (8 bins) and a quarter of
// silicate among the ice, jostled in a stretching box. The per-lane batch, the one-contact
// path, the batch of like monomers only, a neighbour list of every pair within the largest
// monomers' range, and 2 or 3 threads write the same bits.
TEST(ContactStep, UnlikeMonomersWithAndWithoutTheBatchGiveTheSameBits) {
  GenerateConfig g;
  g.n = 512;
  g.seed = 4;
  g.radii.kind = "lognormal";
  g.radii.relative_sd = 0.3;
  g.radii.bins = 8;
  g.mix_number_fraction = 0.25;
  g.mix_radius_m = 1.5e-7;
  const Aggregate a = generate_aggregate(g, 1e-7);
  MaterialInputs sil = silicate_preset();
  sil.radius_m = g.mix_radius_m;
  std::vector<Vec3> v(a.x.size()), w(a.x.size());
  jostle(v, w, 2.0, 8e6, 7);
  auto make = [&](bool batch, bool unlike) {
    SimulationSettings s = fixtures::ice_settings(0.01);
    s.other_materials = {sil};
    s.tuning.batch_contact_pass = batch;
    s.tuning.batch_unlike_monomers = unlike;
    s.tuning.min_particles_per_thread = 1;  // on several threads, each takes part of the pass
    Particles p;
    for (std::size_t i = 0; i < a.x.size(); ++i)
      p.add(a.x[i], v[i], w[i], a.radii_m[i], a.material[i] ? sil.density_kg_m3 : 1000.0, a.material[i]);
    double extent = 0.0;
    for (const Vec3& x : a.x) extent = std::max({extent, std::abs(x.x), std::abs(x.y), std::abs(x.z)});
    const double L = 2.0 * (extent + 4e-7);
    Simulation sim(std::move(p), PeriodicBox({L, L, L}), s);
    sim.set_length_rate({0.4, 0.0, -0.2});
    return sim;
  };
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  Simulation per_lane = make(true, true), one_at_a_time = make(false, false), like_only = make(true, false);
  Simulation widest = make(true, true);  // every pair listed within the largest monomers' range
  {
    SimulationSettings s = widest.settings();
    s.tuning.pair_ranges = false;
    widest = Simulation(widest.capture(), s);
    widest.set_length_rate({0.4, 0.0, -0.2});
  }
  EXPECT_LT(per_lane.pairs().size() * 3, widest.pairs().size());  // the pairs' own ranges list far fewer
  for (Simulation* s : {&per_lane, &one_at_a_time, &like_only, &widest}) s->run(600);
  fixtures::expect_identical(per_lane.capture(), one_at_a_time.capture());
  fixtures::expect_identical(per_lane.capture(), like_only.capture());
  fixtures::expect_identical(per_lane.capture(), widest.capture());
  // And on 2 and 3 threads against those on one.
  for (int threads : {2, 3}) {
    omp_set_num_threads(threads);
    Simulation many = make(true, true);
    many.run(600);
    fixtures::expect_identical(per_lane.capture(), many.capture());
  }
  omp_set_num_threads(before);
  EXPECT_TRUE(same_bits(per_lane.ledger().total(), one_at_a_time.ledger().total()));
  EXPECT_GT(per_lane.ledger().sliding, 0.0);
  EXPECT_GT(per_lane.ledger().rolling, 0.0);
}

// The drift of equal monomers takes 1/m, 1/I and the radius from registers: the same bits as
// from the per-monomer arrays.
TEST(ContactStep, EngineWithAndWithoutTheUniformDriftGivesTheSameBits) {
  auto make = [](bool uniform) {
    return stretching_cluster(700, 21, 80.0, [&](SimulationSettings& s) { s.tuning.uniform_monomer_drift = uniform; });
  };
  Simulation with = make(true), without = make(false);
  with.run(600);
  without.run(600);
  fixtures::expect_identical(with.capture(), without.capture());
  EXPECT_TRUE(same_bits(with.ledger().total(), without.ledger().total()));
  EXPECT_TRUE(same_bits(with.boundary_work(), without.boundary_work()));
  EXPECT_GT(with.neighbor_list().build_count(), 1u);  // the displacement since the build was measured and used
}

// A pair apart whose gap at the list's build exceeds how far its monomers can have closed
// since is skipped without its distance: on 1 and 2 threads (the look-ahead's bound and the
// drift's), the bits of every pair tested, and the skip taken.
TEST(ContactStep, SkippingPairsApartByTheirGapChangesNoBit) {
  const int before = omp_get_max_threads();
  auto make = [](bool skip) {
    return stretching_cluster(700, 21, 80.0, [&](SimulationSettings& s) {
      s.tuning.skip_pairs_apart_by_their_gap = skip;
      s.tuning.min_particles_per_thread = 1;
    });
  };
  omp_set_num_threads(1);
  Simulation tested = make(false);
  tested.run(600);
  EXPECT_EQ(tested.pairs_apart_skipped(), 0u);
  EXPECT_GT(tested.neighbor_list().build_count(), 1u);
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Simulation skipped = make(true);
    skipped.run(600);
    fixtures::expect_identical(tested.capture(), skipped.capture());
    EXPECT_TRUE(same_bits(tested.ledger().total(), skipped.ledger().total())) << threads;
    EXPECT_TRUE(same_bits(tested.elastic_energy(), skipped.elastic_energy())) << threads;
    EXPECT_GT(skipped.pairs_apart_skipped(), 600u) << threads;  // most steps skip some
  }
  omp_set_num_threads(before);
}

// The prefetch of second monomers (on by default only from N = 16384) is a hint to the
// caches: always on, over 1 and 2 threads (where each thread stops at its own last pair), it
// writes the bits it writes never on.
TEST(ContactStep, PrefetchingSecondMonomersChangesNoBit) {
  const int before = omp_get_max_threads();
  auto make = [](std::size_t from) {
    return stretching_cluster(700, 21, 80.0, [&](SimulationSettings& s) {
      s.tuning.prefetch_second_monomers_from = from;
      s.tuning.min_particles_per_thread = 1;
    });
  };
  omp_set_num_threads(1);
  Simulation never = make(std::numeric_limits<std::size_t>::max());
  never.run(300);
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Simulation always = make(0);
    always.run(300);
    fixtures::expect_identical(never.capture(), always.capture());
    EXPECT_TRUE(same_bits(never.elastic_energy(), always.elastic_energy())) << threads;
    for (int c = 0; c < 6; ++c) EXPECT_TRUE(same_bits(never.pair_virial()[c], always.pair_virial()[c])) << threads << c;
  }
  omp_set_num_threads(before);
}

// The trajectory pinned: 600 steps of the jostled cluster in a stretching box (contacts form,
// break, slide, roll and twist; batch, rolling-slip batch and one-contact paths all taken)
// give a state file with this checksum. A change to how the engine moves data (the contact
// table's layout, the batch's lanes, the threads) must leave it as it is: the tests above
// compare two paths of the same build, and would not see both change together. A change
// meant to change results updates it, and says so. (The value has held since commit f07fb80,
// built with GCC 12 and Debian 12's libm; SSE2, AVX2 and AVX-512 builds give the same bits.)
// The state is hashed as version 2 of the format wrote it (the ledger line without the
// breaking part and the event counts that version 3 added), so that the pin spans the change.
std::string as_state_version_2(std::string text) {
  text.replace(0, text.find('\n'), "dustagg-state 2");
  const std::size_t ledger = text.find("\nledger");
  std::size_t end = text.find('\n', ledger + 1);
  for (int k = 0; k < 3; ++k) end = text.rfind(' ', end - 1);
  const std::size_t line_end = text.find('\n', ledger + 1);
  text.erase(end, line_end - end);
  // And the file's own checksum line, over the text as version 2 has it.
  text.erase(text.rfind("checksum "));
  char sum[40];
  std::snprintf(sum, sizeof sum, "checksum %016llx\n", static_cast<unsigned long long>(fnv1a(text.data(), text.size())));
  return text + sum;
}

TEST(ContactStep, TheEngineTrajectoryIsPinnedBitForBit) {
  Simulation sim = stretching_cluster(700, 21, 80.0, [](SimulationSettings&) {});
  sim.run(600);
  const std::string text = as_state_version_2(format_state(sim.capture()));
  const std::uint64_t sum = fnv1a(text.data(), text.size());
  std::printf("state checksum after 600 steps: %016llx, %zu contacts\n", static_cast<unsigned long long>(sum), sim.contact_count());
  EXPECT_EQ(sum, 0x495ad0a5162849ebULL);
}
