// Saved states round-trip bit for bit, and a run continued from one equals the
// uninterrupted run bit for bit.
#include <gtest/gtest.h>

#include <cstring>

#include <omp.h>

#include "dustagg/io/error.hpp"
#include "dustagg/io/state_file.hpp"
#include "support/fixtures.hpp"
#include "support/same_bits.hpp"

using namespace dustagg;
using dustagg::fixtures::expect_identical;
using dustagg::fixtures::same_bits;

namespace {

// A busy system: every mechanism, a stretching box with monomers crossing the moving face.
// min_particles_per_thread: 1 lets two threads share even these 30 monomers.
Simulation busy_system(std::size_t min_particles_per_thread = 1024) {
  Simulation cluster = fixtures::jostled_cluster(30, 2.0, 8e6, 0.01, 12, 30.0, false);
  SimulationSettings st = cluster.settings();
  st.tuning.min_particles_per_thread = min_particles_per_thread;
  Simulation sim(cluster.particles(), cluster.box(), st);
  for (auto& x : sim.mutable_particles().x) x.x += 0.5 * sim.box().length().x;
  sim.refresh();
  sim.set_length_rate({0.6, -0.2, 0.0});
  return sim;
}

}  // namespace

TEST(State, FileRoundTripsBitForBit) {
  Simulation sim = busy_system();
  sim.run(500);
  const SimulationState s = sim.capture();
  ASSERT_GT(s.contacts.size(), 0u);
  expect_identical(s, parse_state(format_state(s), "mem.state"));
}

TEST(State, ContinuedRunEqualsTheUninterruptedRun) {
  Simulation whole = busy_system();
  whole.run(3000);

  Simulation first = busy_system();
  first.run(1300);
  const std::string saved = format_state(first.capture());
  Simulation second(parse_state(saved, "mem.state"), first.settings());
  second.run(1700);

  ASSERT_GT(whole.ledger().rolling, 0.0);
  expect_identical(whole.capture(), second.capture());
  EXPECT_TRUE(same_bits(whole.total_energy(), second.total_energy()));
}

TEST(State, TruncatedOrCorruptedFilesAreRejected) {
  Simulation sim = busy_system();
  sim.run(10);
  const std::string text = format_state(sim.capture());
  auto message = [](const std::string& t) {
    try { parse_state(t, "s.state"); } catch (const InputError& e) { return std::string(e.what()); }
    return std::string();
  };
  EXPECT_NE(message(text.substr(0, text.size() / 2)).find("truncated"), std::string::npos);
  std::string flipped = text;
  flipped[text.size() / 3] = flipped[text.size() / 3] == '1' ? '2' : '1';
  EXPECT_NE(message(flipped).find("checksum mismatch"), std::string::npos);
  EXPECT_NE(message("").find("no checksum"), std::string::npos);
}

// The same run on 1 and 2 threads gives bit-identical output.
TEST(State, ResultsDoNotDependOnTheThreadCount) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  Simulation one = busy_system(1);
  one.run(1500);
  omp_set_num_threads(2);
  Simulation two = busy_system(1);
  two.run(1500);
  omp_set_num_threads(before);
  expect_identical(one.capture(), two.capture());
  EXPECT_TRUE(same_bits(one.total_energy(), two.total_energy()));
  EXPECT_TRUE(same_bits(one.stress()[0], two.stress()[0]));
  // Several blocks of pairs, so that the threads split the contact pass between them.
  auto large = [] { return fixtures::stretched_cluster(700, 21); };
  omp_set_num_threads(1);
  Simulation large_one = large();
  large_one.run(300);
  for (int threads : {2, 3}) {  // 3 blocks of 256: split 1 + 2 and 1 + 1 + 1
    omp_set_num_threads(threads);
    Simulation large_many = large();
    large_many.run(300);
    omp_set_num_threads(before);
    expect_identical(large_one.capture(), large_many.capture());
    EXPECT_TRUE(same_bits(large_one.elastic_energy(), large_many.elastic_energy())) << threads;
    for (int c = 0; c < 6; ++c) EXPECT_TRUE(same_bits(large_one.pair_virial()[c], large_many.pair_virial()[c])) << c;
  }
}

// The neighbour skin changes when the list is rebuilt, never a result: fixed skins of 0.05
// and 0.3 radii and the adaptive one (EngineTuning::adaptive_skin) give the same bits. The
// adaptive skin grows where the list runs out within a few steps (monomers jostled at up to
// 20 m/s, the box compressed at 40 m/s along each axis) and shrinks towards half the first one where it lasts (monomers at rest, the box stretched
// at 0.2 m/s).
TEST(State, TheSkinChangesNoResultAndFollowsHowLongTheListLasts) {
  auto run = [](double skin, bool adaptive, Vec3 rate, int steps, double speed_factor = 1.0) {
    Simulation c = fixtures::stretched_cluster(700, 21);
    SimulationSettings st = c.settings();
    st.tuning.skin_over_radius = skin;
    st.tuning.adaptive_skin = adaptive;
    Particles p = c.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.v[i] = p.v[i] * speed_factor;
      p.omega[i] = p.omega[i] * speed_factor;
    }
    Simulation sim(p, c.box(), st);
    sim.set_length_rate(rate);
    sim.run(steps);
    return sim;
  };
  const Vec3 stretch{0.4, 0.0, -0.2};
  const Simulation fixed = run(0.1, false, stretch, 600);
  const Simulation tight = run(0.05, false, stretch, 600);
  const Simulation wide = run(0.3, false, stretch, 600);
  const Simulation adaptive = run(0.1, true, stretch, 600);
  EXPECT_GT(tight.neighbor_list().build_count(), wide.neighbor_list().build_count());
  for (const Simulation* s : {&tight, &wide, &adaptive}) {
    expect_identical(fixed.capture(), s->capture());
    EXPECT_TRUE(same_bits(fixed.elastic_energy(), s->elastic_energy()));
    for (int c = 0; c < 6; ++c) EXPECT_TRUE(same_bits(fixed.pair_virial()[c], s->pair_virial()[c])) << c;
  }
  const double r = fixed.particles().radius[0];
  EXPECT_DOUBLE_EQ(fixed.neighbor_list().skin(), 0.1 * r);
  const Simulation fast = run(0.1, true, {-40.0, -40.0, -40.0}, 400, 10.0);
  expect_identical(run(0.1, false, {-40.0, -40.0, -40.0}, 400, 10.0).capture(), fast.capture());
  ASSERT_GT(fast.neighbor_list().build_count(), 10u);
  EXPECT_GT(fast.neighbor_list().skin(), 0.25 * r);
  EXPECT_LE(fast.neighbor_list().skin(), 0.4 * r * (1.0 + 1e-12));
  const Simulation resting = run(0.1, true, {0.2, 0.0, 0.0}, 3000, 0.0);
  ASSERT_GT(resting.neighbor_list().build_count(), 5u);
  EXPECT_LT(resting.neighbor_list().skin(), 0.1 * r);
  EXPECT_GE(resting.neighbor_list().skin(), 0.05 * r * (1.0 - 1e-12));
}

// A step whose displacements the step before bounds within the skin runs each thread's pass
// right after its own drift, the halo entries written ahead of the drift; the stress read
// every step (as a stretch reads it), the box's faces moving and monomers crossing them. The same bits as one thread
// and as the barrier in every step, and most steps take that path.
TEST(State, APassRightAfterEachThreadsOwnDriftGivesTheSameBits) {
  const int before = omp_get_max_threads();
  auto run = [](int threads, bool after_own_drift) {
    omp_set_num_threads(threads);
    Simulation sim = fixtures::stretched_cluster(700, 21);
    // Across the faces in x and z, so that monomers, shared ones among them, cross them.
    for (auto& x : sim.mutable_particles().x) x += 0.5 * Vec3{sim.box().length().x, 0, sim.box().length().z};
    sim.refresh();
    sim.set_result_neutral_options(true, EngineTuning{}.prefetch_second_monomers_from, true, true, true, true, after_own_drift);
    double stress_sum = 0.0;
    for (int s = 0; s < 300; ++s) {
      sim.step();
      stress_sum += sim.stress()[0];
    }
    return std::pair{std::move(sim), stress_sum};
  };
  auto [one, one_stress] = run(1, true);
  EXPECT_EQ(one.timings().steps_after_own_drift, 0u);  // one thread has no barrier to skip
  for (int threads : {2, 3}) {
    for (bool after_own_drift : {false, true}) {
      auto [many, many_stress] = run(threads, after_own_drift);
      expect_identical(one.capture(), many.capture());
      EXPECT_TRUE(same_bits(one_stress, many_stress)) << threads;
      if (after_own_drift)
        EXPECT_GT(many.timings().steps_after_own_drift, 200u) << threads << " threads";
      else
        EXPECT_EQ(many.timings().steps_after_own_drift, 0u);
    }
  }
  omp_set_num_threads(before);
  ASSERT_GT(one.neighbor_list().build_count(), 1u);  // the look-ahead also meets a rebuilt list
}

// How the threads split the pairs never changes a result: splits imposed in turn every few
// steps, from even to all on one thread, give the one-thread run's bits; and the balancer,
// whose split follows the clock, does too, with the step's parts in one parallel region (the
// default) and in two, and with the other threads' monomers read in place, not from the halo.
TEST(State, ResultsDoNotDependOnHowTheThreadsSplitThePairs) {
  const int before = omp_get_max_threads();
  auto make = [](bool balance) { return fixtures::stretched_cluster(1100, 23, balance); };
  omp_set_num_threads(1);
  Simulation one = make(false);
  one.run(400);
  ASSERT_GT(one.neighbor_list().build_count(), 1u);  // the splits also meet a rebuilt list
  const std::vector<std::vector<double>> two_way = {{0.9, 0.1}, {0.0, 1.0}, {0.3, 0.7}, {1.0, 0.0}, {}, {0.6, 0.4}};
  const std::vector<std::vector<double>> three_way = {{0.1, 0.1, 0.8}, {0.0, 0.5, 0.5}, {0.7, 0.3, 0.0}, {}, {0.2, 0.6, 0.2}};
  for (int threads : {2, 3}) {
    omp_set_num_threads(threads);
    Simulation many = make(false);
    const auto& splits = threads == 2 ? two_way : three_way;
    for (int step = 0; step < 400; step += 10) {
      many.set_thread_shares(splits[static_cast<std::size_t>(step / 10) % splits.size()]);
      many.run(10);
    }
    Simulation balanced = make(true);
    balanced.run(400);
    // The step's parts in two parallel regions, not one (settings: one_region_per_step).
    Simulation separate = make(true);
    separate.set_result_neutral_options(EngineTuning{}.batch_contact_pass, EngineTuning{}.prefetch_second_monomers_from,
                                        true, false);
    separate.run(400);
    // Other threads' monomers read in place rather than from the halo, and the shared
    // monomers gathered by an even split rather than by their owners.
    Simulation in_place = make(true);
    in_place.set_result_neutral_options(EngineTuning{}.batch_contact_pass, EngineTuning{}.prefetch_second_monomers_from,
                                        true, true, false, false);
    in_place.run(400);
    // The crossing pairs stepped by the earlier thread alone, their forces on the later
    // thread's monomers gathered from slots, rather than by both threads.
    Simulation slots = make(true);
    slots.set_result_neutral_options(EngineTuning{}.batch_contact_pass, EngineTuning{}.prefetch_second_monomers_from, true,
                                     true, true, true, true, false);
    slots.run(400);
    // The halo written with streaming stores rather than ordinary ones.
    Simulation streamed = make(true);
    streamed.set_result_neutral_options(EngineTuning{}.batch_contact_pass, EngineTuning{}.prefetch_second_monomers_from, true,
                                        true, true, true, true, true, true);
    streamed.run(400);
    EXPECT_GT(balanced.mirrored_pairs(), 0u) << threads;
    EXPECT_EQ(balanced.timings().shared_gather_s, 0.0) << threads;  // nothing left to gather
    EXPECT_EQ(slots.mirrored_pairs(), 0u) << threads;
    EXPECT_GT(slots.timings().shared_gather_s, 0.0) << threads;
    // A thread left without pairs gets work back from the balancer.
    Simulation recovering = make(true);
    recovering.set_thread_shares(splits[1]);  // the first thread has none
    recovering.run(100);
    omp_set_num_threads(before);
    EXPECT_FALSE(balanced.thread_shares().empty()) << "the balancer never moved the split on " << threads << " threads";
    ASSERT_EQ(recovering.thread_shares().size(), static_cast<std::size_t>(threads));
    EXPECT_GT(recovering.thread_shares()[0], 0.1) << threads;
    for (const Simulation* s : {&many, &balanced, &separate, &in_place, &slots, &streamed}) {
      expect_identical(one.capture(), s->capture());
      EXPECT_TRUE(same_bits(one.elastic_energy(), s->elastic_energy())) << threads;
      EXPECT_TRUE(same_bits(one.stress()[0], s->stress()[0])) << threads;
      for (int c = 0; c < 6; ++c) EXPECT_TRUE(same_bits(one.pair_virial()[c], s->pair_virial()[c])) << c;
    }
  }
}

// A stress read every step (as a stretch and a compression read it): on several threads each
// thread then sums its blocks' kinetic tensor inside the step, and every step's stress has
// the one-thread bits: with the crossing pairs mirrored, and with their slots gathered by
// the owners or, the kinetic tensor summed apart, by an even split.
TEST(State, TheStressReadEveryStepIsTheSameOnAnyThreadCount) {
  const int before = omp_get_max_threads();
  auto stresses = [](int threads, bool owner_gathers, bool mirrors) {
    omp_set_num_threads(threads);
    Simulation sim = fixtures::stretched_cluster(1100, 29);
    sim.set_result_neutral_options(EngineTuning{}.batch_contact_pass, EngineTuning{}.prefetch_second_monomers_from, true, true,
                                   true, owner_gathers, EngineTuning{}.pass_after_own_drift, mirrors);
    std::vector<Sym3> out;
    for (int step = 0; step < 300; ++step) {
      sim.step();
      out.push_back(sim.stress());
    }
    return out;
  };
  const std::vector<Sym3> one = stresses(1, true, true);
  for (int threads : {2, 3})
    for (auto [owner_gathers, mirrors] : {std::pair{true, true}, std::pair{true, false}, std::pair{false, false}}) {
      const std::vector<Sym3> many = stresses(threads, owner_gathers, mirrors);
      for (std::size_t k = 0; k < one.size(); ++k)
        for (int c = 0; c < 6; ++c)
          ASSERT_TRUE(same_bits(one[k][c], many[k][c])) << threads << " threads, step " << k << ", component " << c;
    }
  omp_set_num_threads(before);
}

// Several blocks of the contact pass (over 256 monomers), a stretching box and a restart
// in the middle: every sum, not only the trajectory, equals the uninterrupted run's.
TEST(State, LargeSystemContinuesBitForBitIncludingTheSums) {
  auto make = [] {
    Simulation sim = fixtures::jostled_cluster(700, 2.0, 8e6, 0.01, 21, 80.0, false);
    sim.set_length_rate({0.4, 0.0, -0.2});
    return sim;
  };
  Simulation whole = make();
  whole.run(1200);
  Simulation first = make();
  first.run(500);
  Simulation second(parse_state(format_state(first.capture()), "mem.state"), first.settings());
  second.run(700);
  expect_identical(whole.capture(), second.capture());
  EXPECT_TRUE(same_bits(whole.elastic_energy(), second.elastic_energy()));
  for (int c = 0; c < 6; ++c) EXPECT_TRUE(same_bits(whole.pair_virial()[c], second.pair_virial()[c])) << c;
}
