// Subcommands of the `dustagg` CLI; each registers its options and its callback.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "dustagg/generate/aggregate.hpp"
#include "dustagg/physics/material.hpp"
#include "dustagg/run/pipeline.hpp"

namespace dustagg::app {

void register_info(CLI::App& app);
void register_run(CLI::App& app);
void register_demo(CLI::App& app);
void register_model(CLI::App& app);
void register_generate(CLI::App& app);
void register_sweep(CLI::App& app);
void register_analyze(CLI::App& app);
void register_config(CLI::App& app);
void register_plot(CLI::App& app);
void register_convert(CLI::App& app);

// Material options shared by subcommands: --material and one override per input.
struct MaterialOptions {
  std::string preset = "ice";
  double radius = 0, density = 0, surface_energy = 0, poisson_ratio = 0, youngs_modulus = 0,
         rolling_critical = 0;
  std::string twisting = "reduced";
  CLI::Option *o_radius = nullptr, *o_density = nullptr, *o_gamma = nullptr, *o_nu = nullptr,
              *o_E = nullptr, *o_xi = nullptr;
  void add_to(CLI::App& cmd);
  physics::MaterialInputs resolve() const;  // throws InputError on unphysical values
  physics::TwistingModulus twisting_modulus() const;
};

// Throws InputError when the -o file `path` exists and overwrite is false.
void refuse_existing_output(const std::string& path, bool overwrite);

// A run on the terminal: its progress line, its log on stdout, SIGINT/SIGTERM as stop requests.
void run_with_terminal(const RunRequest& request);

void print_material_info(const physics::MaterialInputs& m, physics::TwistingModulus twisting,
                         double phi, double dt_tc, bool json);


}  // namespace dustagg::app
