// Derived constants against the table of docs/physics.md, "Material and derived constants", to 4 significant figures.
#include <gtest/gtest.h>

#include <cmath>

#include "dustagg/physics/material.hpp"

using namespace dustagg::physics;

namespace {

// Equal to the table value in its `figures` significant figures (4 unless the table gives fewer).
void expect_sig4(double value, double table, const char* name, int figures = 4) {
  const double digit = std::pow(10.0, std::floor(std::log10(std::abs(table))) - (figures - 1));
  EXPECT_NEAR(value, table, 0.5 * digit + 1e-12 * std::abs(table)) << name;
}

}  // namespace

TEST(Material, IceMatchesPhysicsTable) {
  const MaterialInputs ice = ice_preset();
  const PairConstants p = derive_pair_constants(ice, ice);
  expect_sig4(p.R, 5.000e-8, "R");
  expect_sig4(monomer_mass(ice), 4.189e-18, "m0");
  expect_sig4(p.E_star, 3.733e9, "E*");
  expect_sig4(shear_modulus(ice), 2.800e9, "G");
  expect_sig4(p.G_star, 8.000e8, "G*");
  expect_sig4(p.G_red, 1.400e9, "G_red");
  expect_sig4(p.a0, 1.237e-8, "a0");
  expect_sig4(p.F_c, 4.712e-8, "F_c");
  expect_sig4(p.delta_c, 8.422e-10, "delta_c");
  expect_sig4(p.delta_0, 1.020e-9, "delta_0");
  expect_sig4(p.t_c, 1.937e-10, "t_c");
  expect_sig4(p.k_s, 79.18, "k_s");
  expect_sig4(p.k_r, 3.770, "k_r");
  expect_sig4(p.k_t, 1.414e-14, "k_t");
  expect_sig4(p.xi_s_crit, 4.307e-10, "xi_s_crit");
  expect_sig4(p.phi_t_crit, 0.01989, "phi_crit");
  expect_sig4(p.E_roll, 4.737e-16, "E_roll");
  expect_sig4(p.E_break, 6.123e-17, "E_break");
  expect_sig4(effective_sound_speed(ice, 0.1), 2.177, "c_s_eff(0.1)");
}

TEST(Material, SilicateMatchesPhysicsTable) {
  const MaterialInputs si = silicate_preset();
  const PairConstants p = derive_pair_constants(si, si);
  expect_sig4(p.R, 3.000e-7, "R");
  expect_sig4(monomer_mass(si), 2.398e-15, "m0");
  expect_sig4(p.E_star, 2.780e10, "E*");
  expect_sig4(shear_modulus(si), 2.308e10, "G");
  expect_sig4(p.G_star, 6.305e9, "G*");
  expect_sig4(p.G_red, 1.154e10, "G_red");
  expect_sig4(p.a0, 1.223e-8, "a0");
  expect_sig4(p.F_c, 5.655e-8, "F_c");
  expect_sig4(p.delta_c, 1.372e-10, "delta_c");
  expect_sig4(p.delta_0, 1.663e-10, "delta_0");
  expect_sig4(p.t_c, 1.707e-9, "t_c");
  expect_sig4(p.k_s, 617.0, "k_s");
  expect_sig4(p.k_r, 0.7540, "k_r");
  expect_sig4(p.k_t, 1.126e-13, "k_t");
  expect_sig4(p.xi_s_crit, 4.454e-10, "xi_s_crit");
  expect_sig4(p.E_roll, 1.421e-15, "E_roll");
  expect_sig4(p.E_break, 1.197e-17, "E_break");
  expect_sig4(effective_sound_speed(si, 0.1), 0.158, "c_s_eff(0.1)", 3);  // table gives 3 figures
}

// v_break = sqrt(2 E_break/m0) from the table's E_break and m0: 5.407 m/s for ice, 0.09992 m/s
// for silicate, whose c_s,eff(1) is 15.8 v_break against ice's 4.03.
TEST(Material, TheBreakingSpeedCarriesTheWorkThatBreaksAContact) {
  const MaterialInputs ice = ice_preset(), si = silicate_preset();
  expect_sig4(breaking_speed(ice), std::sqrt(2 * 6.123e-17 / 4.189e-18), "v_break ice", 3);
  expect_sig4(breaking_speed(si), std::sqrt(2 * 1.197e-17 / 2.398e-15), "v_break silicate", 3);
  for (const MaterialInputs& m : {ice, si})
    EXPECT_DOUBLE_EQ(0.5 * monomer_mass(m) * std::pow(breaking_speed(m), 2), derive_pair_constants(m, m).E_break);
  expect_sig4(effective_sound_speed(ice, 1.0) / breaking_speed(ice), 4.03, "c_s,eff(1)/v_break ice", 3);
  expect_sig4(effective_sound_speed(si, 1.0) / breaking_speed(si), 15.8, "c_s,eff(1)/v_break silicate", 3);
}

TEST(Material, TwistingModulusChoiceIsAFactorTwoMinusNu) {
  const MaterialInputs ice = ice_preset();
  const double reduced = derive_pair_constants(ice, ice, TwistingModulus::Reduced).k_t;
  const double sliding = derive_pair_constants(ice, ice, TwistingModulus::Sliding).k_t;
  EXPECT_NEAR(sliding / reduced, 1.0 / (2.0 - ice.poisson_ratio), 1e-12);
}

TEST(Material, ValidationNamesTheField) {
  MaterialInputs m = ice_preset();
  EXPECT_TRUE(validate(m).empty());
  m.radius_m = -1e-7;
  const auto errors = validate(m);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("radius"), std::string::npos);
}
