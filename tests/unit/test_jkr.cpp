// JKR normal force: special points, inversion, dU/d(delta) = F, and the quasi-static pull.
#include <gtest/gtest.h>

#include <cmath>

#include "dustagg/engine/simulation.hpp"
#include "dustagg/physics/contact_law.hpp"
#include "dustagg/physics/jkr.hpp"
#include "support/fixtures.hpp"

using namespace dustagg;
using namespace dustagg::physics;

TEST(Jkr, SpecialPoints) {
  // delta = 0 on the stable branch: x = (2/3)^(2/3) = 0.7631, F = -8/9 F_c.
  EXPECT_NEAR(jkr::contact_radius_ratio(0.0), 0.7631428, 1e-7);
  EXPECT_NEAR(jkr::force_over_Fc(jkr::contact_radius_ratio(0.0)), -8.0 / 9.0, 1e-12);
  // delta = -delta_c: x = 6^(-2/3) = 0.3029, F = -5/9 F_c.
  EXPECT_NEAR(jkr::contact_radius_ratio(-1.0), std::pow(6.0, -2.0 / 3.0), 1e-12);
  EXPECT_NEAR(jkr::force_over_Fc(jkr::kXBreak), -5.0 / 9.0, 1e-12);
  EXPECT_NEAR(jkr::overlap_over_deltac(jkr::kXBreak), -1.0, 1e-12);
  EXPECT_NEAR(jkr::overlap_over_deltac(jkr::kXTouch), 0.0, 1e-12);
  // Peak pull -F_c at x = 2^(-2/3), where dF/dx = 0.
  const double x_peak = std::pow(2.0, -2.0 / 3.0);
  EXPECT_NEAR(jkr::force_over_Fc(x_peak), -1.0, 1e-12);
  const double h = 1e-6;
  EXPECT_NEAR((jkr::force_over_Fc(x_peak + h) - jkr::force_over_Fc(x_peak - h)) / (2 * h), 0.0, 1e-8);
  // Equilibrium x = 1: no force, delta = delta_0 = (4/3) 6^(1/3)/... i.e. delta_0/delta_c.
  EXPECT_NEAR(jkr::force_over_Fc(1.0), 0.0, 1e-15);
  const PairConstants pc = derive_pair_constants(ice_preset(), ice_preset());
  EXPECT_NEAR(jkr::overlap_over_deltac(1.0) * pc.delta_c, pc.delta_0, 1e-12 * pc.delta_0);
}

TEST(Jkr, InversionRecoversTheContactRadius) {
  // Backward error everywhere on the branch: the overlap of the root equals the input.
  for (double x = jkr::kXBreak + 1e-9; x < 4.0; x *= 1.013) {
    const double d = jkr::overlap_over_deltac(x);
    for (double guess : {0.0, 0.5 * x, 2.0 * x})
      EXPECT_NEAR(jkr::overlap_over_deltac(jkr::contact_radius_ratio(d, guess)), d,
                  4e-15 * std::max(1.0, std::abs(d)))  // a few ulps of d
          << "x=" << x;
  }
  // Forward error away from the fold at the breaking point (where dx ~ sqrt(d + 1)).
  for (double x = 0.31; x < 4.0; x *= 1.013) {
    const double d = jkr::overlap_over_deltac(x);
    EXPECT_NEAR(jkr::contact_radius_ratio(d), x, 1e-12 * x) << "x=" << x;
    EXPECT_NEAR(jkr::contact_radius_ratio(d, 0.5 * x), x, 1e-12 * x);
    EXPECT_NEAR(jkr::contact_radius_ratio(d, 2.0 * x), x, 1e-12 * x);
  }
}

TEST(Jkr, ForceIsTheDerivativeOfTheEnergy) {
  const PairConstants pc = derive_pair_constants(ice_preset(), ice_preset());
  for (double d_over_dc : {-0.95, -0.6, -0.2, 0.0, 0.5, 1.0, 1.2114, 2.0, 5.0}) {
    const double delta = d_over_dc * pc.delta_c;
    const double h = 1e-5 * pc.delta_c;
    const double dU = (jkr_normal_energy(pc, delta + h) - jkr_normal_energy(pc, delta - h)) / (2 * h);
    EXPECT_NEAR(dU, jkr_normal_force(pc, delta), 1e-7 * pc.F_c) << "delta/delta_c=" << d_over_dc;
  }
}

TEST(Jkr, StiffnessIsTheDerivativeOfTheForce) {
  const PairConstants pc = derive_pair_constants(ice_preset(), ice_preset());
  for (double d_over_dc : {-0.99, -0.95, -0.6, -0.2, 0.0, 0.5, 1.0, 1.2114, 2.0, 5.0}) {
    const double delta = d_over_dc * pc.delta_c;
    const double h = 1e-6 * pc.delta_c;
    const double dF = (jkr_normal_force(pc, delta + h) - jkr_normal_force(pc, delta - h)) / (2 * h);
    const double k = jkr::stiffness_over_Fc_per_deltac(jkr::contact_radius_ratio(delta / pc.delta_c)) * pc.F_c / pc.delta_c;
    EXPECT_NEAR(k, dF, 1e-6 * std::max(1.0, std::abs(dF) * pc.delta_c / pc.F_c) * pc.F_c / pc.delta_c)
        << "delta/delta_c=" << d_over_dc;
  }
  // At equilibrium (x = 1): 6 / (6^(1/3) 10/3) = 0.99 F_c/delta_c; negative between the
  // breaking point and the force's minimum -F_c at x = 2^(-2/3) = 0.630.
  EXPECT_NEAR(jkr::stiffness_over_Fc_per_deltac(1.0), 1.8 / std::cbrt(6.0), 1e-15);
  EXPECT_LT(jkr::stiffness_over_Fc_per_deltac(0.62), 0.0);
  EXPECT_GT(jkr::stiffness_over_Fc_per_deltac(0.64), 0.0);
}

TEST(Jkr, BreakEnergyConstant) {
  EXPECT_NEAR(jkr::break_energy_over_Fc_deltac(), 1.5426, 5e-5);
}

// Pull a bonded dimer quasi-statically (positions set, no dynamics) from equilibrium to
// breaking; the work done against the contact is E_break = 1.5426 F_c delta_c.
TEST(Jkr, QuasiStaticPullDoesTheBreakingWork) {
  const MaterialInputs ice = ice_preset();
  const PairConstants pc = derive_pair_constants(ice, ice);
  Particles p;
  const double r = ice.radius_m;
  p.add({-r + 0.5 * pc.delta_0, 0, 0}, {}, {}, r, ice.density_kg_m3);
  p.add({r - 0.5 * pc.delta_0, 0, 0}, {}, {}, r, ice.density_kg_m3);
  Simulation sim(std::move(p), PeriodicBox({40 * r, 40 * r, 40 * r}), fixtures::ice_settings());
  ASSERT_EQ(sim.contact_count(), 1u);
  EXPECT_NEAR(sim.particles().force[0].x, 0.0, 1e-9 * pc.F_c);

  // Trapezoid rule over separation steps of delta_c/20000; work by the puller = -int F dsep.
  const double step = pc.delta_c / 20000.0;
  double work = 0.0;
  double f_prev = sim.particles().force[1].x;  // force on the right monomer (+x is outward)
  int steps = 0;
  while (sim.contact_count() == 1) {
    sim.mutable_particles().x[1].x += step;
    sim.refresh();
    if (sim.contact_count() == 0) break;
    const double f = sim.particles().force[1].x;
    work -= 0.5 * (f + f_prev) * step;
    f_prev = f;
    ++steps;
  }
  const double separation_at_break = sim.particles().x[1].x - sim.particles().x[0].x - 2 * r;
  EXPECT_NEAR(separation_at_break, pc.delta_c, 2 * step);
  EXPECT_NEAR(work / (pc.F_c * pc.delta_c), 1.5426, 0.01 * 1.5426);
  // The breaking step dissipates the JKR energy left at -delta_c, per the ledger.
  EXPECT_GT(sim.ledger().normal, 0.0);

  // Once broken, the pair does not interact at -delta_c < delta < 0 ...
  sim.mutable_particles().x[1].x = sim.particles().x[0].x + 2 * r + 0.5 * pc.delta_c;
  sim.refresh();
  EXPECT_EQ(sim.contact_count(), 0u);
  EXPECT_EQ(sim.particles().force[1].x, 0.0);
  // ... until the surfaces touch again, when the contact forms at F = -8/9 F_c.
  sim.mutable_particles().x[1].x = sim.particles().x[0].x + 2 * r;
  sim.refresh();
  EXPECT_EQ(sim.contact_count(), 1u);
  EXPECT_NEAR(sim.particles().force[1].x, -8.0 / 9.0 * pc.F_c, 1e-6 * pc.F_c);
}
