#include "dustagg/physics/material.hpp"

#include <cmath>
#include <numbers>

#include "dustagg/physics/jkr.hpp"

namespace dustagg::physics {

using std::numbers::pi;

MaterialInputs ice_preset() {
  return {"ice", 0.1e-6, 1000.0, 0.100, 0.25, 7.0e9, 8.0e-10};
}

MaterialInputs silicate_preset() {
  return {"silicate", 0.6e-6, 2650.0, 0.020, 0.17, 54.0e9, 20.0e-10};
}

std::optional<MaterialInputs> material_preset(const std::string& name) {
  if (name == "ice") return ice_preset();
  if (name == "silicate") return silicate_preset();
  return std::nullopt;
}

std::vector<std::string> material_preset_names() { return {"ice", "silicate"}; }

std::vector<std::string> validate(const MaterialInputs& m) {
  std::vector<std::string> errors;
  auto positive = [&](double v, const char* key, const char* unit) {
    if (!(v > 0.0) || !std::isfinite(v))
      errors.push_back(std::string(key) + " must be a positive finite number in " + unit);
  };
  positive(m.radius_m, "radius", "m");
  positive(m.density_kg_m3, "density", "kg/m^3");
  positive(m.surface_energy_J_m2, "surface_energy", "J/m^2");
  positive(m.youngs_modulus_Pa, "youngs_modulus", "Pa");
  positive(m.rolling_critical_m, "rolling_critical", "m");
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
    errors.push_back("poisson_ratio must lie in (-1, 0.5)");
  return errors;
}

double monomer_mass(const MaterialInputs& m) {
  return 4.0 / 3.0 * pi * std::pow(m.radius_m, 3) * m.density_kg_m3;
}

double shear_modulus(const MaterialInputs& m) {
  return m.youngs_modulus_Pa / (2.0 * (1.0 + m.poisson_ratio));
}

double effective_sound_speed(const MaterialInputs& m, double filling_factor) {
  const double E_roll = 6.0 * pi * pi * m.surface_energy_J_m2 * m.radius_m * m.rolling_critical_m;
  return std::sqrt(E_roll / (m.density_kg_m3 * std::pow(m.radius_m, 3))) * filling_factor;
}

PairConstants derive_pair_constants(const MaterialInputs& m1, const MaterialInputs& m2,
                                    TwistingModulus twisting) {
  PairConstants p;
  const double r1 = m1.radius_m, r2 = m2.radius_m;
  const double nu1 = m1.poisson_ratio, nu2 = m2.poisson_ratio;
  const double G1 = shear_modulus(m1), G2 = shear_modulus(m2);
  p.R = r1 * r2 / (r1 + r2);
  p.E_star = 1.0 / ((1 - nu1 * nu1) / m1.youngs_modulus_Pa + (1 - nu2 * nu2) / m2.youngs_modulus_Pa);
  p.G_star = 1.0 / ((2 - nu1) / G1 + (2 - nu2) / G2);
  p.G_red = G1 * G2 / (G1 + G2);
  // Work of adhesion of unlike surfaces by the Berthelot rule; gamma itself for like ones.
  p.gamma = std::sqrt(m1.surface_energy_J_m2 * m2.surface_energy_J_m2);
  p.a0 = std::cbrt(9.0 * pi * p.gamma * p.R * p.R / p.E_star);
  p.F_c = 3.0 * pi * p.gamma * p.R;
  p.delta_c = p.a0 * p.a0 / (2.0 * std::cbrt(6.0) * p.R);
  p.delta_0 = p.a0 * p.a0 / (3.0 * p.R);
  const double rho = 0.5 * (m1.density_kg_m3 + m2.density_kg_m3);
  p.t_c = 0.95 * std::pow(2.0 * p.R, 7.0 / 6.0) * std::sqrt(rho) /
          (std::pow(p.gamma, 1.0 / 6.0) * std::cbrt(p.E_star));
  p.k_s = 8.0 * p.a0 * p.G_star;
  p.k_r = 4.0 * p.F_c / p.R;
  const double G_twist = twisting == TwistingModulus::Reduced ? p.G_red : p.G_star;
  p.k_t = 16.0 / 3.0 * G_twist * std::pow(p.a0, 3);
  // Wada et al. 2007: xi_s,crit = (2 - nu) a0/(16 pi); the mean nu for unlike materials.
  p.xi_s_crit = (2.0 - 0.5 * (nu1 + nu2)) * p.a0 / (16.0 * pi);
  p.xi_r_crit = 0.5 * (m1.rolling_critical_m + m2.rolling_critical_m);
  p.phi_t_crit = 1.0 / (16.0 * pi);
  p.E_roll = 12.0 * pi * pi * p.gamma * p.R * p.xi_r_crit;
  p.E_break = jkr::break_energy_over_Fc_deltac() * p.F_c * p.delta_c;
  const double mass1 = monomer_mass(m1), mass2 = monomer_mass(m2);
  p.m_eff = 2.0 * mass1 * mass2 / (mass1 + mass2);
  return p;
}

double breaking_speed(const MaterialInputs& m) {
  return std::sqrt(2.0 * derive_pair_constants(m, m).E_break / monomer_mass(m));
}

const MaterialInputs& slowest_material(const MaterialInputs& first, const std::vector<MaterialInputs>& others) {
  const MaterialInputs* slowest = &first;
  for (const MaterialInputs& m : others)
    if (effective_sound_speed(m, 1.0) < effective_sound_speed(*slowest, 1.0)) slowest = &m;
  return *slowest;
}

}  // namespace dustagg::physics
