// Periodic box with moving faces and the Verlet list, against plain references.
#include <gtest/gtest.h>

#include <algorithm>

#include "dustagg/box/periodic_box.hpp"
#include "dustagg/core/random.hpp"
#include "dustagg/neighbor/verlet_list.hpp"
#include "support/fixtures.hpp"

using namespace dustagg;

namespace {

std::vector<Vec3> random_points(std::size_t n, const Vec3& L, std::uint64_t seed) {
  RandomGenerator rng(seed, RandomStream::TestCluster);
  std::vector<Vec3> x(n);
  for (auto& p : x) p = {rng.uniform(-0.5, 0.5) * L.x, rng.uniform(-0.5, 0.5) * L.y, rng.uniform(-0.5, 0.5) * L.z};
  return x;
}

}  // namespace

TEST(Box, CrossingAMovingFaceRemapsPositionAndVelocity) {
  const double vb = 0.3;  // face speed [m/s]: L_x grows at 2 vb
  PeriodicBox box({1e-6, 2e-6, 3e-6}, {2 * vb, 0, 0});
  Vec3 x{0.5e-6 + 1e-9, 0.2e-6, -1.5e-6 - 1e-9};
  Vec3 v{1.0, 0.5, -0.5};
  ASSERT_TRUE(box.wrap(x, v));
  EXPECT_DOUBLE_EQ(x.x, 1e-9 - 0.5e-6);  // x -> x - L_x
  EXPECT_DOUBLE_EQ(v.x, 1.0 - 2 * vb);   // v_x -> v_x - 2 v_b
  EXPECT_DOUBLE_EQ(x.z, 1.5e-6 - 1e-9);  // z wraps ...
  EXPECT_DOUBLE_EQ(v.z, -0.5);           // ... without a velocity change
  Vec3 y{-0.5e-6 - 1e-9, 0, 0}, w{-1.0, 0, 0};
  ASSERT_TRUE(box.wrap(y, w));
  EXPECT_DOUBLE_EQ(y.x, 0.5e-6 - 1e-9);
  EXPECT_DOUBLE_EQ(w.x, -1.0 + 2 * vb);
}

TEST(Box, MinimumImageCarriesTheImageVelocity) {
  const double vb = 0.2;
  PeriodicBox box({1e-6, 1e-6, 1e-6}, {2 * vb, 0, 0});
  // i near +x face, j near -x face: the nearest image of j is at +L_x, moving at +2 v_b.
  const ImageVector im = box.minimum_image(Vec3{0.49e-6, 0, 0} - Vec3{-0.49e-6, 0, 0});
  EXPECT_NEAR(im.dr.x, -0.02e-6, 1e-20);
  EXPECT_EQ(im.shift[0], 1);
  const Vec3 dv = box.image_velocity({0.0, 0, 0}, im.shift);
  EXPECT_DOUBLE_EQ(dv.x, -2 * vb);  // i at rest sees the image approach... i.e. v_i - (v_j + 2 v_b)
}

TEST(Box, MonomerCrossingTheFaceInARunIsRemapped) {
  const physics::MaterialInputs ice = physics::ice_preset();
  const double r = ice.radius_m;
  const double L = 20 * r;
  const double vb = 1.0;
  Particles p;
  p.add({0.5 * L - 0.01 * r, 0, 0}, {5.0, 0, 0}, {}, r, ice.density_kg_m3);
  Simulation sim(std::move(p), PeriodicBox({L, L, L}), fixtures::ice_settings());
  sim.set_length_rate({2 * vb, 0, 0});
  int crossed_at = -1;
  for (int s = 0; s < 2000 && crossed_at < 0; ++s) {
    sim.step();
    if (sim.particles().x[0].x < 0) crossed_at = s;
  }
  ASSERT_GE(crossed_at, 0);
  EXPECT_DOUBLE_EQ(sim.particles().v[0].x, 5.0 - 2 * vb);
  EXPECT_TRUE(sim.box().contains(sim.particles().x[0]));
}

// Unlike monomers: with each particle's reach set, the list holds the pairs within their own
// ranges reach_i + reach_j + margin + skin, as the brute-force reference (radii 0.03-0.1 um,
// the cells sized for the largest).
TEST(Neighbors, PairsOwnRangesEqualAllPairsWithinThem) {
  for (const Vec3 L : {Vec3{3e-6, 1.7e-6, 1.1e-6}, Vec3{0.45e-6, 0.45e-6, 0.45e-6}}) {
    PeriodicBox box(L, {0.4, -0.1, 0.0});
    box.advance(2e-7);
    const auto x = random_points(900, box.length(), 11);
    RandomGenerator rng(12, RandomStream::TestCluster);
    std::vector<double> reach(x.size());
    for (double& r : reach) r = 3e-8 + 7e-8 * rng.uniform();
    VerletList list(2.05e-7, 0.2e-7);
    list.set_reach(reach, 0.05e-7);
    list.build(x, box);
    const auto want = all_pairs_within(x, box, reach, 0.25e-7);
    EXPECT_EQ(list.pairs(), want) << "box " << L.x << " " << L.y << " " << L.z;
    EXPECT_LT(want.size(), all_pairs_within(x, box, 2.25e-7).size());  // fewer than within the largest range
  }
  VerletList too_small(1e-7, 1e-8);
  EXPECT_THROW(too_small.set_reach({6e-8, 6e-8}, 0.0), std::invalid_argument);
}

TEST(Neighbors, CellListEqualsAllPairsInADeformedBox) {
  for (const Vec3 L : {Vec3{3e-6, 1.7e-6, 1.1e-6}, Vec3{0.5e-6, 2e-6, 0.7e-6}, Vec3{0.45e-6, 0.45e-6, 0.45e-6}}) {
    PeriodicBox box(L, {0.4, -0.1, 0.0});
    box.advance(2e-7);  // stretched along x, shrunk along y
    const auto x = random_points(900, box.length(), 9);
    VerletList list(2.1e-7, 0.2e-7);
    list.build(x, box);
    EXPECT_EQ(list.pairs(), all_pairs_within(x, box, 2.3e-7)) << "box " << L.x << " " << L.y << " " << L.z;
  }
}

// A clump in a box of many more cells than particles (as a BCCA in its spanning box: here
// 41 per particle, so the grid coarsens to 32 or fewer), built again and again by one list as
// the box shrinks, grows and changes shape (the grid's cells are reused between builds). The
// clump sits on a corner, so its pairs cross faces.
TEST(Neighbors, SparseGridListEqualsAllPairsBuildAfterBuild) {
  VerletList list(2.1e-7, 0.2e-7);
  for (const Vec3 L : {Vec3{6e-6, 5e-6, 7e-6}, Vec3{2e-6, 3e-6, 1.5e-6}, Vec3{9e-6, 4e-6, 6e-6}, Vec3{6e-6, 5e-6, 7e-6}}) {
    PeriodicBox box(L, {0.4, 0.0, -0.2});
    box.advance(1e-7);
    auto x = random_points(400, {1.2e-6, 1.2e-6, 1.2e-6}, 4);
    for (Vec3& p : x) {
      Vec3 v{};
      p += 0.5 * box.length();
      box.wrap(p, v);
    }
    list.build(x, box);
    const auto truth = all_pairs_within(x, box, 2.3e-7);
    EXPECT_GT(truth.size(), 400u);
    EXPECT_EQ(list.pairs(), truth) << "box " << L.x << " " << L.y << " " << L.z;
    std::size_t across = 0;
    for (const auto& pr : truth) across += box.minimum_image(x[pr.i] - x[pr.j]).shift != std::array<int, 3>{0, 0, 0};
    EXPECT_GT(across, 20u);
  }
}

// The list is the same on any number of threads, in both kinds of grid.
TEST(Neighbors, ListIsTheSameOnAnyNumberOfThreads) {
  const PeriodicBox dense_box({3e-6, 1.7e-6, 1.1e-6});
  const PeriodicBox sparse_box({9e-6, 9e-6, 9e-6});
  for (const PeriodicBox& box : {dense_box, sparse_box}) {
    const auto x = random_points(1000, {3e-6, 1.7e-6, 1.1e-6}, 5);
    VerletList one(2.1e-7, 0.2e-7);
    one.build(x, box, 1);
    ASSERT_GT(one.pairs().size(), 500u);
    for (int threads : {2, 3, 7}) {
      VerletList many(2.1e-7, 0.2e-7);
      many.build(x, box, threads);
      EXPECT_EQ(many.pairs(), one.pairs()) << threads << " threads";
    }
  }
}

// Through a run with moving faces, every pair within the cutoff is always in the list.
TEST(Neighbors, ListStaysCompleteWhileTheBoxStretches) {
  Simulation sim = fixtures::jostled_cluster(40, 3.0, 1e7, 0.01, 8, 30.0, false);
  // Move the cluster onto the x and y faces, so that bonds straddle the moving boundary.
  for (auto& x : sim.mutable_particles().x) x += 0.5 * Vec3{sim.box().length().x, sim.box().length().y, 0};
  sim.refresh();
  const auto& x = sim.particles().x;
  ASSERT_TRUE(std::any_of(x.begin(), x.end(), [](const Vec3& p) { return p.x > 0; }));
  ASSERT_TRUE(std::any_of(x.begin(), x.end(), [](const Vec3& p) { return p.x < 0; }));
  sim.set_length_rate({2 * 5.0, 0, 0});  // faces at 5 m/s: rebuilds come often
  const double cutoff = sim.neighbor_list().cutoff();
  std::uint64_t builds0 = sim.neighbor_list().build_count();
  for (int s = 0; s < 3000; ++s) {
    sim.step();
    if (s % 50 != 0) continue;
    const auto truth = all_pairs_within(sim.particles().x, sim.box(), cutoff);
    const auto& have = sim.pairs();
    for (const auto& pr : truth)
      ASSERT_TRUE(std::binary_search(have.begin(), have.end(), pr)) << "missing pair at step " << s;
  }
  EXPECT_GT(sim.neighbor_list().build_count(), builds0);
}
