#include "dustagg/run/start.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <type_traits>

#include "dustagg/box/periodic_box.hpp"
#include "dustagg/io/error.hpp"
#include "dustagg/io/extxyz.hpp"
#include "dustagg/neighbor/spatial_order.hpp"
#include "dustagg/neighbor/verlet_list.hpp"

namespace dustagg {

namespace {

// Renumbers the start along a Morton curve of the positions (neighbor/spatial_order.hpp).
void renumber_spatially(Start& s) {
  s.input_index = morton_order(s.x);
  auto permuted = [&](const auto& a) {
    std::remove_cvref_t<decltype(a)> out(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) out[k] = a[s.input_index[k]];
    return out;
  };
  s.x = permuted(s.x);
  s.v = permuted(s.v);
  s.omega = permuted(s.omega);
  s.radius = permuted(s.radius);
  if (!s.material.empty()) s.material = permuted(s.material);
}

Start generated_start(const RunConfig& cfg) {
  const GenerateConfig& g = *cfg.generate;
  Aggregate a = generate_aggregate(g, cfg.material.radius_m);
  Start s;
  s.x = a.x;
  s.v.assign(a.x.size(), Vec3{});
  s.omega.assign(a.x.size(), Vec3{});
  if (a.radii_m.empty()) s.radius.assign(a.x.size(), cfg.material.radius_m);
  else s.radius = a.radii_m;
  s.material = a.material;
  const double r_max = *std::max_element(s.radius.begin(), s.radius.end());
  double extent = 0.0;
  for (const auto& p : a.x) extent = std::max({extent, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  const double L = 2.0 * (extent + 2.0 * r_max);  // encloses it: no self-images
  s.box = {L, L, L};
  s.source = g.kind + " N=" + std::to_string(g.n) + " seed=" + std::to_string(g.seed);
  if (!g.radii.identical()) s.source += " radii " + g.radii.describe();
  if (g.mixed()) s.source += " mix " + cfg.mix->name + " " + std::to_string(g.mix_number_fraction);
  s.generated = std::move(a);
  return s;
}

}  // namespace

Start load_start(const RunConfig& cfg) {
  if (cfg.generate) return generated_start(cfg);
  const ParticleFile pf = read_extxyz(cfg.particles_file);
  const PeriodicBox box(pf.box_length);
  for (std::size_t i = 0; i < pf.position.size(); ++i)
    if (!cfg.compress && !box.contains(pf.position[i]))
      throw InputError(cfg.particles_file + ":" + std::to_string(i + 3) + ": monomer lies outside the Lattice box");
  Start s;
  s.x = pf.position;
  s.v = pf.velocity;
  s.omega = pf.angular_velocity;
  // A material column needs a [mix] for its 1s; without one the file's monomers are all the
  // run's material. Without a radius column each monomer takes its material's radius.
  if (!pf.material.empty()) {
    for (std::size_t i = 0; i < pf.material.size(); ++i)
      if (pf.material[i] > (cfg.mix ? 1u : 0u))
        throw InputError(cfg.particles_file + ":" + std::to_string(i + 3) + ": material " + std::to_string(pf.material[i]) +
                         (cfg.mix ? ": a run has materials 0 ([material]) and 1 ([mix])"
                                  : ": the run has one material (0); a second needs a [mix] section in the config"));
    if (std::any_of(pf.material.begin(), pf.material.end(), [](std::uint8_t k) { return k != 0; })) s.material = pf.material;
  }
  if (pf.radius.empty()) {
    s.radius.resize(s.x.size());
    for (std::size_t i = 0; i < s.x.size(); ++i)
      s.radius[i] = !s.material.empty() && s.material[i] == 1 ? cfg.mix->radius_m : cfg.material.radius_m;
  } else {
    s.radius = pf.radius;
  }
  // Monomers that overlap by more than a few percent of a radius are far outside the range
  // of the JKR contact (equilibrium overlaps are ~1e-3 r): a wrong unit or a duplicated line.
  const double r_max = *std::max_element(s.radius.begin(), s.radius.end());
  VerletList close(2.0 * r_max, 1e-3 * r_max);
  close.build(s.x, box);
  for (const NeighborPair& pr : close.pairs()) {
    const double depth = s.radius[pr.i] + s.radius[pr.j] - norm(box.minimum_image(s.x[pr.i] - s.x[pr.j]).dr);
    if (depth > 0.05 * std::min(s.radius[pr.i], s.radius[pr.j])) {
      char buf[600];
      std::snprintf(buf, sizeof buf,
                    ":%u and line %u: monomers overlap by %.3g of a radius, far beyond the JKR contact range "
                    "(equilibrium overlaps are ~0.001 r; allowed up to 0.05 r): check the units and for duplicated lines "
                    "(a file written with 8 decimals in metres, as ASE writes, resolves only 1e-8 m: write it in "
                    "micrometres and put units=um in its header)",
                    pr.i + 3, pr.j + 3, depth / std::min(s.radius[pr.i], s.radius[pr.j]));
      throw InputError(cfg.particles_file + buf);
    }
  }
  s.box = pf.box_length;
  s.source = cfg.particles_file;
  if (cfg.spatial_order) renumber_spatially(s);  // after the checks, whose messages name the file's lines
  return s;
}

std::string format_input_order(const Start& s) {
  std::string text = "# monomer: index in this run's files (state files, snapshots); input_index: index in " + s.source +
                     " (its line input_index + 3)\nmonomer\tinput_index\n";
  for (std::size_t k = 0; k < s.input_index.size(); ++k) text += std::to_string(k) + "\t" + std::to_string(s.input_index[k]) + "\n";
  return text;
}

}  // namespace dustagg
