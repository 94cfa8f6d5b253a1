// Renumbering along a Morton curve: the key interleaves the cell bits (against a bit-by-bit
// reference), the order is a deterministic permutation that sorts the keys, and it makes the
// contacts of a scrambled aggregate local in index, which is what the contact pass needs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <numeric>

#include "dustagg/core/random.hpp"
#include "dustagg/generate/aggregate.hpp"
#include "dustagg/neighbor/spatial_order.hpp"
#include "dustagg/neighbor/verlet_list.hpp"

using namespace dustagg;

namespace {

// Bit b of the x, y, z cells goes to bits 3b, 3b + 1, 3b + 2 of the key, one bit at a time.
std::uint64_t reference_key(std::uint64_t cx, std::uint64_t cy, std::uint64_t cz) {
  std::uint64_t key = 0;
  for (int b = 0; b < 21; ++b)
    key |= ((cx >> b) & 1) << (3 * b) | ((cy >> b) & 1) << (3 * b + 1) | ((cz >> b) & 1) << (3 * b + 2);
  return key;
}

// Fraction of the aggregate's contacts (centres within 2 r (1 + 1e-6)) that join monomers
// fewer than `within` apart in index.
double local_contact_fraction(const std::vector<Vec3>& x, double r, std::uint32_t within) {
  VerletList list(2.0 * r, 0.1 * r);
  double extent = 0.0;
  for (const Vec3& p : x) extent = std::max({extent, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  const double L = 2.0 * (extent + 4.0 * r);  // no monomer meets an image
  list.build(x, PeriodicBox({L, L, L}));
  std::size_t local = 0, contacts = 0;
  for (const NeighborPair& pr : list.pairs()) {
    if (norm2(x[pr.i] - x[pr.j]) > 4.0 * r * r * (1.0 + 1e-6)) continue;
    ++contacts;
    local += pr.j - pr.i < within;
  }
  return static_cast<double>(local) / static_cast<double>(contacts);
}

}  // namespace

TEST(SpatialOrder, MortonKeyInterleavesTheCellBits) {
  const Vec3 lo{-1.0, -2.0, -3.0}, extent{2.0, 4.0, 6.0};
  constexpr double cells = 1 << 21;
  RandomGenerator rng(11, RandomStream::TestCluster);
  for (int t = 0; t < 1000; ++t) {
    const std::uint64_t c[3] = {static_cast<std::uint64_t>(rng.uniform(0.0, cells)), static_cast<std::uint64_t>(rng.uniform(0.0, cells)),
                                static_cast<std::uint64_t>(rng.uniform(0.0, cells))};
    // The centre of cell c along each axis.
    Vec3 x;
    for (int a = 0; a < 3; ++a) x[a] = lo[a] + (static_cast<double>(c[a]) + 0.5) / cells * extent[a];
    ASSERT_EQ(morton_key(x, lo, extent), reference_key(c[0], c[1], c[2])) << c[0] << " " << c[1] << " " << c[2];
  }
  // The corners, and positions outside clamped to the faces.
  EXPECT_EQ(morton_key(lo, lo, extent), 0u);
  EXPECT_EQ(morton_key(lo + extent, lo, extent), (std::uint64_t{1} << 63) - 1);
  EXPECT_EQ(morton_key(lo - extent, lo, extent), 0u);
  EXPECT_EQ(morton_key({5.0, 5.0, 5.0}, lo, extent), (std::uint64_t{1} << 63) - 1);
  // An axis of zero extent has one cell.
  EXPECT_EQ(morton_key({0.3, 7.0, 1.0}, {0.0, 7.0, 0.0}, {1.0, 0.0, 1.0}),
            reference_key(static_cast<std::uint64_t>(0.3 * cells), 0, (1 << 21) - 1));
}

TEST(SpatialOrder, MortonOrderIsAStablePermutationSortingTheKeys) {
  RandomGenerator rng(5, RandomStream::TestCluster);
  std::vector<Vec3> x(500);
  for (auto& p : x) p = {rng.uniform(-1.0, 1.0), rng.uniform(0.0, 3.0), rng.uniform(-2.0, 0.0)};
  x[17] = x[3];  // equal keys keep their input order
  x[400] = x[3];
  const std::vector<std::uint32_t> order = morton_order(x);
  ASSERT_EQ(order.size(), x.size());
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::uint32_t> identity(x.size());
  std::iota(identity.begin(), identity.end(), 0u);
  EXPECT_EQ(sorted, identity);
  Vec3 lo = x[0], hi = x[0];
  for (const Vec3& p : x)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  for (std::size_t k = 1; k < order.size(); ++k)
    ASSERT_LE(morton_key(x[order[k - 1]], lo, hi - lo), morton_key(x[order[k]], lo, hi - lo)) << k;
  const auto at = [&](std::uint32_t i) { return std::find(order.begin(), order.end(), i) - order.begin(); };
  EXPECT_LT(at(3), at(17));
  EXPECT_LT(at(17), at(400));
  EXPECT_EQ(at(17), at(3) + 1);
  EXPECT_EQ(at(400), at(3) + 2);
  EXPECT_EQ(morton_order(x), order);  // deterministic
  EXPECT_TRUE(morton_order({}).empty());
}

TEST(SpatialOrder, RenumberingAScrambledAggregateMakesItsContactsLocal) {
  const double r = 1e-7;
  const Aggregate a = generate_bcca(1024, r, 3);
  // The same aggregate numbered at random, as a file from elsewhere may be.
  std::vector<std::uint32_t> shuffle(a.x.size());
  std::iota(shuffle.begin(), shuffle.end(), 0u);
  RandomGenerator rng(9, RandomStream::TestCluster);
  for (std::size_t k = shuffle.size() - 1; k > 0; --k)
    std::swap(shuffle[k], shuffle[static_cast<std::size_t>(rng.uniform(0.0, static_cast<double>(k + 1)))]);
  std::vector<Vec3> scrambled(a.x.size());
  for (std::size_t k = 0; k < a.x.size(); ++k) scrambled[k] = a.x[shuffle[k]];
  const std::vector<std::uint32_t> order = morton_order(scrambled);
  std::vector<Vec3> renumbered(a.x.size());
  for (std::size_t k = 0; k < a.x.size(); ++k) renumbered[k] = scrambled[order[k]];
  const double before = local_contact_fraction(scrambled, r, 16);
  const double after = local_contact_fraction(renumbered, r, 16);
  const double bcca = local_contact_fraction(a.x, r, 16);
  // At random about 2 x 16 / 1024 = 3% of the contacts fall within 16; along the curve most do,
  // as in the generator's own hierarchical order.
  std::printf("contacts within 16 in index: scrambled %.3f, renumbered %.3f, BCCA order %.3f\n", before, after, bcca);
  EXPECT_LT(before, 0.06);
  EXPECT_GT(after, 0.5);
  EXPECT_GT(bcca, 0.5);
}
