// Monomer radii drawn from a size distribution, for aggregates of unequal monomers:
//  - "lognormal": ln r normal, with number mean r_mean and standard deviation
//    relative_sd r_mean (sigma_ln^2 = ln(1 + relative_sd^2), mu = ln r_mean - sigma_ln^2/2);
//  - "normal": normal with mean r_mean and sd relative_sd r_mean, truncated below at
//    min_fraction r_mean (drawn again below it), so its mean lies slightly above r_mean.
//  - "table": a measured size distribution, each monomer's radius one of the table's radii
//    (in units of the scale radius) with probability proportional to its number weight; at
//    most 256 radii, and no binning (each radius is a species already).
// The drawn radii of the first two are then put into `bins` bins of equal width in ln r
// between the smallest and the largest drawn; each monomer takes its bin's mean radius, so the number mean is kept
// and the engine needs one set of pair constants per pair of bins (at most 256 bins).
// The normal deviates take std::log and std::cos (Box-Muller): the same bits for a seed with
// the same C library, unlike the aggregation itself, which uses only exactly rounded
// arithmetic.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace dustagg {

struct RadiusDistribution {
  std::string kind = "monodisperse";  // monodisperse | lognormal | normal | table
  double relative_sd = 0.0;           // sd / mean
  double min_fraction = 0.2;          // normal: the truncation, in units of the mean
  int bins = 32;                      // at most 256
  // "table": (radius in units of the scale radius, number weight) per entry
  std::vector<std::pair<double, double>> table;
  bool identical() const { return kind == "monodisperse"; }
  // "lognormal sd=0.47 bins=32", "table 0.5:2 1:5 2:1" (what a generated file's header records).
  std::string describe() const;
};

// n radii [m] with number mean about mean_radius_m (for a table: the table's radii times
// mean_radius_m), drawn from the stream (seed, Radii).
std::vector<double> draw_radii(const RadiusDistribution& d, double mean_radius_m, std::size_t n, std::uint64_t seed);

}  // namespace dustagg
