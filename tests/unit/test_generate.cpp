// BCCA and BPCA: touching, connected, reproducible, seed-dependent, and of the right fractal
// dimension (radius of gyration against N over an ensemble of seeds).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dustagg/generate/aggregate.hpp"
#include "dustagg/measure/power_law_fit.hpp"

using namespace dustagg;

namespace {
constexpr double kR = 1e-7;

// Every monomer touches at least one other at 2r (to rounding), none overlaps.
void expect_touching(const std::vector<Vec3>& x) {
  EXPECT_EQ(count_overlaps(x, kR, 1e-12), 0u);
  for (std::size_t i = 0; i < x.size(); ++i) {
    double nearest = INFINITY;
    for (std::size_t j = 0; j < x.size(); ++j)
      if (j != i) nearest = std::min(nearest, norm(x[i] - x[j]));
    EXPECT_NEAR(nearest, 2 * kR, 1e-12 * kR) << "monomer " << i;
  }
  EXPECT_TRUE(is_connected(x, kR, 1e-12));
}

// Fractal dimension from N = k0 (r_g/r0)^D over sizes and seeds: fit r_g = a N^(1/D), since N
// is exact and r_g carries the seed-to-seed scatter (regressing N on r_g would bias D low).
double fractal_dimension(bool bcca, const std::vector<std::size_t>& sizes, int seeds) {
  std::vector<double> rg, n;
  for (std::size_t N : sizes)
    for (int s = 1; s <= seeds; ++s) {
      const Aggregate a = bcca ? generate_bcca(N, kR, 1000 + s) : generate_bpca(N, kR, 1000 + s);
      rg.push_back(radius_of_gyration(a.x) / kR);
      n.push_back(static_cast<double>(N));
    }
  return 1.0 / fit_power_law(n, rg).b;
}
}  // namespace

TEST(Generate, BccaTouchesAndIsConnected) {
  for (std::size_t n : {2u, 8u, 64u, 256u}) expect_touching(generate_bcca(n, kR, 4).x);
}

TEST(Generate, BpcaTouchesAndIsConnected) {
  for (std::size_t n : {2u, 7u, 100u}) expect_touching(generate_bpca(n, kR, 4).x);
}

TEST(Generate, SameSeedSameBitsOtherSeedOtherAggregate) {
  const Aggregate a = generate_bcca(128, kR, 42), b = generate_bcca(128, kR, 42), c = generate_bcca(128, kR, 43);
  ASSERT_EQ(a.x.size(), b.x.size());
  bool all_equal = true, any_differs = false;
  for (std::size_t i = 0; i < a.x.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      all_equal &= a.x[i][k] == b.x[i][k];
      any_differs |= a.x[i][k] != c.x[i][k];
    }
  EXPECT_TRUE(all_equal);
  EXPECT_TRUE(any_differs);
  EXPECT_NE(radius_of_gyration(a.x), radius_of_gyration(c.x));
  const Aggregate p = generate_bpca(50, kR, 42), q = generate_bpca(50, kR, 42);
  for (std::size_t i = 0; i < p.x.size(); ++i) EXPECT_EQ(p.x[i].z, q.x[i].z);
}

TEST(Generate, BccaNeedsAPowerOfTwo) {
  EXPECT_THROW(generate_bcca(100, kR, 1), std::invalid_argument);
}

TEST(Generate, BccaFractalDimension) {
  const double D = fractal_dimension(true, {32, 64, 128, 256, 512, 1024}, 8);
  std::printf("BCCA fractal dimension over N = 32..1024, 8 seeds each: D = %.3f\n", D);
  EXPECT_GE(D, 1.75);
  EXPECT_LE(D, 2.05);
}

TEST(Generate, BpcaFractalDimension) {
  const double D = fractal_dimension(false, {128, 256, 512, 1024}, 4);
  std::printf("BPCA fractal dimension over N = 128..1024, 4 seeds each: D = %.3f\n", D);
  EXPECT_GE(D, 2.7);
  EXPECT_LE(D, 3.2);
}

// Radii from a size distribution: the number mean, the relative sd and the truncation as
// asked (4096 draws: the mean's standard error is 0.47/64 = 0.7%, the sd's about 2% for this
// log-normal), at most `bins` distinct radii, the same bits for a seed.
TEST(Generate, RadiusDistributionsHaveTheirMoments) {
  for (const char* kind : {"lognormal", "normal"}) {
    RadiusDistribution d;
    d.kind = kind;
    d.relative_sd = kind == std::string("lognormal") ? 0.47 : 0.3;
    d.min_fraction = 0.5;
    d.bins = 32;
    const std::vector<double> r = draw_radii(d, kR, 4096, 5);
    double sum = 0.0, sum2 = 0.0, lo = INFINITY;
    std::vector<double> distinct;
    for (double x : r) {
      sum += x;
      sum2 += x * x;
      lo = std::min(lo, x);
      if (std::find(distinct.begin(), distinct.end(), x) == distinct.end()) distinct.push_back(x);
    }
    const double mean = sum / 4096, sd = std::sqrt(sum2 / 4096 - mean * mean);
    EXPECT_LE(distinct.size(), 32u) << kind;
    EXPECT_EQ(r, draw_radii(d, kR, 4096, 5)) << kind;
    EXPECT_NE(r, draw_radii(d, kR, 4096, 6)) << kind;
    if (kind == std::string("lognormal")) {
      EXPECT_NEAR(mean, kR, 4 * 0.47 / 64 * kR);
      EXPECT_NEAR(sd / mean, 0.47, 0.1 * 0.47);
    } else {
      // Truncated at 0.5 r0 (1.67 sd below the mean): the mean rises by sd phi(1.67)/(1 - Phi(1.67)) = 0.104 sd.
      EXPECT_GE(lo, 0.5 * kR * (1 - 1e-12));
      EXPECT_NEAR(mean, kR * (1 + 0.3 * 0.104), 4 * 0.3 / 64 * kR);
    }
  }
}

// A table: each radius is one of the table's (times the scale), drawn as often as its weight
// says (within 4 standard deviations of the binomial count), reproducibly from the seed; a
// zero weight is never drawn; the header names every entry.
TEST(Generate, ARadiusTableIsDrawnByItsWeights) {
  RadiusDistribution d;
  d.kind = "table";
  d.table = {{0.5, 2.0}, {1.0, 5.0}, {1.5, 0.0}, {2.0, 1.0}};
  const std::size_t n = 8000;
  const std::vector<double> r = draw_radii(d, kR, n, 3);
  EXPECT_EQ(r, draw_radii(d, kR, n, 3));
  EXPECT_NE(r, draw_radii(d, kR, n, 4));
  const double total = 8.0;
  for (const auto& [x, w] : d.table) {
    const double count = static_cast<double>(std::count(r.begin(), r.end(), x * kR));
    const double p = w / total, expected = p * static_cast<double>(n);
    EXPECT_NEAR(count, expected, 4.0 * std::sqrt(static_cast<double>(n) * p * (1 - p)) + 1e-9) << x;
  }
  for (double x : r) EXPECT_TRUE(x == 0.5 * kR || x == kR || x == 2.0 * kR) << x;
  EXPECT_EQ(d.describe(), "table 0.5:2 1:5 1.5:0 2:1");
}

// BCCA and BPCA of unequal monomers: every pair touches at r_i + r_j, none overlaps, the
// aggregate is connected, and the radii are those given, in some order.
TEST(Generate, UnequalMonomersTouchAndConnect) {
  RadiusDistribution d;
  d.kind = "lognormal";
  d.relative_sd = 0.5;
  const std::vector<double> radii = draw_radii(d, kR, 128, 9);
  for (const bool bcca : {true, false}) {
    const Aggregate a = bcca ? generate_bcca(radii, 9) : generate_bpca(radii, 9);
    ASSERT_EQ(a.radii_m.size(), radii.size());
    EXPECT_EQ(count_overlaps(a.x, a.radii_m, 1e-12), 0u);
    EXPECT_TRUE(is_connected(a.x, a.radii_m, 1e-12));
    std::vector<double> got = a.radii_m, want = radii;
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want);
    const Aggregate again = bcca ? generate_bcca(radii, 9) : generate_bpca(radii, 9);
    for (std::size_t k = 0; k < a.x.size(); ++k) EXPECT_TRUE(a.x[k].x == again.x[k].x && a.x[k].y == again.x[k].y && a.x[k].z == again.x[k].z);
  }
}
