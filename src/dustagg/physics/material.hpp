// Material inputs (the paper's Table 1) and the contact constants derived from them
// (docs/physics.md, "Material and derived constants"; Wada et al. 2007). Pure data and formulas: no I/O.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace dustagg::physics {

// What a user specifies for one monomer material. SI units throughout.
struct MaterialInputs {
  std::string name;                 // "ice", "silicate" or user-chosen
  double radius_m = 0.0;            // r0, monomer radius [m]
  double density_kg_m3 = 0.0;       // rho0 [kg/m^3]
  double surface_energy_J_m2 = 0.0; // gamma [J/m^2]
  double poisson_ratio = 0.0;       // nu [-]
  double youngs_modulus_Pa = 0.0;   // E [Pa]
  double rolling_critical_m = 0.0;  // xi_crit, critical rolling displacement [m]
};

MaterialInputs ice_preset();       // r0 0.1 um, rho 1000, gamma 0.1, nu 0.25, E 7 GPa, xi 8 A
MaterialInputs silicate_preset();  // r0 0.6 um, rho 2650, gamma 0.02, nu 0.17, E 54 GPa, xi 20 A
std::optional<MaterialInputs> material_preset(const std::string& name);
std::vector<std::string> material_preset_names();

// Empty when the inputs are physical; otherwise one message per offending field.
std::vector<std::string> validate(const MaterialInputs& m);

// Which shear modulus sets the twisting stiffness k_t = 16/3 G a0^3. Wada et al. 2007 use
// the reduced shear modulus G1 G2/(G1+G2) (docs/physics.md, "Material and derived constants"); some codes use the
// sliding modulus G* instead, a factor 1/(2 - nu) smaller.
enum class TwistingModulus { Reduced, Sliding };

// Everything the contact law needs for one pair of materials/radii. SI units.
struct PairConstants {
  double R = 0;            // reduced radius r1 r2/(r1 + r2) [m]
  double E_star = 0;       // reduced Young's modulus [Pa]
  double G_star = 0;       // sliding shear modulus [(2-nu1)/G1 + (2-nu2)/G2]^-1 [Pa]
  double G_red = 0;        // reduced shear modulus G1 G2/(G1 + G2) [Pa]
  double gamma = 0;        // surface energy of the pair, sqrt(gamma1 gamma2) [J/m^2]
  double a0 = 0;           // equilibrium contact radius (9 pi gamma R^2/E*)^(1/3) [m]
  double F_c = 0;          // pull-off force 3 pi gamma R [N]
  double delta_c = 0;      // critical (breaking) separation a0^2/(2 6^(1/3) R) [m]
  double delta_0 = 0;      // equilibrium overlap a0^2/(3R) [m]
  double t_c = 0;          // characteristic time 0.95 r^(7/6) rho^(1/2)/(gamma^(1/6) E*^(1/3)), r = 2R [s]
  double k_s = 0;          // sliding spring 8 a0 G* [N/m]
  double k_r = 0;          // rolling spring 4 F_c/R [N/m]
  double k_t = 0;          // twisting spring 16/3 G a0^3 [N m]
  double xi_s_crit = 0;    // critical sliding displacement (2 - nu) a0/(16 pi) [m]
  double xi_r_crit = 0;    // critical rolling displacement [m]
  double phi_t_crit = 0;   // critical twisting angle 1/(16 pi) [rad]
  double E_roll = 0;       // energy to roll 90 degrees, 12 pi^2 gamma R xi_crit [J]
  double E_break = 0;      // work from equilibrium to breaking, 1.5426 F_c delta_c [J]
  double m_eff = 0;        // 2 m1 m2/(m1 + m2): m0 for identical monomers [kg]
};

PairConstants derive_pair_constants(const MaterialInputs& m1, const MaterialInputs& m2,
                                    TwistingModulus twisting = TwistingModulus::Reduced);

// Per-monomer quantities of one material.
double monomer_mass(const MaterialInputs& m);            // 4/3 pi r0^3 rho0 [kg]
double shear_modulus(const MaterialInputs& m);           // E/(2(1+nu)) [Pa]
// Kataoka et al. 2013 effective sound speed of a compressed aggregate,
// sqrt(E_roll/(rho0 r0^3)) phi [m/s], with E_roll of identical monomers.
double effective_sound_speed(const MaterialInputs& m, double filling_factor);
// The breaking speed v_break = sqrt(2 E_break/m0) of identical monomers [m/s]: the speed at
// which a monomer carries the work that breaks one contact (E_break, Wada et al. 2007). A face
// pressing or pulling the aggregate near this speed breaks contacts it only means to load: the
// protocols cap their face speeds at a fraction of it (docs/physics.md, "The protocol").
double breaking_speed(const MaterialInputs& m);
// Of a mix's materials, the one of lowest c_s,eff: the protocols set their face speeds by it,
// so that the mix is compressed and stretched as slowly as its slowest material needs.
const MaterialInputs& slowest_material(const MaterialInputs& first, const std::vector<MaterialInputs>& others);

}  // namespace dustagg::physics
