// `dustagg convert IN -o OUT [--material M]`: an aggregate from one format into another, by
// the files' extensions: a dustagg state (.state, read), extended XYZ (.xyz) and LAMMPS data
// (.data or .lmp; atom_style sphere, units si). Monomer masses (the XYZ's masses column, the
// LAMMPS density) come from the material, which the files do not record.
#include <algorithm>
#include <iostream>
#include <memory>

#include "dustagg/app/commands.hpp"
#include "dustagg/io/error.hpp"
#include "dustagg/io/extxyz.hpp"
#include "dustagg/io/lammps_data.hpp"
#include "dustagg/io/state_file.hpp"

namespace dustagg::app {

namespace {

bool ends_with(const std::string& s, const std::string& e) { return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0; }
bool is_lammps(const std::string& p) { return ends_with(p, ".data") || ends_with(p, ".lmp"); }

ParticleFile read_any(const std::string& path) {
  if (ends_with(path, ".xyz")) return read_extxyz(path);
  if (is_lammps(path)) return read_lammps_data(path);
  if (ends_with(path, ".state")) {
    const SimulationState s = read_state_file(path);
    ParticleFile f;
    f.box_length = s.box_length;
    f.position = s.x;
    f.velocity = s.v;
    f.angular_velocity = s.omega;
    f.radius = s.radius;
    f.material = s.material;
    return f;
  }
  throw InputError(path + ": unknown format: give a .state, .xyz, .data or .lmp file");
}

}  // namespace

void register_convert(CLI::App& app) {
  struct Opts { MaterialOptions material; std::string in, out; bool overwrite = false; };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("convert", "an aggregate between formats: .state or .xyz or LAMMPS data -> .xyz or LAMMPS data (.data, .lmp)");
  cmd->add_option("input", o->in, "a dustagg state (.state), extended XYZ (.xyz) or LAMMPS data file (.data, .lmp)")->required();
  cmd->add_option("-o,--output", o->out, "the file to write (.xyz, .data or .lmp)")->required();
  o->material.add_to(*cmd);
  cmd->add_flag("--overwrite", o->overwrite, "replace the output file if it exists");
  cmd->callback([o] {
    const physics::MaterialInputs m = o->material.resolve();
    refuse_existing_output(o->out, o->overwrite);
    if (!ends_with(o->out, ".xyz") && !is_lammps(o->out))
      throw InputError(o->out + ": unknown output format: give a .xyz, .data or .lmp file name");
    ParticleFile f = read_any(o->in);
    // Masses and densities come from the one --material: a mix would be written wrongly.
    if (std::any_of(f.material.begin(), f.material.end(), [](std::uint8_t k) { return k != 0; }))
      throw InputError(o->in + ": a mix of materials (its material column or state has monomers of material 1): convert "
                       "writes one material's masses; a mix's own run folder has its snapshots (.xyz) with both");
    if (f.radius.empty()) f.radius.assign(f.position.size(), m.radius_m);
    std::vector<double> mass, density(f.position.size(), m.density_kg_m3);
    for (double r : f.radius) mass.push_back(4.0 / 3.0 * 3.141592653589793 * r * r * r * m.density_kg_m3);
    const std::string title = "dustagg: " + std::to_string(f.position.size()) + " " + m.name + " monomers from " + o->in;
    if (ends_with(o->out, ".xyz"))
      write_file_atomically(o->out, format_extxyz(f.box_length, f.position, f.velocity, f.angular_velocity, f.radius,
                                                  "units=SI", species_symbol(m.name), mass));
    else
      write_file_atomically(o->out, format_lammps_data(f.box_length, f.position, f.velocity, f.angular_velocity, f.radius,
                                                       density, title));
    std::cout << o->in << " -> " << o->out << ": " << f.position.size() << " monomers, box " << f.box_length.x << " x "
              << f.box_length.y << " x " << f.box_length.z << " m\n";
  });
}

}  // namespace dustagg::app
