// The run configuration: a TOML file, validated in full before any work starts.
// Every error names the file, the line and the key, and what is allowed.
//
//   [material]    preset = "ice" | "silicate", then any of radius, density, surface_energy,
//                 poisson_ratio, youngs_modulus, rolling_critical (SI), twisting_modulus
//   [particles]   file = "agg.xyz"   (extended XYZ; relative to the config file), or
//                 state = "compressed.state" (continue exactly from a saved state)
//   [integrator]  dt_tc = 0.1, damping_kn = 0.01, skin_r0 = 0.1, max_energy_drift = 0.05
//   [generate]    kind = "bcca" | "bpca", n, seed          (instead of [particles])
//   [compress]    target_filling_factor, speed_factor, initial_box_side_rg, relax_steps,
//                 relax_damping_kn, settle_steps, average_steps
//   [stretch]     boundary_speed (v_b, m/s), average_steps, stop_phi_fraction,
//                 stop_stress_fraction, stop_windows_below, max_steps, snapshot_phi = [...]
//   [dynamics]    steps, boundary_speed = [vx, vy, vz] (m/s per face)
//   [output]      thermo_every = 100, checkpoint_every_steps = 0 (off), checkpoint_every_minutes = 30,
//                 checkpoints_kept = 2
// Stages run in the order generate -> compress -> stretch -> dynamics; at least one of
// compress, stretch and dynamics must be given.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "dustagg/core/vec3.hpp"
#include "dustagg/physics/material.hpp"
#include "dustagg/protocol/compress.hpp"
#include "dustagg/protocol/stretch.hpp"

namespace dustagg {

struct DynamicsConfig {
  std::uint64_t steps = 0;
  Vec3 boundary_speed_m_s;  // speed of each face; L_a grows at 2 v_a
};

struct GenerateConfig {
  std::string kind = "bcca";  // bcca | bpca
  std::uint64_t n = 0;
  std::uint64_t seed = 1;
};

struct RunConfig {
  std::string source;          // config file path, for messages
  physics::MaterialInputs material;
  physics::TwistingModulus twisting = physics::TwistingModulus::Reduced;
  std::string particles_file;  // resolved against the config's folder; empty with [generate]
  std::string state_file;      // [particles] state = ...: continue from a saved state
  // [particles] order = "spatial": renumber the file's monomers along a Morton curve before
  // the run (neighbor/spatial_order.hpp); every file the run writes uses the new numbering,
  // and input_order.tsv maps it back. "input" (the default) keeps the file's order.
  bool spatial_order = false;
  std::optional<GenerateConfig> generate;
  std::optional<CompressConfig> compress;
  std::optional<StretchConfig> stretch;
  double dt_tc = 0.1;
  double damping_kn = 0.01;
  double skin_r0 = 0.1;
  // Numerical guard: stop when kinetic + elastic + dissipated - boundary work has drifted by
  // more than this fraction of the energy scale (0 disables it). Measured drifts are below
  // 0.5% even for violent compressions at dt = 0.1 t_c (test_boundary_work.cpp).
  double max_energy_drift = 0.05;
  std::optional<DynamicsConfig> dynamics;
  std::uint64_t thermo_every = 100;
  // Checkpoints (for `run --resume`): every so many steps and/or minutes of wall time (0: never).
  std::uint64_t checkpoint_every_steps = 0;
  double checkpoint_every_minutes = 30.0;
  std::uint64_t checkpoints_kept = 2;
};

// Throws InputError. `base_dir` resolves relative particle paths.
RunConfig parse_run_config(const std::string& toml_text, const std::string& source_name,
                           const std::string& base_dir);
RunConfig load_run_config(const std::string& path);

// The configuration with every default filled in, as TOML (written into each output folder).
std::string to_toml(const RunConfig& c);

}  // namespace dustagg
