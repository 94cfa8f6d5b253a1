// The semi-analytic tensile-strength law of Tatsuuma et al. 2019 (section 4.1) and its
// inversions, plus the compressive strength of Kataoka et al. 2013. Identical monomers:
// F_c = 3 pi gamma R with R = r0/2.
//
//   P_max = C F_c/r0^2 phi^beta = C (3 pi/2) (gamma/r0) phi^beta      [Pa]
//
// C = 0.12 and beta = 1.8 (the paper's fit for ice at 0.1 um); beta = 2/(3 - D) in the
// semi-analytic picture, D the fractal dimension of the BCCA building blocks (1.9 -> 1.82).
#pragma once

#include "dustagg/physics/material.hpp"

namespace dustagg::physics {

struct StrengthLaw {
  double C = 0.12;    // dimensionless prefactor
  double beta = 1.8;  // exponent of phi
};

// Pull-off force of two identical monomers, 3 pi gamma r0/2 [N].
double pull_off_force(double surface_energy_J_m2, double radius_m);

// C that reproduces a prefactor P0 [Pa] (P_max = P0 phi^beta) at the given gamma and r0.
// The paper's rounded "6e5 Pa (gamma/0.1 J m^-2)(r0/0.1 um)^-1" is C = 0.1273.
double prefactor_from_P0(double P0_Pa, double surface_energy_J_m2, double radius_m);

double tensile_strength(const StrengthLaw& law, double surface_energy_J_m2, double radius_m,
                        double filling_factor);
// Inversions: each solves the forward law for one input, exactly.
double radius_for_strength(const StrengthLaw& law, double surface_energy_J_m2,
                           double filling_factor, double strength_Pa);
double filling_factor_for_strength(const StrengthLaw& law, double surface_energy_J_m2,
                                   double radius_m, double strength_Pa);
double surface_energy_for_strength(const StrengthLaw& law, double radius_m,
                                   double filling_factor, double strength_Pa);

// Kataoka et al. 2013: P = E_roll/r0^3 (1/phi - 1/phi_max)^-3 [Pa], E_roll = 6 pi^2 gamma r0 xi.
// Its low-phi limit E_roll/r0^3 phi^3 is what the paper's figures show.
double compressive_strength(double surface_energy_J_m2, double radius_m,
                            double rolling_critical_m, double filling_factor,
                            double phi_max = 0.33);

// dustagg's own calibration of C (studies/universality, trend.json): static stretches at
// N = 4096 of ice at r0 = 0.1, 0.3 and 0.9 um and of silicate give C = a + b log10(delta_c/r0)
// at beta = 1.8, a weak rise with the contacts' breaking range delta_c/r0 (C 0.113-0.131
// over the 37-fold range fitted). var/cov: the fit's covariance of a and b.
struct CalibratedPrefactor {
  double a = 0.0, b = 0.0, var_a = 0.0, var_b = 0.0, cov_ab = 0.0;
  double x_lo = 0.0, x_hi = 0.0;  // the delta_c/r0 it was fitted over
  double C(double delta_c_over_r0) const;
  double sigma_C(double delta_c_over_r0) const;  // the fit's standard error at that x
};
const CalibratedPrefactor& dustagg_calibration();
// delta_c/r0 of two identical monomers of the material.
double breaking_range_over_radius(const MaterialInputs& m);

// The range of filling factors the paper simulated; outside it the law is an extrapolation.
inline constexpr double kModelPhiMin = 0.01;
inline constexpr double kModelPhiMax = 0.5;

}  // namespace dustagg::physics
