// A run's configuration: where its monomers come from and which stages it runs, with every
// default filled in. run/config_file.hpp reads it from TOML (and writes it back, resolved);
// run/config_schema.hpp lists every key with its range and meaning (docs/config.md).
// Stages run in the order generate -> compress -> stretch -> dynamics; at least one of
// compress, stretch and dynamics is given.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dustagg/generate/aggregate.hpp"
#include "dustagg/physics/material.hpp"
#include "dustagg/protocol/compress.hpp"
#include "dustagg/protocol/dynamics.hpp"
#include "dustagg/protocol/stretch.hpp"

namespace dustagg {

struct RunConfig {
  std::string source;          // config file path, for messages
  std::string protocol = "converged";  // the preset the defaults came from (protocol/presets.hpp)
  physics::MaterialInputs material;
  // [mix]: a second material (material 1 of the monomers' material indices); with
  // [generate], its share is generate->mix_number_fraction.
  std::optional<physics::MaterialInputs> mix;
  std::vector<physics::MaterialInputs> other_materials() const { return mix ? std::vector{*mix} : std::vector<physics::MaterialInputs>{}; }
  // The material whose c_s,eff sets the protocols' speeds (physics::slowest_material).
  physics::MaterialInputs protocol_material() const { return physics::slowest_material(material, other_materials()); }
  physics::TwistingModulus twisting = physics::TwistingModulus::Reduced;
  std::string particles_file;  // resolved against the config's folder; empty with [generate]
  std::string state_file;      // [particles] state = ...: continue from a saved state
  // The input file's checksum ("fnv1a64:<hex>"): given, the file must match it; a run writes
  // it into its resolved config, where it identifies the input whatever its path.
  std::string input_checksum;
  // [particles] order = "spatial": renumber the file's monomers along a Morton curve before
  // the run (neighbor/spatial_order.hpp); every file the run writes uses the new numbering,
  // and input_order.tsv maps it back. "input" (the default) keeps the file's order.
  bool spatial_order = false;
  std::optional<GenerateConfig> generate;
  std::optional<CompressConfig> compress;
  std::optional<StretchConfig> stretch;
  std::optional<DynamicsConfig> dynamics;
  double dt_tc = 0.1;
  double damping_kn = 0.01;
  double skin_r0 = 0.1;
  // Numerical guard: stop when kinetic + elastic + dissipated - boundary work has drifted by
  // more than this fraction of the energy scale (0 disables it). Measured drifts are below
  // 0.5% even for violent compressions at dt = 0.1 t_c (test_boundary_work.cpp).
  double max_energy_drift = 0.05;
  std::uint64_t thermo_every = 100;
  // Checkpoints (for `run --resume`): every so many steps and/or minutes of wall time (0: never).
  std::uint64_t checkpoint_every_steps = 0;
  double checkpoint_every_minutes = 30.0;
  std::uint64_t checkpoints_kept = 2;
  // trajectory.gsd (io/trajectory.hpp): a frame every so many steps and/or whenever phi has
  // changed by this fraction since the last frame (0: never), with the contact network.
  std::uint64_t trajectory_every_steps = 0;
  double trajectory_every_phi = 0.0;
  bool trajectory_contacts = true;
  bool trajectory() const { return trajectory_every_steps > 0 || trajectory_every_phi > 0; }
};

}  // namespace dustagg
