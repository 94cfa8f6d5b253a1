#include "dustagg/run/config_file.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "dustagg/io/error.hpp"
#include "dustagg/protocol/presets.hpp"
#include "dustagg/run/config_schema.hpp"

namespace dustagg {

namespace {

// Reads the keys of one table, with each key's range from the schema (run/config_schema.hpp),
// and rejects keys the schema does not list for the section.
class TableReader {
 public:
  TableReader(const toml::table* t, std::string name, std::string src)
      : t_(t), name_(std::move(name)), src_(std::move(src)) {}

  bool present() const { return t_ != nullptr; }
  bool has(const std::string& key) const { return t_ && t_->contains(key); }

  double number(const std::string& key, double fallback) {
    const ConfigKey& spec = config_key(name_, key);
    if (!has(key)) return fallback;
    const toml::node& n = *t_->get(key);
    double v;
    if (auto d = n.value_exact<double>()) v = *d;
    else if (auto i = n.value_exact<int64_t>()) v = static_cast<double>(*i);
    else throw error(n, key, "must be a number (" + unit_of(spec) + ")");
    check_range(n, key, v, spec);
    return v;
  }

  std::uint64_t integer(const std::string& key, std::uint64_t fallback) {
    const ConfigKey& spec = config_key(name_, key);
    if (!has(key)) return fallback;
    const toml::node& n = *t_->get(key);
    auto i = n.value_exact<int64_t>();
    if (!i) throw error(n, key, "must be an integer");
    const auto lo = static_cast<std::uint64_t>(spec.lo);
    // TOML integers stop at 2^63 - 1, which is also the largest bound any key allows.
    const std::uint64_t hi = spec.hi >= 9.2e18 ? static_cast<std::uint64_t>(INT64_MAX) : static_cast<std::uint64_t>(spec.hi);
    if (*i < 0 || static_cast<std::uint64_t>(*i) < lo || static_cast<std::uint64_t>(*i) > hi)
      throw error(n, key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(*i));
    return static_cast<std::uint64_t>(*i);
  }

  std::string string(const std::string& key, const std::string& fallback) {
    const ConfigKey& spec = config_key(name_, key);
    if (!has(key)) return fallback;
    const toml::node& n = *t_->get(key);
    auto s = n.value_exact<std::string>();
    if (!s) throw error(n, key, "must be a string");
    const std::vector<std::string> choices = split_choices(spec.choices);
    if (!choices.empty() && std::find(choices.begin(), choices.end(), *s) == choices.end())
      throw error(n, key, "must be one of " + join(choices) + ", got \"" + *s + "\"");
    return *s;
  }

  bool boolean(const std::string& key, bool fallback) {
    config_key(name_, key);
    if (!has(key)) return fallback;
    const toml::node& n = *t_->get(key);
    auto b = n.value_exact<bool>();
    if (!b) throw error(n, key, "must be true or false");
    return *b;
  }

  // An array of filling factors, each within the key's range, e.g. [0.05, 0.1]; `hi` (if
  // given) tightens the upper bound (open).
  std::vector<double> filling_factors(const std::string& key, double hi = 0.0) {
    const ConfigKey& spec = config_key(name_, key);
    std::vector<double> out;
    if (!has(key)) return out;
    const double top = hi > 0 ? hi : spec.hi;
    const toml::node& n = *t_->get(key);
    const toml::array* a = n.as_array();
    if (!a) throw error(n, key, "must be an array of filling factors");
    for (const auto& e : *a) {
      auto v = e.value<double>();
      if (!v || !(*v > spec.lo && *v < top)) {
        std::ostringstream m;
        m << "must hold filling factors in (" << spec.lo << ", " << top << ")";
        throw error(n, key, m.str());
      }
      out.push_back(*v);
    }
    return out;
  }

  // An array of [radius, weight] pairs: radii in the key's range, weights >= 0, not all 0.
  std::vector<std::pair<double, double>> radius_table(const std::string& key) {
    const ConfigKey& spec = config_key(name_, key);
    std::vector<std::pair<double, double>> out;
    if (!has(key)) return out;
    const toml::node& n = *t_->get(key);
    const toml::array* a = n.as_array();
    const std::string form = "must be an array of [radius / r0, number weight] pairs, e.g. [[0.5, 1], [1.0, 3], [2.0, 1]]";
    if (!a || a->empty() || a->size() > 256) throw error(n, key, form + ", 1 to 256 of them");
    double total = 0.0;
    for (const auto& e : *a) {
      const toml::array* pair = e.as_array();
      if (!pair || pair->size() != 2) throw error(n, key, form);
      double v[2];
      for (int k = 0; k < 2; ++k) {
        const toml::node& x = *pair->get(static_cast<std::size_t>(k));
        if (auto d = x.value_exact<double>()) v[k] = *d;
        else if (auto i = x.value_exact<int64_t>()) v[k] = static_cast<double>(*i);
        else throw error(n, key, form);
      }
      if (!(v[0] > spec.lo && v[0] <= spec.hi) || !(v[1] >= 0.0) || !std::isfinite(v[1]))
        throw error(n, key, "holds radii in (0, 1000] r0 and weights >= 0");
      total += v[1];
      out.emplace_back(v[0], v[1]);
    }
    if (!(total > 0.0)) throw error(n, key, "needs a weight above 0");
    return out;
  }

  Vec3 vec3(const std::string& key, const Vec3& fallback) {
    const ConfigKey& spec = config_key(name_, key);
    if (!has(key)) return fallback;
    const toml::node& n = *t_->get(key);
    const toml::array* a = n.as_array();
    if (!a || a->size() != 3) throw error(n, key, "must be an array of 3 numbers (" + unit_of(spec) + ")");
    Vec3 v;
    for (int k = 0; k < 3; ++k) {
      const toml::node& e = *a->get(k);
      if (auto d = e.value_exact<double>()) v[k] = *d;
      else if (auto i = e.value_exact<int64_t>()) v[k] = static_cast<double>(*i);
      else throw error(n, key, "must be an array of 3 numbers (" + unit_of(spec) + ")");
      check_range(n, key, v[k], spec);
    }
    return v;
  }

  // Any key the schema does not list for this section is unknown.
  void reject_unknown() const {
    if (!t_) return;
    const std::vector<std::string> allowed = config_keys_of(name_);
    for (const auto& [k, node] : *t_) {
      const std::string key(k.str());
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string msg = "unknown key '" + key + "' in [" + name_ + "]";
      const std::string near = closest_match(key, allowed);
      if (!near.empty()) msg += " (did you mean '" + near + "'?)";
      msg += "; allowed: " + join(allowed) + " (docs/config.md)";
      throw InputError(where(node) + msg);
    }
  }

  InputError error(const toml::node& n, const std::string& key, const std::string& what) const {
    return InputError(where(n) + (name_.empty() ? "" : "[" + name_ + "] ") + key + " " + what);
  }
  // The error for `key`, located at its line when it is present.
  InputError error_at(const std::string& key, const std::string& what) const {
    if (has(key)) return error(*t_->get(key), key, what);
    return InputError(src_ + ": [" + name_ + "] " + key + " " + what);
  }

 private:
  static std::string unit_of(const ConfigKey& k) { return *k.unit ? k.unit : "dimensionless"; }
  static std::vector<std::string> split_choices(const char* c) {
    std::vector<std::string> out;
    std::string cur;
    for (const char* p = c; *p; ++p) {
      if (*p == '|') { out.push_back(cur); cur.clear(); }
      else cur += *p;
    }
    if (!cur.empty()) out.push_back(cur);
    return out;
  }
  std::string where(const toml::node& n) const {
    return src_ + ":" + std::to_string(n.source().begin.line) + ": ";
  }
  void check_range(const toml::node& n, const std::string& key, double v, const ConfigKey& spec) const {
    const bool ok = std::isfinite(v) && (spec.lo_open ? v > spec.lo : v >= spec.lo) && v <= spec.hi;
    if (!ok) {
      std::ostringstream m;
      m << "must be in " << (spec.lo_open ? "(" : "[") << spec.lo << ", " << spec.hi << "] " << spec.unit << ", got " << v;
      throw error(n, key, m.str());
    }
  }

  const toml::table* t_;
  std::string name_, src_;
};

}  // namespace

RunConfig parse_run_config(const std::string& text, const std::string& src, const std::string& base_dir) {
  toml::table root;
  try {
    root = toml::parse(text, src);
  } catch (const toml::parse_error& e) {
    throw InputError(src + ":" + std::to_string(e.source().begin.line) + ": TOML syntax error: " +
                     std::string(e.description()));
  }
  const std::vector<std::string>& tables = config_sections();
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    if (key.empty()) continue;
    if (std::find(tables.begin(), tables.end(), key) != tables.end() && node.is_table()) continue;
    if (key == "protocol" && !node.is_table()) continue;
    std::string msg = src + ":" + std::to_string(node.source().begin.line) + ": unknown section '" + key + "'";
    const std::string near = closest_match(key, tables);
    if (!near.empty()) msg += " (did you mean [" + near + "]?)";
    throw InputError(msg + "; allowed sections: " + join(tables));
  }
  RunConfig c;
  c.source = src;
  TableReader top(&root, "", src);
  c.protocol = top.string("protocol", "converged");
  const ProtocolPreset protocol = protocol_preset(c.protocol);

  auto read_material = [&](TableReader& t, const std::string& preset) {
    physics::MaterialInputs m = *physics::material_preset(preset);
    m.radius_m = t.number("radius", m.radius_m);
    m.density_kg_m3 = t.number("density", m.density_kg_m3);
    m.surface_energy_J_m2 = t.number("surface_energy", m.surface_energy_J_m2);
    m.poisson_ratio = t.number("poisson_ratio", m.poisson_ratio);
    m.youngs_modulus_Pa = t.number("youngs_modulus", m.youngs_modulus_Pa);
    m.rolling_critical_m = t.number("rolling_critical", m.rolling_critical_m);
    return m;
  };
  TableReader mat(root["material"].as_table(), "material", src);
  c.material = read_material(mat, mat.string("preset", "ice"));
  const std::string tw = mat.string("twisting_modulus", "reduced");
  c.twisting = tw == "reduced" ? physics::TwistingModulus::Reduced : physics::TwistingModulus::Sliding;
  mat.reject_unknown();

  TableReader mix(root["mix"].as_table(), "mix", src);
  if (mix.present()) {
    if (!mix.has("preset")) throw InputError(src + ": [mix] preset (ice or silicate: the second material) is required");
    c.mix = read_material(mix, mix.string("preset", ""));
  }

  TableReader part(root["particles"].as_table(), "particles", src);
  TableReader gen(root["generate"].as_table(), "generate", src);
  if (part.present() == gen.present())
    throw InputError(src + ": give exactly one of [particles] (file = \"agg.xyz\") and [generate] (kind, n, seed)");
  if (part.present()) {
    auto resolve = [&](const std::string& f) {
      // Absolute, so that the run's resolved config names the same file from any directory.
      return std::filesystem::absolute(std::filesystem::path(base_dir) / f).lexically_normal().string();
    };
    const bool has_file = part.has("file"), has_state = part.has("state");
    if (has_file == has_state)
      throw InputError(src + ": [particles] needs exactly one of file = \"agg.xyz\" (extended XYZ) and state = \"run.state\"");
    if (has_file) c.particles_file = resolve(part.string("file", ""));
    else c.state_file = resolve(part.string("state", ""));
    c.input_checksum = part.string("checksum", "");
    if (!c.input_checksum.empty() && (c.input_checksum.rfind("fnv1a64:", 0) != 0 || c.input_checksum.size() != 24 ||
                                      c.input_checksum.find_first_not_of("0123456789abcdef", 8) != std::string::npos))
      throw part.error_at("checksum", "must be \"fnv1a64:\" and 16 lowercase hex digits, got \"" + c.input_checksum + "\"");
    if (part.has("order")) {
      if (has_state)
        throw InputError(src + ": [particles] order applies to file = \"...\" only: a saved state continues in its own numbering");
      c.spatial_order = part.string("order", "input") == "spatial";
    }
    part.reject_unknown();
    for (const char* key : {"number_fraction", "mass_fraction"})
      if (mix.has(key))
        throw mix.error_at(key, "applies to [generate] only: with [particles], the file's material column says which monomer is of which material");
  } else {
    GenerateConfig g;
    g.kind = gen.string("kind", "bcca");
    if (!gen.has("n")) throw InputError(src + ": [generate] n (number of monomers) is required");
    g.n = gen.integer("n", 0);
    if (g.kind == "bcca" && (g.n & (g.n - 1)) != 0)
      throw InputError(src + ": [generate] n must be a power of two for bcca, got " + std::to_string(g.n));
    g.seed = gen.integer("seed", 1);
    g.radii.kind = gen.string("radius_distribution", "monodisperse");
    g.radii.relative_sd = gen.number("radius_relative_sd", 0.0);
    g.radii.min_fraction = gen.number("radius_min_fraction", 0.2);
    g.radii.bins = static_cast<int>(gen.integer("radius_bins", 32));
    g.radii.table = gen.radius_table("radius_table");
    const bool table = g.radii.kind == "table";
    if (table != gen.has("radius_table"))
      throw InputError(src + ": [generate] radius_table goes with radius_distribution = \"table\", and \"table\" needs it");
    if (table)
      for (const char* key : {"radius_relative_sd", "radius_min_fraction", "radius_bins"})
        if (gen.has(key)) throw InputError(src + ": [generate] " + key + " does not apply to radius_distribution = \"table\"");
    const bool with_distribution = !g.radii.identical() && !table;
    if (with_distribution && !gen.has("radius_relative_sd"))
      throw InputError(src + ": [generate] radius_distribution = \"" + g.radii.kind +
                       "\" needs radius_relative_sd (its standard deviation over its mean, > 0)");
    for (const char* key : {"radius_relative_sd", "radius_min_fraction", "radius_bins"})
      if (!with_distribution && !table && gen.has(key))
        throw InputError(src + ": [generate] " + key + " needs radius_distribution = \"lognormal\" or \"normal\"");
    if (gen.has("radius_min_fraction") && g.radii.kind != "normal")
      throw InputError(src + ": [generate] radius_min_fraction is the truncation of radius_distribution = \"normal\"");
    if (c.mix) {
      if (mix.has("number_fraction") == mix.has("mass_fraction"))
        throw InputError(src + ": [mix] with [generate] needs exactly one of number_fraction and mass_fraction (the share of the second material)");
      if (mix.has("number_fraction")) {
        g.mix_number_fraction = mix.number("number_fraction", 0.0);
      } else {
        // The masses of monomers of each material's mean radius.
        g.mix_number_fraction = mix_number_fraction_of_mass(mix.number("mass_fraction", 0.0), physics::monomer_mass(c.material),
                                                            physics::monomer_mass(*c.mix));
      }
      g.mix_radius_m = c.mix->radius_m;
      if (table && g.radii.table.size() > 128)
        throw gen.error_at("radius_table", "holds at most 128 radii in a mix (each material takes them at its own radius; 256 species in all)");
      if (!g.radii.identical() && !table && g.radii.bins > 128)
        throw gen.error_at("radius_bins", "is at most 128 in a mix (each material's radii take their own bins; 256 species in all)");
    }
    gen.reject_unknown();
    c.generate = g;
  }
  mix.reject_unknown();

  TableReader integ(root["integrator"].as_table(), "integrator", src);
  // Above ~0.3 t_c the normal oscillation (period ~6.3 t_c) is no longer resolved.
  c.dt_tc = integ.number("dt_tc", c.dt_tc);
  c.damping_kn = integ.number("damping_kn", c.damping_kn);
  c.skin_r0 = integ.number("skin_r0", c.skin_r0);
  c.max_energy_drift = integ.number("max_energy_drift", c.max_energy_drift);
  integ.reject_unknown();

  TableReader comp(root["compress"].as_table(), "compress", src);
  if (comp.present()) {
    CompressConfig cc = protocol.compress;
    if (!comp.has("target_filling_factor")) throw InputError(src + ": [compress] target_filling_factor is required");
    cc.target_filling_factor = comp.number("target_filling_factor", 0.1);
    cc.speed_factor = comp.number("speed_factor", cc.speed_factor);
    cc.min_face_speed_m_s = comp.number("min_face_speed", cc.min_face_speed_m_s);
    cc.max_face_speed_m_s = comp.number("max_face_speed", cc.max_face_speed_m_s);
    if (cc.max_face_speed_m_s > 0 && cc.max_face_speed_m_s < cc.min_face_speed_m_s)
      throw comp.error(*root["compress"]["max_face_speed"].node(), "max_face_speed",
                       "must be at least min_face_speed (a cap below the floor), or 0 for no cap");
    cc.max_speed_over_v_break = comp.number("max_speed_over_v_break", cc.max_speed_over_v_break);
    cc.speed_phi_min = comp.number("speed_phi_min", cc.speed_phi_min);
    cc.speed_phi_max = comp.number("speed_phi_max", cc.speed_phi_max);
    if (cc.speed_phi_max > 0 && cc.speed_phi_max < cc.speed_phi_min)
      throw comp.error(*root["compress"]["speed_phi_max"].node(), "speed_phi_max",
                       "must be at least speed_phi_min (a cap below the floor), or 0 for no cap");
    cc.dt_tc = comp.number("dt_tc", cc.dt_tc);
    cc.initial_box_side_rg = comp.number("initial_box_side_rg", cc.initial_box_side_rg);
    cc.relax_steps = comp.integer("relax_steps", cc.relax_steps);
    cc.relax_damping_kn = comp.number("relax_damping_kn", cc.relax_damping_kn);
    cc.settle_steps = comp.integer("settle_steps", cc.settle_steps);
    cc.average_steps = comp.integer("average_steps", cc.average_steps);
    cc.max_steps = comp.integer("max_steps", cc.max_steps);
    // Settled states on the way, for sweeps that take several phi_init from one compression.
    cc.snapshot_filling_factors = comp.filling_factors("snapshot_filling_factors", cc.target_filling_factor);
    std::sort(cc.snapshot_filling_factors.begin(), cc.snapshot_filling_factors.end());
    cc.snapshot_filling_factors.erase(std::unique(cc.snapshot_filling_factors.begin(), cc.snapshot_filling_factors.end()),
                                      cc.snapshot_filling_factors.end());
    // The converged protocol's floor follows the lowest filling factor the compression lands on.
    if (protocol.floor_from_lowest_target && !comp.has("speed_phi_min")) {
      const double low = cc.snapshot_filling_factors.empty() ? cc.target_filling_factor : cc.snapshot_filling_factors.front();
      cc.speed_phi_min = compression_speed_floor(low, cc.speed_phi_max > 0 ? cc.speed_phi_max : 1.0);
    }
    comp.reject_unknown();
    c.compress = cc;
  }

  TableReader st(root["stretch"].as_table(), "stretch", src);
  if (st.present()) {
    StretchConfig sc = protocol.stretch;
    // A v_b or a window given in the config replaces the preset's other form of it.
    if (st.has("boundary_speed")) sc.boundary_speed_factor = sc.max_speed_over_v_break = 0.0;
    if (st.has("average_steps")) sc.average_strain = 0.0;
    sc.boundary_speed_m_s = st.number("boundary_speed", sc.boundary_speed_m_s);
    sc.boundary_speed_factor = st.number("boundary_speed_factor", sc.boundary_speed_factor);
    if (st.has("boundary_speed") && st.has("boundary_speed_factor"))
      throw st.error(*root["stretch"]["boundary_speed_factor"].node(), "boundary_speed_factor",
                     "and boundary_speed both set v_b: give one of them");
    sc.max_speed_over_v_break = st.number("max_speed_over_v_break", sc.max_speed_over_v_break);
    if (st.has("boundary_speed") && st.has("max_speed_over_v_break"))
      throw st.error(*root["stretch"]["max_speed_over_v_break"].node(), "max_speed_over_v_break",
                     "caps a v_b from boundary_speed_factor, but boundary_speed gives v_b in m/s: give one of them");
    sc.average_steps = st.integer("average_steps", sc.average_steps);
    sc.average_strain = st.number("average_strain", sc.average_strain);
    if (st.has("average_steps") && st.has("average_strain"))
      throw st.error(*root["stretch"]["average_strain"].node(), "average_strain",
                     "and average_steps both set the stress window: give one of them");
    sc.stop_phi_fraction = st.number("stop_phi_fraction", sc.stop_phi_fraction);
    sc.stop_stress_fraction = st.number("stop_stress_fraction", sc.stop_stress_fraction);
    sc.stop_windows_below = st.integer("stop_windows_below", sc.stop_windows_below);
    sc.stop_stress_floor_Fc = st.number("stop_stress_floor_Fc", sc.stop_stress_floor_Fc);
    // A stop_phi_fraction given is where the stretch stops, unless an extension is given too.
    if (st.has("stop_phi_fraction")) sc.extend_phi_fraction = 0.0;
    sc.extend_phi_fraction = st.number("extend_phi_fraction", sc.extend_phi_fraction);
    if (sc.extend_phi_fraction > 0 && sc.extend_phi_fraction >= sc.stop_phi_fraction) {
      std::ostringstream m;
      m << "= " << sc.extend_phi_fraction << " must lie below stop_phi_fraction = " << sc.stop_phi_fraction
        << " (how far a stress still rising there stretches on), or be 0";
      throw st.error(*root["stretch"]["extend_phi_fraction"].node(), "extend_phi_fraction", m.str());
    }
    sc.max_steps = st.integer("max_steps", sc.max_steps);
    // A window counts toward the strength once it holds half its steps (stretch.cpp): fewer
    // steps than that would end the stretch with no strength at all.
    if (sc.average_strain == 0 && 2 * sc.max_steps < sc.average_steps)
      throw st.error(*root["stretch"]["max_steps"].node(), "max_steps",
                     "= " + std::to_string(sc.max_steps) + " ends the stretch before half of its first window (average_steps = " +
                         std::to_string(sc.average_steps) + "): no window would count toward the strength");
    sc.snapshot_phi = st.filling_factors("snapshot_phi");
    // A slow stretch tolerates more than a collision. At phi_init = 0.1, 0.3 and 0.5, 0.4 t_c
    // gives the strength of 0.1-0.2 t_c to 0.5-1% (docs/physics.md, "Integration and the time step"). Above 0.5 no
    // aggregate checked is stable; below it, the run (run/pipeline.cpp) refuses a dt at or above the
    // aggregate's own bound 2/omega_max (0.47-0.59 t_c for those checked).
    sc.dt_tc = st.number("dt_tc", sc.dt_tc);
    st.reject_unknown();
    c.stretch = sc;
  }

  TableReader dyn(root["dynamics"].as_table(), "dynamics", src);
  if (dyn.present()) {
    DynamicsConfig d;
    d.steps = dyn.integer("steps", 0);
    d.boundary_speed_m_s = dyn.vec3("boundary_speed", {});
    dyn.reject_unknown();
    c.dynamics = d;
  }
  if (!c.compress && !c.stretch && !c.dynamics)
    throw InputError(src + ": nothing to run: give a [compress], [stretch] or [dynamics] section");

  TableReader outp(root["output"].as_table(), "output", src);
  c.thermo_every = outp.integer("thermo_every", c.thermo_every);
  c.checkpoint_every_steps = outp.integer("checkpoint_every_steps", c.checkpoint_every_steps);
  c.checkpoint_every_minutes = outp.number("checkpoint_every_minutes", c.checkpoint_every_minutes);
  c.checkpoints_kept = outp.integer("checkpoints_kept", c.checkpoints_kept);
  c.trajectory_every_steps = outp.integer("trajectory_every_steps", c.trajectory_every_steps);
  c.trajectory_every_phi = outp.number("trajectory_every_phi", c.trajectory_every_phi);
  c.trajectory_contacts = outp.boolean("trajectory_contacts", c.trajectory_contacts);
  outp.reject_unknown();
  return c;
}

RunConfig load_run_config(const std::string& path) {
  return parse_run_config(read_text_file(path, "config file"), path, std::filesystem::path(path).parent_path().string());
}

std::string to_toml(const RunConfig& c) {
  std::ostringstream o;
  o.precision(17);
  o << "# resolved configuration (SI units)\nprotocol = \"" << c.protocol << "\"\n\n[material]\n"
    << "preset = \"" << c.material.name << "\"\n"
    << "radius = " << c.material.radius_m << "\n"
    << "density = " << c.material.density_kg_m3 << "\n"
    << "surface_energy = " << c.material.surface_energy_J_m2 << "\n"
    << "poisson_ratio = " << c.material.poisson_ratio << "\n"
    << "youngs_modulus = " << c.material.youngs_modulus_Pa << "\n"
    << "rolling_critical = " << c.material.rolling_critical_m << "\n"
    << "twisting_modulus = \"" << (c.twisting == physics::TwistingModulus::Reduced ? "reduced" : "sliding") << "\"\n"
    << "\n";
  if (c.mix) {
    o << "[mix]\npreset = \"" << c.mix->name << "\"\nradius = " << c.mix->radius_m << "\ndensity = " << c.mix->density_kg_m3
      << "\nsurface_energy = " << c.mix->surface_energy_J_m2 << "\npoisson_ratio = " << c.mix->poisson_ratio
      << "\nyoungs_modulus = " << c.mix->youngs_modulus_Pa << "\nrolling_critical = " << c.mix->rolling_critical_m << "\n";
    if (c.generate) o << "number_fraction = " << c.generate->mix_number_fraction << "\n";
    o << "\n";
  }
  if (c.generate) {
    o << "[generate]\nkind = \"" << c.generate->kind << "\"\nn = " << c.generate->n << "\nseed = " << c.generate->seed << "\n";
    // Identical monomers write nothing more, so that their resolved configs (a run's
    // identity) stay what they were before size distributions existed.
    const RadiusDistribution& d = c.generate->radii;
    if (d.kind == "table") {
      o << "radius_distribution = \"table\"\nradius_table = [";
      for (std::size_t k = 0; k < d.table.size(); ++k) o << (k ? ", " : "") << "[" << d.table[k].first << ", " << d.table[k].second << "]";
      o << "]\n";
    } else if (!d.identical()) {
      o << "radius_distribution = \"" << d.kind << "\"\nradius_relative_sd = " << d.relative_sd << "\n";
      if (d.kind == "normal") o << "radius_min_fraction = " << d.min_fraction << "\n";
      o << "radius_bins = " << d.bins << "\n";
    }
    o << "\n";
  } else if (!c.state_file.empty())
    o << "[particles]\nstate = \"" << c.state_file << "\"\n"
      << (c.input_checksum.empty() ? "" : "checksum = \"" + c.input_checksum + "\"\n") << "\n";
  else
    o << "[particles]\nfile = \"" << c.particles_file << "\"\n"
      << (c.input_checksum.empty() ? "" : "checksum = \"" + c.input_checksum + "\"\n")
      << (c.spatial_order ? "order = \"spatial\"\n" : "") << "\n";
  o << "[integrator]\ndt_tc = " << c.dt_tc << "\ndamping_kn = " << c.damping_kn << "\nskin_r0 = " << c.skin_r0
    << "\nmax_energy_drift = " << c.max_energy_drift << "\n";
  if (c.compress)
    o << "\n[compress]\ntarget_filling_factor = " << c.compress->target_filling_factor
      << "\nspeed_factor = " << c.compress->speed_factor << "\ninitial_box_side_rg = " << c.compress->initial_box_side_rg
      << "\nrelax_steps = " << c.compress->relax_steps << "\nrelax_damping_kn = " << c.compress->relax_damping_kn
      << "\nsettle_steps = " << c.compress->settle_steps << "\naverage_steps = " << c.compress->average_steps
      << "\nmax_steps = " << c.compress->max_steps << "\n";
  // Written only when used, so that runs begun before the key existed still resume.
  if (c.compress && c.compress->min_face_speed_m_s > 0) o << "min_face_speed = " << c.compress->min_face_speed_m_s << "\n";
  if (c.compress && c.compress->max_face_speed_m_s > 0) o << "max_face_speed = " << c.compress->max_face_speed_m_s << "\n";
  if (c.compress && c.compress->max_speed_over_v_break > 0)
    o << "max_speed_over_v_break = " << c.compress->max_speed_over_v_break << "\n";
  if (c.compress && c.compress->speed_phi_min > 0) o << "speed_phi_min = " << c.compress->speed_phi_min << "\n";
  if (c.compress && c.compress->speed_phi_max > 0) o << "speed_phi_max = " << c.compress->speed_phi_max << "\n";
  if (c.compress && c.compress->dt_tc > 0) o << "dt_tc = " << c.compress->dt_tc << "\n";
  if (c.compress && !c.compress->snapshot_filling_factors.empty()) {
    o << "snapshot_filling_factors = [";
    for (std::size_t k = 0; k < c.compress->snapshot_filling_factors.size(); ++k)
      o << (k ? ", " : "") << c.compress->snapshot_filling_factors[k];
    o << "]\n";
  }
  if (c.stretch) {
    o << "\n[stretch]\n";
    if (c.stretch->boundary_speed_factor > 0) o << "boundary_speed_factor = " << c.stretch->boundary_speed_factor;
    else o << "boundary_speed = " << c.stretch->boundary_speed_m_s;
    // One of the two window keys (both are refused); average_steps as before when it is used.
    if (c.stretch->average_strain > 0) o << "\naverage_strain = " << c.stretch->average_strain;
    else o << "\naverage_steps = " << c.stretch->average_steps;
    o << "\nstop_phi_fraction = " << c.stretch->stop_phi_fraction << "\nstop_stress_fraction = " << c.stretch->stop_stress_fraction
      << "\nstop_windows_below = " << c.stretch->stop_windows_below << "\nstop_stress_floor_Fc = " << c.stretch->stop_stress_floor_Fc
      << "\nmax_steps = " << c.stretch->max_steps << "\nsnapshot_phi = [";
    for (std::size_t k = 0; k < c.stretch->snapshot_phi.size(); ++k) o << (k ? ", " : "") << c.stretch->snapshot_phi[k];
    o << "]\n";
    if (c.stretch->dt_tc > 0) o << "dt_tc = " << c.stretch->dt_tc << "\n";
    // Written only when it is in use, so that a run without it reads as it did before the key.
    if (c.stretch->extend_phi_fraction > 0) o << "extend_phi_fraction = " << c.stretch->extend_phi_fraction << "\n";
    if (c.stretch->boundary_speed_factor > 0 && c.stretch->max_speed_over_v_break > 0)
      o << "max_speed_over_v_break = " << c.stretch->max_speed_over_v_break << "\n";
  }
  if (c.dynamics)
    o << "\n[dynamics]\nsteps = " << c.dynamics->steps << "\nboundary_speed = [" << c.dynamics->boundary_speed_m_s.x
      << ", " << c.dynamics->boundary_speed_m_s.y << ", " << c.dynamics->boundary_speed_m_s.z << "]\n";
  o << "\n[output]\nthermo_every = " << c.thermo_every << "\ncheckpoint_every_steps = " << c.checkpoint_every_steps
    << "\ncheckpoint_every_minutes = " << c.checkpoint_every_minutes << "\ncheckpoints_kept = " << c.checkpoints_kept << "\n";
  // Written only when a trajectory is asked for, so that the identity of runs without one
  // stays what it was.
  if (c.trajectory_every_steps > 0 || c.trajectory_every_phi > 0)
    o << "trajectory_every_steps = " << c.trajectory_every_steps << "\ntrajectory_every_phi = " << c.trajectory_every_phi
      << "\ntrajectory_contacts = " << (c.trajectory_contacts ? "true" : "false") << "\n";
  return o.str();
}

}  // namespace dustagg
