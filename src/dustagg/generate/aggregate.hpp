// Ballistic aggregation of identical monomers (docs/physics.md, "Structure"):
//  - BCCA, ballistic cluster-cluster aggregation: hierarchical doubling; at each level
//    clusters of equal size pair up, each randomly rotated, one shot at the other along a
//    random direction with an impact offset uniform over the disk of radius R_1 + R_2
//    (bounding radii), sticking at first touch (redrawn on a miss). N a power of two.
//  - BPCA, ballistic particle-cluster aggregation: single monomers shot at the growing cluster.
// Every draw comes from one counter-based stream (RandomStream::Bcca / Bpca) and uses only
// correctly rounded arithmetic, so a seed gives the same bits on every machine.
// Unequal monomers (radii from generate/radius_distribution.hpp) aggregate the same way:
// each touch at the sum of the two radii, bounding radii that include each monomer's own,
// clusters centred on their centres of mass (weights r^3).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dustagg/core/vec3.hpp"
#include "dustagg/generate/radius_distribution.hpp"

namespace dustagg {

// What to generate: the [generate] section of a run.
struct GenerateConfig {
  std::string kind = "bcca";  // bcca | bpca
  std::uint64_t n = 0;
  std::uint64_t seed = 1;
  RadiusDistribution radii;  // identical monomers of the material's radius by default
  // A two-material mix: this fraction of the monomers (by number, rounded to whole monomers,
  // chosen at random from the seed) is of material 1, with mean radius mix_radius_m; the
  // radius distribution, if any, applies to both materials relative to their own radius.
  double mix_number_fraction = 0.0;
  double mix_radius_m = 0.0;
  bool mixed() const { return mix_number_fraction > 0.0; }
};

struct Aggregate {
  std::vector<Vec3> x;     // monomer centres, centre of mass at the origin [m]
  double radius_m = 0.0;   // monomer radius [m]; with unequal monomers their number mean
  std::vector<double> radii_m;  // each monomer's radius [m]; empty: all radius_m
  std::string generator;   // "bcca" | "bpca"
  std::uint64_t seed = 0;
  std::string radius_distribution = "monodisperse";  // RadiusDistribution::describe()
  std::vector<std::uint8_t> material = {};  // each monomer's material (0 or 1); empty: all 0
  double radius_of(std::size_t k) const { return radii_m.empty() ? radius_m : radii_m[k]; }
};

Aggregate generate_bcca(std::size_t n, double radius_m, std::uint64_t seed);
Aggregate generate_bpca(std::size_t n, double radius_m, std::uint64_t seed);
// Unequal monomers of these radii (in this order as the first generation of clusters).
Aggregate generate_bcca(const std::vector<double>& radii_m, std::uint64_t seed);
Aggregate generate_bpca(const std::vector<double>& radii_m, std::uint64_t seed);
// A [generate] section: identical monomers of radius_m, or radii drawn from its distribution
// with mean radius_m (the seed drives both the radii and the aggregation); with a mix, the
// monomers of material 1 take mix_radius_m instead.
// Which monomers of n are of material 1: round(fraction n) of them, drawn from the seed.
std::vector<std::uint8_t> draw_mix(std::size_t n, double fraction, std::uint64_t seed);
// The number fraction of material 1 whose monomers (of mass m1_kg, against m0_kg for material
// 0) carry the mass fraction w: n1/N = (w/m1)/(w/m1 + (1 - w)/m0).
double mix_number_fraction_of_mass(double mass_fraction, double m0_kg, double m1_kg);
Aggregate generate_aggregate(const GenerateConfig& g, double radius_m);

Vec3 center_of_mass(const std::vector<Vec3>& x);
double radius_of_gyration(const std::vector<Vec3>& x);  // sqrt(<|x - x_cm|^2>) [m]

// Structure checks: pairs closer than 2r(1 - tol) (overlaps), and whether the graph of
// pairs within 2r(1 + tol) is connected. O(N^2), for tests and validation.
std::size_t count_overlaps(const std::vector<Vec3>& x, double radius_m, double rel_tol);
bool is_connected(const std::vector<Vec3>& x, double radius_m, double rel_tol);
// The same for unequal monomers: pairs closer than (r_i + r_j)(1 - tol), and the graph of
// pairs within (r_i + r_j)(1 + tol).
std::size_t count_overlaps(const std::vector<Vec3>& x, const std::vector<double>& radii_m, double rel_tol);
bool is_connected(const std::vector<Vec3>& x, const std::vector<double>& radii_m, double rel_tol);

}  // namespace dustagg
