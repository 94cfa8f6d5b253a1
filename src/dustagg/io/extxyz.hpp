// Extended XYZ particle files, as OVITO and ASE read them:
//   N
//   Lattice="Lx 0 0 0 Ly 0 0 0 Lz" Origin="ox oy oz" Properties=species:S:1:pos:R:3:velo:R:3:...
//     pbc="T T T" [units=SI|m|um|nm] [key=value ...]
//   one line per particle
// Read: pos (required), velo, omega, radius, material (I: a mix's material index, 0 for the
// run's [material], 1 for its [mix]); any other column is skipped. The lattice must be
// orthorhombic; internally the box is centred on 0, so positions are taken relative to the
// Lattice's corner at Origin (default 0). Lengths are in metres unless the header says
// units=um or units=nm (then lengths, and velocities per second, are in that unit): ASE writes
// real columns as %16.8f, which in metres resolves only a tenth of a 0.1 um monomer, and in
// micrometres resolves 1e-14 m.
// Written: full round-trip precision (17 significant digits), SI units; the species column
// names a stand-in element for the material so that ASE reads the file (ice: O, silicate: Si,
// any other: X, ASE's dummy atom), and masses and momenta columns give ASE the monomers' own
// masses and velocities (get_masses(), get_velocities()).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dustagg/core/vec3.hpp"

namespace dustagg {

struct ParticleFile {
  Vec3 box_length;                 // [m]
  std::vector<Vec3> position;      // centred box coordinates [m]
  std::vector<Vec3> velocity;      // [m/s], zero when absent
  std::vector<Vec3> angular_velocity;  // [rad/s], zero when absent
  std::vector<double> radius;      // [m], empty when the file has no radius column
  std::vector<std::uint8_t> material;  // each monomer's material index; empty without the column
  std::string comment_extra;       // header key=value pairs other than Lattice/Origin/Properties/pbc
  bool periodic = true;            // pbc="T T T" (or no pbc); false for pbc="F F F", a free aggregate
};

// Throws InputError naming the file and line on malformed input.
ParticleFile read_extxyz(const std::string& path);
ParticleFile parse_extxyz(const std::string& text, const std::string& source_name);

// The species symbol written for a material: O for ice, Si for silicate, X otherwise.
std::string species_symbol(const std::string& material_name);

// `header_extra` is appended to line 2; `mass` (one per monomer, or empty for none) adds the
// masses and momenta columns. A mix: `material` (one index per monomer) adds the material
// column, and each monomer's species is material_species[its index] instead of `species`.
std::string format_extxyz(const Vec3& box_length, const std::vector<Vec3>& x,
                          const std::vector<Vec3>& v, const std::vector<Vec3>& omega,
                          const std::vector<double>& radius, const std::string& header_extra = "",
                          const std::string& species = "X", const std::vector<double>& mass = {},
                          const std::vector<std::uint8_t>& material = {},
                          const std::vector<std::string>& material_species = {});

struct Aggregate;
// A free aggregate (pbc="F F F"; a cube enclosing it as its Lattice), with its provenance in
// the header: generator, N, seed, r0 and radius of gyration.
// A mix (a.material not empty): species per material index from material_species.
std::string format_aggregate_xyz(const Aggregate& a, const std::string& species = "X",
                                 const std::vector<std::string>& material_species = {});

}  // namespace dustagg
