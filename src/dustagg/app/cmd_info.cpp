// `dustagg info`: the material inputs and every derived constant, with units; with --state,
// also a saved state's contacts and the largest time step they integrate stably.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dustagg/app/commands.hpp"
#include "dustagg/engine/simulation.hpp"
#include "dustagg/io/state_file.hpp"
#include "dustagg/measure/vibration.hpp"
#include "dustagg/physics/contact_law.hpp"

namespace dustagg::app {

namespace {

struct InfoOptions {
  MaterialOptions material;
  double phi = 0.1;
  double dt_tc = 0.1;
  bool json = false;
  std::string state;  // a state file to describe, or empty
};

// A saved state's size, filling factor and contacts, and its stability bound: the largest time
// step velocity Verlet integrates stably on its contacts (measure/vibration.hpp), which is what
// a stretch of it may use at most.
void print_state_info(const std::string& path, const physics::MaterialInputs& m, physics::TwistingModulus twisting,
                      bool json) {
  SimulationSettings settings;
  settings.material = m;
  settings.twisting = twisting;
  const Simulation sim(read_state_file(path), settings);
  const measure::StabilityBound bound = measure::stability_bound(sim);
  const double n = static_cast<double>(sim.particles().size());
  const double coordination = 2.0 * static_cast<double>(sim.contact_count()) / n;
  if (json) {
    nlohmann::ordered_json j{{"state", path},
                             {"N", sim.particles().size()},
                             {"filling_factor", sim.filling_factor()},
                             {"contacts", sim.contact_count()},
                             {"coordination", coordination},
                             {"omega_max_tc", bound.omega_tc},
                             {"damping_rate_tc", bound.damping_rate_tc},
                             {"stable_dt_tc", bound.stable_dt_tc}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("state %s\n  N %zu, phi %.5g, %zu contacts (coordination %.4g)\n", path.c_str(), sim.particles().size(),
              sim.filling_factor(), sim.contact_count(), coordination);
  if (bound.stable_dt_tc > 0)
    std::printf("  highest contact frequency omega_max t_c = %.4g, damping rate lambda_max t_c = %.3g (k_n = %g): "
                "stable below dt = %.4g t_c\n",
                bound.omega_tc, bound.damping_rate_tc, sim.settings().damping_kn, bound.stable_dt_tc);
  else
    std::printf("  no contacts: no stability bound from them\n");
}

}  // namespace

namespace {

// One printed quantity: its key (the JSON key too), value, unit and meaning.
struct Quantity { const char* key; double value; const char* unit; std::string what; };

}  // namespace

void print_material_info(const physics::MaterialInputs& m, physics::TwistingModulus twisting,
                         double phi, double dt_tc, bool json) {
  const physics::PairConstants p = physics::derive_pair_constants(m, m, twisting);
  const char* twisting_name = twisting == physics::TwistingModulus::Reduced ? "reduced" : "sliding";
  char phi_text[64];
  std::snprintf(phi_text, sizeof phi_text, "effective sound speed at phi = %.3g", phi);
  const std::vector<Quantity> inputs = {
      {"r0", m.radius_m, "m", "monomer radius"},
      {"rho0", m.density_kg_m3, "kg/m^3", "material density"},
      {"gamma", m.surface_energy_J_m2, "J/m^2", "surface energy"},
      {"nu", m.poisson_ratio, "", "Poisson's ratio"},
      {"E", m.youngs_modulus_Pa, "Pa", "Young's modulus"},
      {"xi_crit", m.rolling_critical_m, "m", "critical rolling displacement"}};
  const std::vector<Quantity> derived = {
      {"R", p.R, "m", "reduced radius r1 r2/(r1+r2)"},
      {"m0", physics::monomer_mass(m), "kg", "monomer mass"},
      {"E_star", p.E_star, "Pa", "reduced Young's modulus"},
      {"G", physics::shear_modulus(m), "Pa", "shear modulus E/(2(1+nu))"},
      {"G_star", p.G_star, "Pa", "sliding shear modulus"},
      {"G_red", p.G_red, "Pa", "reduced shear modulus (twisting)"},
      {"a0", p.a0, "m", "equilibrium contact radius"},
      {"F_c", p.F_c, "N", "pull-off force 3 pi gamma R"},
      {"delta_c", p.delta_c, "m", "critical separation (breaking)"},
      {"delta_0", p.delta_0, "m", "equilibrium overlap"},
      {"t_c", p.t_c, "s", "characteristic time"},
      {"dt", dt_tc * p.t_c, "s", "time step (dt_tc t_c)"},
      {"k_s", p.k_s, "N/m", "sliding spring 8 a0 G*"},
      {"k_r", p.k_r, "N/m", "rolling spring 4 F_c/R"},
      {"k_t", p.k_t, "N m", "twisting spring 16/3 G a0^3"},
      {"xi_s_crit", p.xi_s_crit, "m", "critical sliding displacement"},
      {"phi_crit", p.phi_t_crit, "rad", "critical twisting angle 1/(16 pi)"},
      {"E_roll", p.E_roll, "J", "energy to roll 90 degrees"},
      {"E_break", p.E_break, "J", "work from equilibrium to breaking"},
      {"v_break", physics::breaking_speed(m), "m/s", "breaking speed sqrt(2 E_break/m0)"},
      {"c_damp_per_kn", physics::damping_coefficient(p, 1.0), "kg/s", "m0/t_c: damping coefficient per unit k_n"},
      {"phi", phi, "", "filling factor of the next line"},
      {"c_s_eff", physics::effective_sound_speed(m, phi), "m/s", phi_text}};
  if (json) {
    nlohmann::ordered_json j;
    j["material"] = m.name;
    j["twisting_modulus"] = twisting_name;
    for (const auto* list : {&inputs, &derived})
      for (const Quantity& q : *list) j[q.key] = q.value;
    std::cout << j.dump(2) << "\n";
    return;
  }
  auto print = [](const std::vector<Quantity>& list) {
    for (const Quantity& q : list) std::printf("  %-12s %13.4e %-8s %s\n", q.key, q.value, q.unit, q.what.c_str());
  };
  std::printf("material %s (SI units)\n inputs\n", m.name.c_str());
  print(inputs);
  std::printf(" derived (identical monomers; twisting modulus: %s)\n", twisting_name);
  print(derived);
}

void register_info(CLI::App& app) {
  auto opts = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand("info", "print a material's inputs and derived contact constants");
  opts->material.add_to(*cmd);
  cmd->add_option("--phi", opts->phi, "filling factor for the effective sound speed")
      ->check(CLI::Range(1e-6, 0.74))->capture_default_str();
  cmd->add_option("--dt-tc", opts->dt_tc, "time step in units of t_c")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_flag("--json", opts->json, "print one JSON object (SI)");
  cmd->add_option("--state", opts->state,
                  "instead: a state file's contacts and the largest stable time step of them (the material as given)");
  cmd->callback([opts] {
    if (!opts->state.empty()) {
      print_state_info(opts->state, opts->material.resolve(), opts->material.twisting_modulus(), opts->json);
      return;
    }
    print_material_info(opts->material.resolve(), opts->material.twisting_modulus(), opts->phi,
                        opts->dt_tc, opts->json);
  });
}

}  // namespace dustagg::app
