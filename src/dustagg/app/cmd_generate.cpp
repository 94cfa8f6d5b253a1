// `dustagg generate bcca|bpca -n N --seed S [--material M] [--mix M2 --mix-number-fraction F]
// -o FILE.xyz [--overwrite]`: a ballistic aggregate as extended XYZ. The header records the
// generator, N, the seed, r0 and the radius of gyration (and, for unequal monomers, their size
// distribution; for a mix, its number fraction, with a material column); the Lattice is a
// non-periodic cube enclosing the aggregate (pbc="F F F").
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>

#include "dustagg/app/commands.hpp"
#include "dustagg/generate/aggregate.hpp"
#include "dustagg/io/error.hpp"
#include "dustagg/io/extxyz.hpp"
#include "dustagg/physics/material.hpp"

namespace dustagg::app {

void register_generate(CLI::App& app) {
  struct Opts {
    MaterialOptions material;
    std::string kind, out;
    std::uint64_t n = 0;
    std::int64_t seed = 1;
    RadiusDistribution radii;
    std::string mix;  // the second material's preset; empty: one material
    double mix_radius = 0.0, mix_number_fraction = 0.0, mix_mass_fraction = 0.0;
    CLI::Option *o_mix_radius = nullptr, *o_mix_number = nullptr, *o_mix_mass = nullptr;
    bool overwrite = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("generate", "build a ballistic aggregate (BCCA or BPCA) as extended XYZ");
  cmd->add_option("kind", o->kind, "bcca | bpca")->required()->check(CLI::IsMember({"bcca", "bpca"}));
  cmd->add_option("-n", o->n, "number of monomers (a power of two for bcca)")->required()->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 24));
  // The range a run config's [generate] seed allows: one range everywhere.
  cmd->add_option("--seed", o->seed, "random seed")->check(CLI::Range(std::int64_t{0}, INT64_MAX))->capture_default_str();
  cmd->add_option("-o,--output", o->out, "output file (.xyz)")->required();
  cmd->add_option("--radius-distribution", o->radii.kind, "monodisperse | lognormal | normal (number mean: the material's r0)")
      ->check(CLI::IsMember({"monodisperse", "lognormal", "normal"}))->capture_default_str();
  cmd->add_option("--radius-sd", o->radii.relative_sd, "the distribution's standard deviation over its mean")->check(CLI::Range(0.0, 3.0));
  cmd->add_option("--radius-min", o->radii.min_fraction, "normal: the smallest radius, in units of the mean")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cmd->add_option("--radius-bins", o->radii.bins, "bins in ln r (each monomer takes its bin's mean radius)")
      ->check(CLI::Range(1, 256))->capture_default_str();
  o->material.add_to(*cmd);
  cmd->add_option("--mix", o->mix, "a second material (preset: ice | silicate), with --mix-number-fraction or --mix-mass-fraction")
      ->check(CLI::IsMember(physics::material_preset_names()));
  o->o_mix_radius = cmd->add_option("--mix-radius", o->mix_radius, "the second material's monomer radius [m] (overrides its preset)")
                        ->check(CLI::PositiveNumber);
  o->o_mix_number = cmd->add_option("--mix-number-fraction", o->mix_number_fraction, "the second material's share of the monomers")
                        ->check(CLI::Range(0.0, 1.0));
  o->o_mix_mass = cmd->add_option("--mix-mass-fraction", o->mix_mass_fraction, "the second material's share of the mass")
                      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--overwrite", o->overwrite, "replace the output file if it exists");
  cmd->callback([o] {
    const physics::MaterialInputs m = o->material.resolve();
    refuse_existing_output(o->out, o->overwrite);
    const bool by_number = o->o_mix_number->count() > 0, by_mass = o->o_mix_mass->count() > 0;
    if (o->mix.empty() && (by_number || by_mass || o->o_mix_radius->count() > 0))
      throw InputError("--mix-number-fraction, --mix-mass-fraction and --mix-radius need --mix (the second material)");
    if (!o->mix.empty() && by_number == by_mass)
      throw InputError("--mix needs exactly one of --mix-number-fraction and --mix-mass-fraction (the second material's share)");
    if (o->kind == "bcca" && (o->n & (o->n - 1)) != 0)
      throw InputError("-n: BCCA needs a power of two (1, 2, 4, ..., 4096, ...), got " + std::to_string(o->n));
    if (!o->radii.identical() && !(o->radii.relative_sd > 0))
      throw InputError("--radius-distribution " + o->radii.kind + " needs --radius-sd > 0 (its standard deviation over its mean)");
    GenerateConfig g;
    g.kind = o->kind;
    g.n = o->n;
    g.seed = static_cast<std::uint64_t>(o->seed);
    g.radii = o->radii;
    std::vector<std::string> material_species;
    if (!o->mix.empty()) {
      physics::MaterialInputs m1 = *physics::material_preset(o->mix);
      if (o->o_mix_radius->count() > 0) m1.radius_m = o->mix_radius;
      g.mix_radius_m = m1.radius_m;
      g.mix_number_fraction = by_number ? o->mix_number_fraction
                                        : mix_number_fraction_of_mass(o->mix_mass_fraction, physics::monomer_mass(m),
                                                                      physics::monomer_mass(m1));
      material_species = {species_symbol(m.name), species_symbol(m1.name)};
    }
    const Aggregate a = generate_aggregate(g, m.radius_m);
    write_file_atomically(o->out, format_aggregate_xyz(a, species_symbol(m.name), material_species));
    std::cout << o->kind << ": N = " << o->n << ", seed = " << o->seed << ", r0 = " << m.radius_m
              << " m, radius of gyration = " << radius_of_gyration(a.x) / m.radius_m << " r0 -> " << o->out << "\n";
  });
}

}  // namespace dustagg::app
