// Closed forms for a pair of unlike monomers through the engine: ice of 0.1 and 0.3 um (one
// material, unequal radii) and ice on silicate (two materials). The pair's constants are its
// own (reduced radius R = r1 r2/(r1 + r2), gamma = sqrt(gamma1 gamma2), E* and G* mixed):
// the pull-off force 3 pi gamma R and the work to break 1.5426 F_c delta_c; the head-on
// sticking threshold from the make/break loop with the reduced mass; a 90-degree roll
// dissipating E_roll(R) = 12 pi^2 gamma R xi_crit; linear and angular momentum (orbital and
// spin) conserved in an oblique collision with spins.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dustagg/engine/simulation.hpp"
#include "dustagg/physics/contact_law.hpp"
#include "dustagg/physics/jkr.hpp"

using namespace dustagg;
using namespace dustagg::physics;

namespace {

struct Pair {
  const char* name;
  MaterialInputs m1, m2;  // with their radii
};

std::vector<Pair> pairs() {
  MaterialInputs small = ice_preset(), large = ice_preset(), sil = silicate_preset();
  large.radius_m = 3e-7;
  return {{"ice 0.1 um on ice 0.3 um", small, large}, {"ice 0.1 um on silicate 0.6 um", small, sil}};
}

// Two monomers on the x axis, 1 left of 2, their surfaces `gap` apart (negative: overlapping).
Simulation dimer(const Pair& p, double gap, const Vec3& v1 = {}, const Vec3& v2 = {}, const Vec3& w1 = {},
                 const Vec3& w2 = {}, const Vec3& offset = {}) {
  SimulationSettings s;
  s.material = p.m1;
  s.damping_kn = 0.0;
  const bool two_materials = p.m1.name != p.m2.name;
  if (two_materials) s.other_materials = {p.m2};
  Particles q;
  const double r1 = p.m1.radius_m, r2 = p.m2.radius_m;
  q.add({-r1 - 0.5 * gap, 0, 0}, v1, w1, r1, p.m1.density_kg_m3, 0);
  q.add(Vec3{r2 + 0.5 * gap, 0, 0} + offset, v2, w2, r2, p.m2.density_kg_m3, two_materials ? 1 : 0);
  const double L = 60 * std::max(r1, r2);
  return Simulation(std::move(q), PeriodicBox({L, L, L}), s);
}

double loop_energy(const PairConstants& pc) {
  return (jkr::energy_over_Fc_deltac(jkr::kXBreak) - jkr::energy_over_Fc_deltac(jkr::kXTouch)) * pc.F_c * pc.delta_c;
}

}  // namespace

// Quasi-static pull (positions set, no dynamics) from the equilibrium overlap to breaking:
// the largest pull is F_c = 3 pi gamma R, the contact breaks at a gap of delta_c, and the work
// done is 1.5426 F_c delta_c.
TEST(UnequalPairs, PullOffForceAndWorkToBreakAreThePairs) {
  for (const Pair& p : pairs()) {
    const PairConstants pc = derive_pair_constants(p.m1, p.m2);
    const double R = p.m1.radius_m * p.m2.radius_m / (p.m1.radius_m + p.m2.radius_m);
    const double gamma = std::sqrt(p.m1.surface_energy_J_m2 * p.m2.surface_energy_J_m2);
    EXPECT_NEAR(pc.F_c, 3 * std::numbers::pi * gamma * R, 1e-12 * pc.F_c) << p.name;
    Simulation sim = dimer(p, -pc.delta_0);
    ASSERT_EQ(sim.contact_count(), 1u) << p.name;
    EXPECT_NEAR(sim.particles().force[1].x, 0.0, 1e-9 * pc.F_c) << p.name;
    const double step = pc.delta_c / 20000.0;
    double work = 0.0, f_prev = sim.particles().force[1].x, largest_pull = 0.0;
    while (true) {
      sim.mutable_particles().x[1].x += step;
      sim.refresh();
      if (sim.contact_count() == 0) break;
      const double f = sim.particles().force[1].x;  // on 2, +x outward: negative is a pull back
      work -= 0.5 * (f + f_prev) * step;
      largest_pull = std::max(largest_pull, -f);
      f_prev = f;
    }
    const auto& x = sim.particles().x;
    EXPECT_NEAR(x[1].x - x[0].x - p.m1.radius_m - p.m2.radius_m, pc.delta_c, 2 * step) << p.name;
    EXPECT_NEAR(largest_pull, pc.F_c, 1e-4 * pc.F_c) << p.name;
    EXPECT_NEAR(work / (pc.F_c * pc.delta_c), 1.5426, 0.01 * 1.5426) << p.name;
  }
}

// Head on, undamped, in the centre-of-mass frame: sticks at 0.9 and separates at 1.1 of
// v_crit = sqrt(2 E_loop/mu), mu = m1 m2/(m1 + m2), with the rebound's speed from the
// energy left, (1/2) mu v_out^2 = (1/2) mu v^2 - E_loop.
TEST(UnequalPairs, HeadOnThresholdFollowsTheReducedMass) {
  for (const Pair& p : pairs()) {
    const PairConstants pc = derive_pair_constants(p.m1, p.m2);
    const double m1 = monomer_mass(p.m1), m2 = monomer_mass(p.m2), mu = m1 * m2 / (m1 + m2);
    const double v_crit = std::sqrt(2.0 * loop_energy(pc) / mu);
    for (double f : {0.9, 1.1}) {
      const double v = f * v_crit;
      Simulation sim = dimer(p, 0.2 * pc.delta_c, {v * m2 / (m1 + m2), 0, 0}, {-v * m1 / (m1 + m2), 0, 0});
      sim.set_dt_over_tc(0.02);
      sim.run(100000);  // 2000 t_c of the fastest pair
      EXPECT_EQ(sim.contact_count(), f < 1 ? 1u : 0u) << p.name << " at " << f << " v_crit";
      if (f > 1) {
        const double out = sim.particles().v[1].x - sim.particles().v[0].x, expected = v_crit * std::sqrt(f * f - 1);
        EXPECT_NEAR(out, expected, 0.03 * expected) << p.name;
      }
    }
  }
}

// Rolling without sliding: the pointers' tips move alike, r1 dtheta1 = -r2 dtheta2 (the
// sliding displacement r1 n1 - r2 n2 stays), and xi = R(n1 + n2) grows by R(dtheta1 -
// dtheta2). A roll of 90 degrees is a path of xi of pi R (for equal monomers a quarter turn of
// each): body 1 turns by pi r2/(r1 + r2), body 2 by -pi r1/(r1 + r2). It dissipates E_roll of
// the pair, 12 pi^2 gamma R xi_crit: k_r = 4 F_c/R held at xi_crit over that path.
TEST(UnequalPairs, NinetyDegreeRollDissipatesTheirERoll) {
  for (const Pair& p : pairs()) {
    const PairConstants pc = derive_pair_constants(p.m1, p.m2);
    const double R = pc.R, gamma = pc.gamma, xi = 0.5 * (p.m1.rolling_critical_m + p.m2.rolling_critical_m);
    EXPECT_NEAR(pc.E_roll, 12 * std::numbers::pi * std::numbers::pi * gamma * R * xi, 1e-12 * pc.E_roll) << p.name;
    PairGeometry g{{p.m1.radius_m + p.m2.radius_m - pc.delta_0, 0, 0}, {}, p.m1.radius_m, p.m2.radius_m};  // 1 at +x of 2
    ContactState s = new_contact_state(normalized(g.r12));
    const double r1 = p.m1.radius_m, r2 = p.m2.radius_m;
    const Vec3 w1{0, 2 * r2 / (r1 + r2), 0}, w2{0, -2 * r1 / (r1 + r2), 0};  // over a time of pi/2
    const int n = 20000;
    const double quarter = 0.5 * std::numbers::pi;
    double rolling = 0.0, other = 0.0;
    for (int k = 0; k < n; ++k) {
      advance_contact_state(s, w1, w2, normalized(g.r12), quarter / n);
      const InelasticLoss l = apply_inelastic_clamps(pc, g, s);
      rolling += l.rolling;
      other += l.sliding + l.twisting;
    }
    EXPECT_NEAR(rolling, pc.E_roll, 0.02 * pc.E_roll) << p.name;
    EXPECT_EQ(other, 0.0) << p.name;
  }
}

// An oblique collision with spins (offset by half the smaller radius, spins of 1e7 rad/s):
// the pair sticks, slides, rolls and twists, and its linear momentum and its angular momentum
// about the origin (orbital plus spin) stay what they were, to rounding.
TEST(UnequalPairs, AnObliqueCollisionConservesMomentumAndAngularMomentum) {
  for (const Pair& p : pairs()) {
    const PairConstants pc = derive_pair_constants(p.m1, p.m2);
    const double r = std::min(p.m1.radius_m, p.m2.radius_m);
    Simulation sim = dimer(p, 0.5 * pc.delta_c, {0.6, 0.1, 0}, {-0.2, 0, 0.05}, {2e6, -1e7, 3e6}, {-1e6, 4e6, 1e7},
                           {0, 0.5 * r, 0.2 * r});
    const Vec3 P0 = sim.linear_momentum(), L0 = sim.angular_momentum();
    const double p_scale = monomer_mass(p.m1) * 0.6, l_scale = norm(L0);
    bool touched = false;
    for (int k = 0; k < 200; ++k) {
      sim.run(100);
      touched = touched || sim.contact_count() == 1;
    }
    EXPECT_TRUE(touched) << p.name;
    const double lost = sim.ledger().sliding + sim.ledger().rolling + sim.ledger().twisting;
    std::printf("%s: tangential dissipation %.3g J; |dP| %.3g, |dL| %.3g of the scale\n", p.name, lost,
                norm(sim.linear_momentum() - P0) / p_scale, norm(sim.angular_momentum() - L0) / l_scale);
    EXPECT_LT(norm(sim.linear_momentum() - P0), 1e-12 * p_scale) << p.name;
    EXPECT_LT(norm(sim.angular_momentum() - L0), 1e-10 * l_scale) << p.name;
  }
}
