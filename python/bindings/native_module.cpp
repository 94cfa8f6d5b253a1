// dustagg_native: the engine for Python (pybind11). A notebook generates an aggregate, runs a
// configuration through the same pipeline as `dustagg run`, and reads states with their
// contacts as numpy arrays; python/dustagg wraps it (dustagg.generate, dustagg.run, ...).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dustagg/generate/aggregate.hpp"
#include "dustagg/io/error.hpp"
#include "dustagg/io/state_file.hpp"
#include "dustagg/physics/material.hpp"
#include "dustagg/run/config_file.hpp"
#include "dustagg/run/pipeline.hpp"

namespace py = pybind11;
using namespace dustagg;

namespace {

py::array_t<double> rows3(const std::vector<Vec3>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) m(static_cast<py::ssize_t>(i), k) = v[i][k];
  return a;
}

py::array_t<double> column(const std::vector<double>& v) { return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data()); }

physics::MaterialInputs material_of(const std::string& name, const py::dict& overrides) {
  const auto m = physics::material_preset(name);
  if (!m) throw InputError("unknown material '" + name + "': ice or silicate");
  physics::MaterialInputs out = *m;
  for (const auto& [k, v] : overrides) {
    const std::string key = py::str(k);
    const double x = v.cast<double>();
    if (key == "radius") out.radius_m = x;
    else if (key == "density") out.density_kg_m3 = x;
    else if (key == "surface_energy") out.surface_energy_J_m2 = x;
    else if (key == "poisson_ratio") out.poisson_ratio = x;
    else if (key == "youngs_modulus") out.youngs_modulus_Pa = x;
    else if (key == "rolling_critical") out.rolling_critical_m = x;
    else throw InputError("unknown material input '" + key + "': radius, density, surface_energy, poisson_ratio, youngs_modulus, rolling_critical");
  }
  const auto errors = physics::validate(out);
  if (!errors.empty()) throw InputError(errors.front());
  return out;
}

py::dict pair_constants(const std::string& name, const py::kwargs& overrides) {
  const physics::MaterialInputs m = material_of(name, overrides);
  const physics::PairConstants p = physics::derive_pair_constants(m, m, physics::TwistingModulus::Reduced);
  py::dict d;
  d["r0"] = m.radius_m; d["rho0"] = m.density_kg_m3; d["gamma"] = m.surface_energy_J_m2; d["nu"] = m.poisson_ratio;
  d["E"] = m.youngs_modulus_Pa; d["xi_crit"] = m.rolling_critical_m; d["R"] = p.R; d["m0"] = physics::monomer_mass(m);
  d["E_star"] = p.E_star; d["G_star"] = p.G_star; d["G_red"] = p.G_red; d["a0"] = p.a0; d["F_c"] = p.F_c;
  d["delta_c"] = p.delta_c; d["delta_0"] = p.delta_0; d["t_c"] = p.t_c; d["k_s"] = p.k_s; d["k_r"] = p.k_r; d["k_t"] = p.k_t;
  d["xi_s_crit"] = p.xi_s_crit; d["phi_crit"] = p.phi_t_crit; d["E_roll"] = p.E_roll; d["E_break"] = p.E_break;
  d["c_s_eff_per_phi"] = physics::effective_sound_speed(m, 1.0);
  return d;
}

py::dict generate(const std::string& kind, std::size_t n, std::uint64_t seed, double radius_m) {
  if (kind != "bcca" && kind != "bpca") throw InputError("kind must be bcca or bpca, got '" + kind + "'");
  if (kind == "bcca" && (n & (n - 1)) != 0) throw InputError("bcca needs n a power of two, got " + std::to_string(n));
  const Aggregate a = kind == "bcca" ? generate_bcca(n, radius_m, seed) : generate_bpca(n, radius_m, seed);
  py::dict d;
  d["x"] = rows3(a.x);
  d["radius_m"] = a.radius_m;
  d["radius_of_gyration_m"] = radius_of_gyration(a.x);
  d["kind"] = kind;
  d["seed"] = seed;
  return d;
}

py::dict state_dict(const SimulationState& s) {
  py::dict d;
  d["step"] = s.step; d["time_s"] = s.time_s;
  d["box_m"] = py::array_t<double>(3, &s.box_length.x);
  d["x"] = rows3(s.x); d["v"] = rows3(s.v); d["omega"] = rows3(s.omega); d["force"] = rows3(s.force); d["torque"] = rows3(s.torque);
  d["radius"] = column(s.radius);
  std::vector<std::uint8_t> material = s.material;
  if (material.empty()) material.assign(s.x.size(), 0);
  d["material"] = py::array_t<std::uint8_t>(static_cast<py::ssize_t>(material.size()), material.data());
  std::vector<std::uint32_t> i, j;
  std::vector<Vec3> n1, n2;
  std::vector<double> twist, x_jkr;
  for (const SavedContact& c : s.contacts) {
    i.push_back(c.i); j.push_back(c.j); n1.push_back(c.state.n1); n2.push_back(c.state.n2);
    twist.push_back(c.state.twist_rad); x_jkr.push_back(c.state.x_jkr);
  }
  py::dict c;
  c["i"] = py::array_t<std::uint32_t>(static_cast<py::ssize_t>(i.size()), i.data());
  c["j"] = py::array_t<std::uint32_t>(static_cast<py::ssize_t>(j.size()), j.data());
  c["n1"] = rows3(n1); c["n2"] = rows3(n2); c["twist_rad"] = column(twist); c["contact_radius_a0"] = column(x_jkr);
  d["contacts"] = c;
  return d;
}

// Runs a configuration (TOML text; relative paths against base_dir) into out_dir and returns
// its summary.json; the run's log goes to `log` (a file path) or nowhere.
py::dict run(const std::string& toml_text, const std::string& out_dir, const std::string& base_dir, bool overwrite, bool resume,
             const std::string& log) {
  const RunConfig cfg = parse_run_config(toml_text, "config", base_dir);
  RunRequest req;
  req.config_path = "config";
  req.out_dir = out_dir;
  req.overwrite = overwrite;
  req.resume = resume;
  std::ofstream file;
  std::ostringstream sink;
  RunHooks hooks;
  if (!log.empty()) {
    file.open(log, std::ios::app);
    hooks.log = &file;
  } else {
    hooks.log = &sink;
  }
  {
    py::gil_scoped_release release;
    run_pipeline(cfg, req, hooks);
  }
  std::ifstream f(std::filesystem::path(out_dir) / "summary.json");
  const auto j = nlohmann::json::parse(f);
  return py::module_::import("json").attr("loads")(j.dump()).cast<py::dict>();
}

}  // namespace

PYBIND11_MODULE(dustagg_native, m) {
  m.doc() = "dustagg's engine: generate aggregates, run configurations, read states (SI units)";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  m.attr("__version__") = DUSTAGG_VERSION;
  m.def("pair_constants", &pair_constants, py::arg("material") = "ice",
        "derived contact constants of identical monomers (keyword overrides: radius, density, surface_energy, ...)");
  m.def("generate", &generate, py::arg("kind") = "bcca", py::arg("n") = 1024, py::arg("seed") = 1, py::arg("radius_m") = 1e-7,
        "a ballistic aggregate: {'x': (n, 3) positions [m], 'radius_m', 'radius_of_gyration_m', ...}");
  m.def("resolve_config", [](const std::string& text, const std::string& base_dir) { return to_toml(parse_run_config(text, "config", base_dir)); },
        py::arg("toml_text"), py::arg("base_dir") = ".", "the configuration with every default filled in");
  m.def("run", &run, py::arg("toml_text"), py::arg("out_dir"), py::arg("base_dir") = ".", py::arg("overwrite") = false,
        py::arg("resume") = false, py::arg("log") = "", "run a configuration into out_dir; returns its summary");
  m.def("read_state", [](const std::string& path) { return state_dict(read_state_file(path)); }, py::arg("path"),
        "a state file's particles and contacts as numpy arrays, exact");
}
