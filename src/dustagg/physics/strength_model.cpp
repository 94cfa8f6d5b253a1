#include "dustagg/physics/strength_model.hpp"

#include <cmath>
#include <numbers>

namespace dustagg::physics {

using std::numbers::pi;

double pull_off_force(double gamma, double r0) { return 3.0 * pi * gamma * (0.5 * r0); }

double prefactor_from_P0(double P0, double gamma, double r0) {
  return P0 * r0 * r0 / pull_off_force(gamma, r0);
}

double tensile_strength(const StrengthLaw& law, double gamma, double r0, double phi) {
  return law.C * pull_off_force(gamma, r0) / (r0 * r0) * std::pow(phi, law.beta);
}

double radius_for_strength(const StrengthLaw& law, double gamma, double phi, double P) {
  // P = C (3 pi/2) gamma phi^beta / r0.
  return law.C * 1.5 * pi * gamma * std::pow(phi, law.beta) / P;
}

double filling_factor_for_strength(const StrengthLaw& law, double gamma, double r0, double P) {
  return std::pow(P * r0 / (law.C * 1.5 * pi * gamma), 1.0 / law.beta);
}

double surface_energy_for_strength(const StrengthLaw& law, double r0, double phi, double P) {
  return P * r0 / (law.C * 1.5 * pi * std::pow(phi, law.beta));
}

double CalibratedPrefactor::C(double x) const { return a + b * std::log10(x); }

double CalibratedPrefactor::sigma_C(double x) const {
  const double l = std::log10(x);
  return std::sqrt(var_a + l * l * var_b + 2.0 * l * cov_ab);
}

const CalibratedPrefactor& dustagg_calibration() {
  // studies/universality/trend.json (test StrengthModel.TheCalibrationIsTheStudys).
  static const CalibratedPrefactor c{0.15293, 0.01123, 9.2681e-05, 1.4085e-05, 3.5454e-05, 0.0002287, 0.008422};
  return c;
}

double breaking_range_over_radius(const MaterialInputs& m) {
  return derive_pair_constants(m, m).delta_c / m.radius_m;
}

double compressive_strength(double gamma, double r0, double xi, double phi, double phi_max) {
  const double E_roll = 6.0 * pi * pi * gamma * r0 * xi;
  return E_roll / (r0 * r0 * r0) * std::pow(1.0 / phi - 1.0 / phi_max, -3.0);
}

}  // namespace dustagg::physics
