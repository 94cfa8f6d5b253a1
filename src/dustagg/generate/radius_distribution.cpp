#include "dustagg/generate/radius_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dustagg/core/random.hpp"

namespace dustagg {

namespace {

constexpr double kPi = 3.14159265358979323846;

// One standard normal deviate (Box-Muller; the second of each pair is not used, so that the
// k-th radius depends only on the k-th pair of uniforms).
double standard_normal(RandomGenerator& rng) {
  const double u1 = 1.0 - rng.uniform();  // (0, 1]: log(u1) is finite
  const double u2 = rng.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

}  // namespace

std::string RadiusDistribution::describe() const {
  if (identical()) return "monodisperse";
  char buf[160];
  if (kind == "table") {  // every entry, radius/r0:weight
    std::string out = "table";
    for (const auto& [x, w] : table) {
      std::snprintf(buf, sizeof buf, " %.6g:%.6g", x, w);
      out += buf;
    }
    return out;
  }
  if (kind == "normal")
    std::snprintf(buf, sizeof buf, "normal sd=%.6g min=%.6g bins=%d", relative_sd, min_fraction, bins);
  else
    std::snprintf(buf, sizeof buf, "%s sd=%.6g bins=%d", kind.c_str(), relative_sd, bins);
  return buf;
}

std::vector<double> draw_radii(const RadiusDistribution& d, double r_mean, std::size_t n, std::uint64_t seed) {
  if (!(r_mean > 0.0)) throw std::invalid_argument("the mean radius must be positive");
  if (d.identical()) return std::vector<double>(n, r_mean);
  if (d.kind == "table") {
    if (d.table.empty() || d.table.size() > 256) throw std::invalid_argument("a radius table holds 1 to 256 entries");
    std::vector<double> cumulative;
    double total = 0.0;
    for (const auto& [x, w] : d.table) {
      if (!(x > 0.0) || !(w >= 0.0)) throw std::invalid_argument("a radius table's radii must be positive and its weights non-negative");
      cumulative.push_back(total += w);
    }
    if (!(total > 0.0)) throw std::invalid_argument("a radius table's weights must not all be zero");
    RandomGenerator rng(seed, RandomStream::Radii);
    std::vector<double> r(n);
    for (double& x : r) {
      const double u = rng.uniform() * total;
      const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
      const std::size_t k = std::min(static_cast<std::size_t>(it - cumulative.begin()), d.table.size() - 1);
      x = r_mean * d.table[k].first;
    }
    return r;
  }
  if (!(d.relative_sd > 0.0)) throw std::invalid_argument("a size distribution needs relative_sd > 0");
  if (d.bins < 1 || d.bins > 256) throw std::invalid_argument("radius bins must lie in [1, 256]");
  RandomGenerator rng(seed, RandomStream::Radii);
  std::vector<double> r(n);
  if (d.kind == "lognormal") {
    const double s2 = std::log1p(d.relative_sd * d.relative_sd);
    const double mu = std::log(r_mean) - 0.5 * s2, sigma = std::sqrt(s2);
    for (double& x : r) x = std::exp(mu + sigma * standard_normal(rng));
  } else if (d.kind == "normal") {
    if (!(d.min_fraction > 0.0 && d.min_fraction <= 1.0)) throw std::invalid_argument("min_fraction must lie in (0, 1]");
    for (double& x : r) {
      do x = r_mean * (1.0 + d.relative_sd * standard_normal(rng));
      while (x < d.min_fraction * r_mean);
    }
  } else {
    throw std::invalid_argument("unknown radius distribution '" + d.kind + "' (monodisperse, lognormal, normal, table)");
  }
  // Bins of equal width in ln r; each radius becomes its bin's mean.
  const auto [lo_it, hi_it] = std::minmax_element(r.begin(), r.end());
  const double ln_lo = std::log(*lo_it), ln_hi = std::log(*hi_it);
  const double width = (ln_hi - ln_lo) / d.bins;
  std::vector<int> bin(n);
  std::vector<double> sum(static_cast<std::size_t>(d.bins), 0.0);
  std::vector<std::size_t> count(static_cast<std::size_t>(d.bins), 0);
  for (std::size_t k = 0; k < n; ++k) {
    const int b = width > 0.0 ? std::min(d.bins - 1, static_cast<int>((std::log(r[k]) - ln_lo) / width)) : 0;
    bin[k] = b;
    sum[static_cast<std::size_t>(b)] += r[k];
    ++count[static_cast<std::size_t>(b)];
  }
  for (std::size_t k = 0; k < n; ++k) r[k] = sum[static_cast<std::size_t>(bin[k])] / static_cast<double>(count[static_cast<std::size_t>(bin[k])]);
  return r;
}

}  // namespace dustagg
