#include "dustagg/run/config_schema.hpp"

#include <cstdio>
#include <stdexcept>

namespace dustagg {

namespace {

using T = ConfigKey::Type;
constexpr double kHuge = 1e300;
constexpr double kMaxSteps = 1125899906842624.0;  // 2^50
constexpr double kMaxSeed = 9223372036854775807.0; // 2^63 - 1

// The six inputs of a material, which [material] and [mix] both take (their ranges stated once).
std::vector<ConfigKey> material_inputs(const char* section) {
  return {
      {section, "radius", T::Number, "preset's", 0, 1.0, true, "m", "", "monomer radius r0"},
      {section, "density", T::Number, "preset's", 0, 1e5, true, "kg/m^3", "", "material density rho0"},
      {section, "surface_energy", T::Number, "preset's", 0, 100, true, "J/m^2", "", "surface energy gamma"},
      {section, "poisson_ratio", T::Number, "preset's", -0.999, 0.499, false, "", "", "Poisson's ratio nu"},
      {section, "youngs_modulus", T::Number, "preset's", 0, 1e13, true, "Pa", "", "Young's modulus E"},
      {section, "rolling_critical", T::Number, "preset's", 0, 1e-3, true, "m", "", "critical rolling displacement xi_crit"},
  };
}

std::vector<ConfigKey> joined(std::initializer_list<std::vector<ConfigKey>> parts) {
  std::vector<ConfigKey> out;
  for (const auto& part : parts) out.insert(out.end(), part.begin(), part.end());
  return out;
}

const std::vector<ConfigKey> kSchema = joined({{
    // section, key, type, default, lo, hi, lo_open, unit, choices, doc
    {"", "protocol", T::String, "\"converged\"", 0, 0, false, "", "converged|paper-2019",
     "the defaults of [compress] and [stretch]: \"converged\", every choice measured to give the static, "
     "converged strength (docs/validation.md, \"The protocol\"), or \"paper-2019\", Tatsuuma et al. 2019 as "
     "printed (compression at c_s,eff, v_b = 0.1 m/s, windows of 10,000 steps, 0.1 t_c throughout); keys "
     "given in the config override either"},
    {"material", "preset", T::String, "\"ice\"", 0, 0, false, "", "ice|silicate",
     "Table 1 of Tatsuuma et al. 2019: ice (r0 0.1 um, rho0 1000 kg/m^3, gamma 0.1 J/m^2, nu 0.25, E 7 GPa, "
     "xi_crit 8 A) or silicate (0.6 um, 2650, 0.02, 0.17, 54 GPa, 20 A); the keys below override single inputs"},
}, material_inputs("material"), {
    {"material", "twisting_modulus", T::String, "\"reduced\"", 0, 0, false, "", "reduced|sliding",
     "shear modulus of the twisting spring k_t = 16/3 G a0^3: the reduced G1 G2/(G1 + G2) (Wada et al. 2007) "
     "or the sliding G*, a factor 1/(2 - nu) smaller"},

    {"mix", "preset", T::String, "required", 0, 0, false, "", "ice|silicate",
     "a second material, mixed into the aggregate: material 1 (the [material] section's is material 0); the keys "
     "below override its single inputs as in [material]. Each pair takes its constants from its two monomers "
     "(docs/physics.md, \"Unequal monomers\")"},
}, material_inputs("mix"), {
    {"mix", "number_fraction", T::Number, "with [generate]: this or mass_fraction", 0, 1.0, true, "", "",
     "with [generate]: the fraction of the monomers of the second material (rounded to whole monomers, chosen at "
     "random from the seed); with [particles] file, the file's material column says which monomer is which"},
    {"mix", "mass_fraction", T::Number, "with [generate]: this or number_fraction", 0, 1.0, true, "", "",
     "with [generate]: the mass fraction of the second material (converted to a number fraction by the "
     "monomers' masses)"},

    {"particles", "file", T::String, "none", 0, 0, false, "path", "",
     "extended XYZ file of the starting monomers (relative to the config file); instead of [generate]"},
    {"particles", "state", T::String, "none", 0, 0, false, "path", "",
     "a saved state file (compressed.state, final.state, ...) to continue from exactly"},
    {"particles", "checksum", T::String, "none", 0, 0, false, "", "",
     "\"fnv1a64:<16 hex digits>\" of the file or state: the run refuses another file (a resolved config.toml "
     "records it)"},
    {"particles", "order", T::String, "\"input\"", 0, 0, false, "", "input|spatial",
     "with file: renumber the monomers along a Morton curve (faster for files numbered at random); "
     "input_order.tsv maps the new numbers back"},

    {"generate", "kind", T::String, "\"bcca\"", 0, 0, false, "", "bcca|bpca",
     "ballistic cluster-cluster (N a power of two) or particle-cluster aggregation"},
    {"generate", "n", T::Integer, "required", 1, 16777216, false, "", "", "number of monomers N"},
    {"generate", "seed", T::Integer, "1", 0, kMaxSeed, false, "", "", "seed of the aggregate's random stream"},
    {"generate", "radius_distribution", T::String, "\"monodisperse\"", 0, 0, false, "", "monodisperse|lognormal|normal|table",
     "monomers of the material's radius r0, or radii drawn with number mean r0: log-normal, or normal truncated "
     "below at radius_min_fraction r0, or from radius_table (generate/radius_distribution.hpp)"},
    {"generate", "radius_table", T::RadiusTable, "required with \"table\"", 0, 1e3, true, "r0", "",
     "a measured size distribution: [[radius, weight], ...], each radius in units of r0 and drawn with probability "
     "proportional to its number weight (at most 256 radii, e.g. a histogram's bin centres and counts)"},
    {"generate", "radius_relative_sd", T::Number, "required with a distribution", 0, 3.0, true, "", "",
     "the distribution's standard deviation over its mean (Gundlach et al. 2018's ice: 1.11/2.38 = 0.47)"},
    {"generate", "radius_min_fraction", T::Number, "normal: 0.2", 0, 1.0, true, "r0", "", "normal: the smallest radius"},
    {"generate", "radius_bins", T::Integer, "with a distribution: 32", 1, 256, false, "", "",
     "the drawn radii are binned in ln r, each monomer taking its bin's mean radius (one set of pair constants per "
     "pair of bins)"},

    {"integrator", "dt_tc", T::Number, "0.1", 0, 0.3, true, "t_c",
     "", "time step of every stage without its own, in units of the contact time t_c"},
    {"integrator", "damping_kn", T::Number, "0.01", 0, 10, false, "", "",
     "normal damping k_n: the dashpot -k_n (m0/t_c) v_n on every contact"},
    {"integrator", "skin_r0", T::Number, "0.1", 0, 1.0, true, "r0", "",
     "neighbour-list skin of the first build; later builds follow how long a list lasts, within half to four times it (changes the speed, never a result)"},
    {"integrator", "max_energy_drift", T::Number, "0.05", 0, 1.0, false, "", "",
     "stop when kinetic + elastic + dissipated - boundary work drifts by more than this fraction of the "
     "energy scale (0: never)"},

    {"compress", "target_filling_factor", T::Number, "required", 0, 0.6, true, "", "",
     "phi_init: the filling factor the box shrinks to"},
    {"compress", "speed_factor", T::Number, "1.0", 0, 10, true, "", "",
     "face speed = speed_factor c_s,eff(phi), with c_s,eff = sqrt(E_roll/(rho0 r0^3)) phi (Kataoka et al. 2013)"},
    {"compress", "speed_phi_min", T::Number, "half the lowest target, at most speed_phi_max (paper-2019: none)", 0,
     0.6, false, "", "",
     "evaluate c_s,eff at no lower filling factor than this: a floor under the face speed, in the material's "
     "own terms (0: none)"},
    {"compress", "speed_phi_max", T::Number, "0.05 (paper-2019: none)", 0, 0.6, false, "", "",
     "evaluate c_s,eff at no higher filling factor than this: a cap on the face speed (0: none)"},
    {"compress", "min_face_speed", T::Number, "0 (none)", 0, 10, false, "m/s", "", "a floor under the face speed"},
    {"compress", "max_face_speed", T::Number, "0 (none)", 0, 100, false, "m/s", "", "a cap on the face speed"},
    {"compress", "max_speed_over_v_break", T::Number, "0.25 (paper-2019: 0)", 0, 10, false, "v_break", "",
     "a cap on the face speed as a fraction of the breaking speed v_break = sqrt(2 E_break/m0) (0: none)"},
    {"compress", "dt_tc", T::Number, "0.2 (paper-2019: 0, [integrator] dt_tc)", 0, 0.3, false, "t_c", "",
     "the compression's own time step (0: [integrator] dt_tc)"},
    {"compress", "initial_box_side_rg", T::Number, "2.582 (2 sqrt(5/3))", 0.5, 50, false, "r_g", "",
     "side of the periodic cube the aggregate starts in (enlarged in 2% steps until no monomer overlaps an image)"},
    {"compress", "relax_steps", T::Integer, "0", 0, 1099511627776.0, false, "steps", "",
     "steps in the fixed box before the shrink, with relax_damping_kn"},
    {"compress", "relax_damping_kn", T::Number, "1", 0, 100, false, "", "", "k_n while relaxing"},
    {"compress", "settle_steps", T::Integer, "10000 (paper-2019: 20000)", 0, 1099511627776.0, false, "steps", "",
     "steps in the fixed box after the target is reached (also for each snapshot)"},
    {"compress", "average_steps", T::Integer, "1000 (paper-2019: 2000)", 1, 1099511627776.0, false, "steps", "",
     "window of the pressure average in compress.tsv"},
    {"compress", "max_steps", T::Integer, "2^40", 1, kMaxSteps, false, "steps", "", "stop the shrink after this many steps"},
    {"compress", "snapshot_filling_factors", T::FillingFactors, "[]", 0, 0.6, true, "", "",
     "settled states on the way (below the target), written as compressed_phi<phi>.state"},

    {"stretch", "boundary_speed", T::Number, "none: boundary_speed_factor (paper-2019: 0.1)", 0, 100, true, "m/s", "",
     "v_b: speed of each x face (L_x = L0 + 2 v_b t); given, it replaces boundary_speed_factor"},
    {"stretch", "boundary_speed_factor", T::Number, "0.1 (paper-2019: none)", 0, 1, true, "", "",
     "v_b as a fraction of c_s,eff(phi_init)"},
    {"stretch", "max_speed_over_v_break", T::Number, "0.1 (paper-2019: 0)", 0, 10, false, "v_break", "",
     "a v_b from boundary_speed_factor is at most this fraction of the breaking speed v_break = sqrt(2 E_break/m0) "
     "(0: none)"},
    {"stretch", "average_steps", T::Integer, "none: average_strain (paper-2019: 10000)", 1, 1099511627776.0, false, "steps",
     "", "window of the stress average in steps; given, it replaces average_strain"},
    {"stretch", "average_strain", T::Number, "0.001 (paper-2019: 0, average_steps)", 0, 0.5, false, "", "",
     "window of the stress average in strain (the tensile strength is the largest window mean)"},
    {"stretch", "stop_phi_fraction", T::Number, "0.4", 0, 1, true, "", "",
     "stop once phi <= this phi_init (a stress still at its maximum there is flagged: summary.json stretch.maximum_at_stop)"},
    {"stretch", "stop_stress_fraction", T::Number, "0.05", 0, 1, false, "", "",
     "... or once stop_windows_below windows in a row after the maximum fall below this P_max (0: never)"},
    {"stretch", "stop_windows_below", T::Integer, "100 (paper-2019: 3)", 1, 1073741824.0, false, "windows", "", "see stop_stress_fraction"},
    {"stretch", "stop_stress_floor_Fc", T::Number, "0.05", 0, 1e6, false, "F_c/(L_y L_z)", "",
     "the stop by stop_stress_fraction waits for a maximum above this many pull-off forces F_c = 3 pi gamma R over the "
     "box's y-z section: before a strand carries a load the stress is noise (0: from the first window)"},
    {"stretch", "extend_phi_fraction", T::Number, "0.1 (paper-2019, or stop_phi_fraction given: 0)", 0, 1, false, "", "",
     "a stretch whose maximum lies among its last stop_windows_below windows at stop_phi_fraction phi_init, or lies under "
     "stop_stress_floor_Fc, goes on until it lies that many windows back, or to phi = this phi_init (0: never; else below "
     "stop_phi_fraction)"},
    {"stretch", "max_steps", T::Integer, "2^40", 1, kMaxSteps, false, "steps", "", "stop after this many steps"},
    {"stretch", "snapshot_phi", T::FillingFactors, "[]", 0, 1, true, "", "",
     "write snapshot_phi<phi>.xyz when phi first falls to each value"},
    {"stretch", "dt_tc", T::Number, "0.4 (paper-2019: 0, [integrator] dt_tc)", 0, 0.5, false, "t_c", "",
     "the stretch's own time step (0: [integrator] dt_tc); refused at or above the aggregate's stability bound "
     "2/omega_max"},

    {"dynamics", "steps", T::Integer, "0", 0, kMaxSteps, false, "steps", "", "number of steps"},
    {"dynamics", "boundary_speed", T::Vec3, "[0, 0, 0]", -1e3, 1e3, false, "m/s", "",
     "speed of each face per axis (L_a grows at 2 v_a)"},

    {"output", "thermo_every", T::Integer, "100", 1, kMaxSteps, false, "steps", "", "a thermo.tsv row every so many steps"},
    {"output", "checkpoint_every_steps", T::Integer, "0 (never)", 0, kMaxSteps, false, "steps", "",
     "write a checkpoint every so many steps"},
    {"output", "checkpoint_every_minutes", T::Number, "30", 0, 1e6, false, "min", "",
     "... and every so many minutes of wall time (0: never)"},
    {"output", "checkpoints_kept", T::Integer, "2", 1, 100, false, "", "", "the newest checkpoints kept"},
    {"output", "trajectory_every_steps", T::Integer, "0 (never)", 0, kMaxSteps, false, "steps", "",
     "a frame of trajectory.gsd (GSD: OVITO, HOOMD, Python's gsd) every so many steps"},
    {"output", "trajectory_every_phi", T::Number, "0 (never)", 0, 1, false, "", "",
     "... and whenever phi has changed by this fraction since the last frame (0.02: every 2%)"},
    {"output", "trajectory_contacts", T::Bool, "true", 0, 0, false, "", "",
     "each frame also holds the contact network: pairs, overlaps, normal forces, tangential displacements, "
     "which contacts slip"},
}});

const std::vector<std::string> kSections = {"", "material", "mix", "particles", "generate", "integrator",
                                            "compress", "stretch",   "dynamics", "output"};

const char* type_name(T t) {
  switch (t) {
    case T::Number: return "number";
    case T::Integer: return "integer";
    case T::String: return "string";
    case T::Bool: return "true or false";
    case T::FillingFactors: return "array of numbers";
    case T::Vec3: return "array of 3 numbers";
    case T::RadiusTable: return "array of [radius, weight] pairs";
  }
  return "";
}

std::string number_text(double v) {
  if (v >= kHuge) return "inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string allowed_text(const ConfigKey& k) {
  switch (k.type) {
    case T::String: {
      if (*k.choices == '\0') return "any";
      std::string out, c = k.choices;
      for (char ch : c) out += ch == '|' ? std::string(", ") : std::string(1, ch);
      return out;
    }
    case T::Integer: return number_text(k.lo) + " ... " + number_text(k.hi);
    case T::Bool: return "true, false";
    default:
      return std::string(k.lo_open ? "(" : "[") + number_text(k.lo) + ", " + number_text(k.hi) + "]";
  }
}

}  // namespace

const std::vector<ConfigKey>& config_schema() { return kSchema; }
const std::vector<std::string>& config_sections() { return kSections; }

const ConfigKey& config_key(const std::string& section, const std::string& key) {
  for (const ConfigKey& k : kSchema)
    if (section == k.section && key == k.key) return k;
  throw std::logic_error("config schema has no key [" + section + "] " + key);
}

std::vector<std::string> config_keys_of(const std::string& section) {
  std::vector<std::string> out;
  for (const ConfigKey& k : kSchema)
    if (section == k.section) out.push_back(k.key);
  return out;
}

std::string config_reference_markdown() {
  std::string md =
      "# Configuration reference\n\n"
      "Every key of a `dustagg run` configuration (TOML), generated by `dustagg config reference` from the "
      "table the validator reads its ranges from. SI units unless the unit column says otherwise. A run writes "
      "its resolved configuration, with every default filled in, to `config.toml` in its output folder; "
      "`dustagg config resolve FILE` prints it without running. Stages run in the order generate -> compress "
      "-> stretch -> dynamics; give exactly one of [particles] and [generate], and at least one stage.\n";
  for (const std::string& s : kSections) {
    md += s.empty() ? std::string("\n## Top level\n\n") : "\n## [" + s + "]\n\n";
    md += "| key | type | default | allowed | unit | meaning |\n|---|---|---|---|---|---|\n";
    for (const ConfigKey& k : kSchema) {
      if (s != k.section) continue;
      md += std::string("| `") + k.key + "` | " + type_name(k.type) + " | " + k.default_text + " | " + allowed_text(k) +
            " | " + k.unit + " | " + k.doc + " |\n";
    }
  }
  return md;
}

}  // namespace dustagg
