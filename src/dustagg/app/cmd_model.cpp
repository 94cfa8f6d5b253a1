// `dustagg model strength|radius|phi|gamma`: the semi-analytic tensile-strength law of
// Tatsuuma et al. 2019 and its inversions (physics/strength_model.hpp).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dustagg/app/commands.hpp"
#include "dustagg/app/python_tool.hpp"
#include "dustagg/io/error.hpp"
#include "dustagg/measure/power_law_fit.hpp"
#include "dustagg/physics/strength_model.hpp"

namespace dustagg::app {

namespace {

using physics::StrengthLaw;

struct Range { double lo = 0, hi = 0; bool is_range() const { return hi != lo; } };

// "X" or "LO..HI"; both ends positive.
Range parse_range(const std::string& text, const std::string& option) {
  Range r;
  const std::size_t dots = text.find("..");
  try {
    std::size_t used = 0;
    if (dots == std::string::npos) {
      r.lo = r.hi = std::stod(text, &used);
      if (used != text.size()) throw std::invalid_argument("trailing");
    } else {
      const std::string a = text.substr(0, dots), b = text.substr(dots + 2);
      r.lo = std::stod(a, &used);
      if (used != a.size()) throw std::invalid_argument("trailing");
      r.hi = std::stod(b, &used);
      if (used != b.size()) throw std::invalid_argument("trailing");
    }
  } catch (const std::exception&) {
    throw InputError(option + " must be a number or a range LO..HI, got '" + text + "'");
  }
  if (!(r.lo > 0) || !(r.hi > 0) || !std::isfinite(r.lo) || !std::isfinite(r.hi))
    throw InputError(option + " must be positive, got '" + text + "'");
  if (r.hi < r.lo) throw InputError(option + " range must run from low to high, got '" + text + "'");
  return r;
}

struct ModelOptions {
  MaterialOptions material;
  double C = 0.12, beta = 1.8, P0 = 0;
  CLI::Option *o_C = nullptr, *o_P0 = nullptr;
  std::string fit_table;
  std::string law_name = "paper";  // --law: paper | dustagg
  CLI::Option* o_law = nullptr;
  double C_sigma = 0.0;            // with --law dustagg: the calibration's standard error of C
  std::string phi, strength;
  int points = 50;
  std::string output, plot;
  bool json = false;
  std::vector<std::string> warnings;
  std::string law_source = "paper fit (Tatsuuma et al. 2019): C = 0.12, beta = 1.8";

  void warn(const std::string& w) {
    warnings.push_back(w);
    std::cerr << "dustagg: warning: " << w << "\n";
  }
  void check_phi(double phi, const char* what) {
    if (phi > 0.74) throw InputError(std::string(what) + " = " + std::to_string(phi) + " exceeds the densest packing of spheres (0.74)");
    if (phi < physics::kModelPhiMin || phi > physics::kModelPhiMax) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "%s = %.4g lies outside %.2g-%.2g, the range the law was fitted to: the value is an extrapolation",
                    what, phi, physics::kModelPhiMin, physics::kModelPhiMax);
      warn(buf);
    }
  }
};

// Reads a sweep's table.csv (columns phi_init, P_max_mean_Pa, optional P_max_std_Pa, r0_m,
// gamma_J_m2) and fits P_max = P0 phi^beta.
StrengthLaw law_from_fit(ModelOptions& o, double gamma, double r0) {
  std::ifstream f(o.fit_table);
  if (!f) throw InputError(o.fit_table + ": cannot open fit table");
  std::string line;
  if (!std::getline(f, line)) throw InputError(o.fit_table + ":1: empty table");
  std::vector<std::string> cols;
  {
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
  }
  auto col = [&](const std::string& name) -> int {
    for (std::size_t k = 0; k < cols.size(); ++k) if (cols[k] == name) return static_cast<int>(k);
    return -1;
  };
  const int c_phi = col("phi_init"), c_mean = col("P_max_mean_Pa"), c_std = col("P_max_std_Pa");
  const int c_r0 = col("r0_m"), c_gamma = col("gamma_J_m2");
  if (c_phi < 0 || c_mean < 0) throw InputError(o.fit_table + ":1: needs columns phi_init and P_max_mean_Pa");
  std::vector<double> x, y, s;
  double table_r0 = -1, table_gamma = -1;
  int lineno = 1;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (cells.size() != cols.size()) throw InputError(o.fit_table + ":" + std::to_string(lineno) + ": expected " + std::to_string(cols.size()) + " cells");
    auto num = [&](int c) {
      try { return std::stod(cells[c]); } catch (...) {
        throw InputError(o.fit_table + ":" + std::to_string(lineno) + ": '" + cells[c] + "' is not a number");
      }
    };
    x.push_back(num(c_phi));
    y.push_back(num(c_mean));
    if (c_std >= 0) s.push_back(num(c_std));
    for (auto [c, store] : {std::pair{c_r0, &table_r0}, std::pair{c_gamma, &table_gamma}}) {
      if (c < 0) continue;
      const double v = num(c);
      if (*store >= 0 && std::abs(v - *store) > 1e-9 * v)
        throw InputError(o.fit_table + ":" + std::to_string(lineno) + ": the table mixes values of " + cols[c] + "; fit one r0 and gamma at a time");
      *store = v;
    }
  }
  const PowerLawFit fit = fit_power_law(x, y, s);
  const double fr0 = table_r0 > 0 ? table_r0 : r0, fgamma = table_gamma > 0 ? table_gamma : gamma;
  StrengthLaw law{physics::prefactor_from_P0(fit.A, fgamma, fr0), fit.b};
  char buf[256];
  std::snprintf(buf, sizeof buf, "fit of %d points in %s: P0 = %.4g Pa, C = %.4g +- %.2g, beta = %.4g +- %.2g",
                fit.points, o.fit_table.c_str(), fit.A, law.C, law.C * fit.sigma_logA, fit.b, fit.sigma_b);
  o.law_source = buf;
  return law;
}

// --law dustagg: C from dustagg's calibration at the material's delta_c/r0, beta = 1.8.
StrengthLaw dustagg_law(ModelOptions& o, const physics::MaterialInputs& m, bool quiet = false) {
  const physics::CalibratedPrefactor& cal = physics::dustagg_calibration();
  const double x = physics::breaking_range_over_radius(m);
  StrengthLaw law{cal.C(x), 1.8};
  o.C_sigma = cal.sigma_C(x);
  char buf[300];
  std::snprintf(buf, sizeof buf, "dustagg's static runs (studies/universality): C = %.4f +- %.4f at delta_c/r0 = %.3g, beta = 1.8",
                law.C, o.C_sigma, x);
  o.law_source = buf;
  // (the range as trend.json rounds it, to 4 figures)
  // Fitted to the presets' materials at several radii: xi_crit, E or nu of their own move C
  // beyond it (xi_crit alone by up to 20%, studies/universality).
  const physics::MaterialInputs preset = *physics::material_preset(m.name);
  if (!quiet && (m.rolling_critical_m != preset.rolling_critical_m || m.youngs_modulus_Pa != preset.youngs_modulus_Pa ||
                 m.poisson_ratio != preset.poisson_ratio))
    o.warn("dustagg's calibration of C was fitted to the presets' xi_crit, E and nu (at several radii): with others of "
           "their own C may differ by up to 20% (studies/universality)");
  if (!quiet && (x < cal.x_lo * (1 - 1e-3) || x > cal.x_hi * (1 + 1e-3))) {
    std::snprintf(buf, sizeof buf, "delta_c/r0 = %.3g lies outside %.3g-%.3g, the range dustagg's calibration of C was fitted over: "
                  "C is an extrapolation", x, cal.x_lo, cal.x_hi);
    o.warn(buf);
  }
  return law;
}

// quiet: an inversion's starting law, whose material is not the answer's (no range warning).
StrengthLaw resolve_law(ModelOptions& o, const physics::MaterialInputs& m, bool quiet = false) {
  const double gamma = m.surface_energy_J_m2, r0 = m.radius_m;
  if (o.law_name == "dustagg") {
    if ((o.o_C && o.o_C->count()) || (o.o_P0 && o.o_P0->count()) || !o.fit_table.empty() || o.beta != 1.8)
      throw InputError("--law dustagg takes C and beta from dustagg's calibration: leave out --C, --p0, --beta and --fit");
    return dustagg_law(o, m, quiet);
  }
  if (!o.fit_table.empty()) return law_from_fit(o, gamma, r0);
  StrengthLaw law{o.C, o.beta};
  if (o.o_P0 && o.o_P0->count()) {
    // P0 is quoted, as in the paper, for ice at gamma = 0.1 J/m^2 and r0 = 0.1 um.
    law.C = physics::prefactor_from_P0(o.P0, 0.1, 1e-7);
    o.law_source = "P0 = " + std::to_string(o.P0) + " Pa at gamma = 0.1 J/m^2, r0 = 0.1 um (C = " + std::to_string(law.C) + ")";
  } else if ((o.o_C && o.o_C->count()) || o.beta != 1.8) {
    o.law_source = "user: C = " + std::to_string(law.C) + ", beta = " + std::to_string(law.beta);
  }
  if (!(law.C > 0) || !(law.beta > 0)) throw InputError("--C and --beta must be positive");
  return law;
}

// An inversion for an input that C itself depends on (r0 or gamma, through delta_c/r0, with
// --law dustagg): the fixed point of x -> solve(law(x)), which C's logarithmic dependence
// reaches in a few steps. set_input puts x into the material.
template <class Solve, class Set>
double invert(ModelOptions& o, physics::MaterialInputs m, StrengthLaw& law, Solve solve, Set set_input) {
  double x = solve(law);
  if (o.law_name != "dustagg") return x;
  for (int k = 0; k < 200; ++k) {
    set_input(m, x);
    law = dustagg_law(o, m, true);
    const double next = solve(law);
    const bool done = std::abs(next - x) <= 1e-14 * std::abs(x);
    x = next;
    if (done) break;
  }
  set_input(m, x);
  law = dustagg_law(o, m);  // its source line and the range warning, at the answer
  return x;
}

void add_law_options(CLI::App* cmd, ModelOptions& o) {
  o.material.add_to(*cmd);
  o.o_C = cmd->add_option("--C", o.C, "prefactor C of P = C F_c/r0^2 phi^beta")->capture_default_str();
  cmd->add_option("--beta", o.beta, "exponent beta")->capture_default_str();
  o.o_P0 = cmd->add_option("--p0", o.P0, "prefactor P0 [Pa] quoted for ice at 0.1 um (paper's rounded form: 6e5)")->excludes(o.o_C);
  cmd->add_option("--fit", o.fit_table, "take C and beta from a sweep's table.csv");
  o.o_law = cmd->add_option("--law", o.law_name,
                            "paper: C = 0.12, beta = 1.8 (Tatsuuma et al. 2019); dustagg: C from dustagg's static runs at the "
                            "material's delta_c/r0 (0.113-0.131 over ice at 0.1-0.9 um and silicate), with its error")
                ->check(CLI::IsMember({"paper", "dustagg"}))
                ->capture_default_str();
  cmd->add_flag("--json", o.json, "print one JSON object (SI)");
}

void emit(const ModelOptions& o, nlohmann::ordered_json j, const std::string& text) {
  if (o.json) {
    j["law"] = o.law_source;
    j["warnings"] = o.warnings;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << text << "  [" << o.law_source << "]\n";
  }
}

void write_phi_table(ModelOptions& o, const StrengthLaw& law, const physics::MaterialInputs& m, const Range& phi) {
  std::ostringstream csv;
  csv << "phi,tensile_strength_Pa,compressive_strength_Pa\n";
  char buf[160];
  for (int k = 0; k < o.points; ++k) {
    const double f = o.points > 1 ? static_cast<double>(k) / (o.points - 1) : 0.0;
    const double p = phi.lo * std::pow(phi.hi / phi.lo, f);  // log-spaced
    const double comp = p < 0.33 ? physics::compressive_strength(m.surface_energy_J_m2, m.radius_m, m.rolling_critical_m, p) : NAN;
    std::snprintf(buf, sizeof buf, "%.6g,%.6g,%.6g\n", p, physics::tensile_strength(law, m.surface_energy_J_m2, m.radius_m, p), comp);
    csv << buf;
  }
  const std::string table = o.output.empty() && !o.plot.empty() ? o.plot + ".csv" : o.output;
  if (table.empty()) std::cout << csv.str();
  else {
    write_file_atomically(table, csv.str());
    std::cerr << "wrote " << table << "\n";
  }
  if (!o.plot.empty()) {
    char title[160];
    std::snprintf(title, sizeof title, "%s, r0 = %.3g um, gamma = %.3g J/m^2, C = %.3g, beta = %.3g", m.name.c_str(),
                  m.radius_m * 1e6, m.surface_energy_J_m2, law.C, law.beta);
    if (run_python_module("dustagg.model_plot", {table, o.plot, title}) != 0) throw std::runtime_error("plotting " + o.plot + " failed");
    std::cerr << "wrote " << o.plot << "\n";
  }
}

void run_strength(ModelOptions& o) {
  const physics::MaterialInputs m = o.material.resolve();
  const Range phi = parse_range(o.phi, "--phi");
  const StrengthLaw law = resolve_law(o, m);
  o.check_phi(phi.lo, "phi");
  if (phi.is_range()) {
    o.check_phi(phi.hi, "phi");
    write_phi_table(o, law, m, phi);
    return;
  }
  const double P = physics::tensile_strength(law, m.surface_energy_J_m2, m.radius_m, phi.lo);
  const double P0 = physics::tensile_strength(law, m.surface_energy_J_m2, m.radius_m, 1.0);
  nlohmann::ordered_json j{{"tensile_strength_Pa", P}, {"P0_Pa", P0}, {"C", law.C}, {"beta", law.beta},
                           {"r0_m", m.radius_m}, {"gamma_J_m2", m.surface_energy_J_m2}, {"phi", phi.lo},
                           {"F_c_N", physics::pull_off_force(m.surface_energy_J_m2, m.radius_m)}};
  if (o.law_name == "dustagg") {
    j["C_sigma"] = o.C_sigma;
    j["tensile_strength_sigma_Pa"] = P * o.C_sigma / law.C;
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "tensile strength %.4g Pa = P0 phi^beta with P0 = %.4g Pa  (r0 = %.4g m, gamma = %.4g J/m^2, phi = %.4g, F_c = %.4g N)",
                P, P0, m.radius_m, m.surface_energy_J_m2, phi.lo, physics::pull_off_force(m.surface_energy_J_m2, m.radius_m));
  emit(o, j, buf);
}

void run_radius(ModelOptions& o) {
  const physics::MaterialInputs m = o.material.resolve();
  const Range P = parse_range(o.strength, "--strength");
  const double phi = parse_range(o.phi, "--phi").lo;
  o.check_phi(phi, "phi");
  const StrengthLaw law = resolve_law(o, m, true);
  // The radius falls as the strength rises: the low strength gives the large radius.
  StrengthLaw law_hi = law, law_lo = law;
  auto set_radius = [](physics::MaterialInputs& mm, double r) { mm.radius_m = r; };
  const double r_hi = invert(o, m, law_hi, [&](const StrengthLaw& l) { return physics::radius_for_strength(l, m.surface_energy_J_m2, phi, P.lo); }, set_radius);
  const double C_sigma_hi = o.C_sigma;
  const double r_lo = invert(o, m, law_lo, [&](const StrengthLaw& l) { return physics::radius_for_strength(l, m.surface_energy_J_m2, phi, P.hi); }, set_radius);
  nlohmann::ordered_json j{{"radius_m", P.is_range() ? nlohmann::ordered_json{r_lo, r_hi} : nlohmann::ordered_json(r_lo)},
                           {"strength_Pa", P.is_range() ? nlohmann::ordered_json{P.lo, P.hi} : nlohmann::ordered_json(P.lo)},
                           {"gamma_J_m2", m.surface_energy_J_m2}, {"phi", phi}, {"C", law_lo.C}, {"beta", law_lo.beta}};
  char buf[400];
  if (P.is_range())
    std::snprintf(buf, sizeof buf, "monomer radius %.3g - %.3g um for %.4g - %.4g Pa  (gamma = %.4g J/m^2, phi = %.4g)",
                  r_lo * 1e6, r_hi * 1e6, P.lo, P.hi, m.surface_energy_J_m2, phi);
  else
    std::snprintf(buf, sizeof buf, "monomer radius %.4g um for %.4g Pa  (gamma = %.4g J/m^2, phi = %.4g)", r_lo * 1e6, P.lo,
                  m.surface_energy_J_m2, phi);
  std::string text = buf;
  if (o.law_name == "dustagg") {
    // r ~ C: the calibration's error moves each end by sigma_C/C.
    j["C"] = P.is_range() ? nlohmann::ordered_json{law_lo.C, law_hi.C} : nlohmann::ordered_json(law_lo.C);
    j["C_sigma"] = P.is_range() ? nlohmann::ordered_json{o.C_sigma, C_sigma_hi} : nlohmann::ordered_json(o.C_sigma);
    j["radius_sigma_m"] = P.is_range() ? nlohmann::ordered_json{r_lo * o.C_sigma / law_lo.C, r_hi * C_sigma_hi / law_hi.C}
                                       : nlohmann::ordered_json(r_lo * o.C_sigma / law_lo.C);
    std::snprintf(buf, sizeof buf, "; +- %.2g%% from C", 100.0 * o.C_sigma / law_lo.C);
    text += buf;
  }
  emit(o, j, text);
}

void run_phi(ModelOptions& o) {
  const physics::MaterialInputs m = o.material.resolve();
  const double P = parse_range(o.strength, "--strength").lo;
  const StrengthLaw law = resolve_law(o, m);
  const double phi = physics::filling_factor_for_strength(law, m.surface_energy_J_m2, m.radius_m, P);
  o.check_phi(phi, "the filling factor found");
  nlohmann::ordered_json j{{"phi", phi}, {"strength_Pa", P}, {"r0_m", m.radius_m}, {"gamma_J_m2", m.surface_energy_J_m2},
                           {"C", law.C}, {"beta", law.beta}};
  char buf[256];
  std::snprintf(buf, sizeof buf, "filling factor %.4g for %.4g Pa  (r0 = %.4g m, gamma = %.4g J/m^2)", phi, P, m.radius_m, m.surface_energy_J_m2);
  emit(o, j, buf);
}

void run_gamma(ModelOptions& o) {
  const physics::MaterialInputs m = o.material.resolve();
  const double P = parse_range(o.strength, "--strength").lo;
  const double phi = parse_range(o.phi, "--phi").lo;
  o.check_phi(phi, "phi");
  const StrengthLaw law = resolve_law(o, m, true);
  StrengthLaw solved = law;
  const double gamma = invert(o, m, solved, [&](const StrengthLaw& l) { return physics::surface_energy_for_strength(l, m.radius_m, phi, P); },
                              [](physics::MaterialInputs& mm, double g) { mm.surface_energy_J_m2 = g; });
  nlohmann::ordered_json j{{"gamma_J_m2", gamma}, {"strength_Pa", P}, {"r0_m", m.radius_m}, {"phi", phi}, {"C", solved.C}, {"beta", solved.beta}};
  if (o.law_name == "dustagg") j["C_sigma"] = o.C_sigma;
  char buf[256];
  std::snprintf(buf, sizeof buf, "surface energy %.4g J/m^2 for %.4g Pa  (r0 = %.4g m, phi = %.4g)", gamma, P, m.radius_m, phi);
  emit(o, j, buf);
}

}  // namespace

void register_model(CLI::App& app) {
  CLI::App* model = app.add_subcommand("model", "the semi-analytic strength law P = C F_c/r0^2 phi^beta and its inversions");
  model->require_subcommand(1);

  auto s = std::make_shared<ModelOptions>();
  CLI::App* strength = model->add_subcommand("strength", "tensile strength for a material, radius and filling factor (or range)");
  add_law_options(strength, *s);
  strength->add_option("--phi", s->phi, "filling factor, or a range LO..HI for a table")->required();
  strength->add_option("--points", s->points, "rows of the table over a phi range")->check(CLI::Range(2, 100000))->capture_default_str();
  strength->add_option("--output", s->output, "write the table to this CSV file");
  strength->add_option("--plot", s->plot, "plot the table, with Kataoka et al. 2013's compressive strength, to this PNG");
  strength->callback([s] { run_strength(*s); });

  auto r = std::make_shared<ModelOptions>();
  CLI::App* radius = model->add_subcommand("radius", "monomer radius that gives a tensile strength (or range LO..HI)");
  add_law_options(radius, *r);
  radius->add_option("--strength", r->strength, "tensile strength [Pa], or a range LO..HI")->required();
  radius->add_option("--phi", r->phi, "filling factor")->required();
  radius->callback([r] { run_radius(*r); });

  auto p = std::make_shared<ModelOptions>();
  CLI::App* phi = model->add_subcommand("phi", "filling factor that gives a tensile strength");
  add_law_options(phi, *p);
  phi->add_option("--strength", p->strength, "tensile strength [Pa]")->required();
  phi->callback([p] { run_phi(*p); });

  auto g = std::make_shared<ModelOptions>();
  CLI::App* gamma = model->add_subcommand("gamma", "surface energy that gives a tensile strength");
  add_law_options(gamma, *g);
  gamma->add_option("--strength", g->strength, "tensile strength [Pa]")->required();
  gamma->add_option("--phi", g->phi, "filling factor")->required();
  gamma->callback([g] { run_gamma(*g); });
}

}  // namespace dustagg::app
