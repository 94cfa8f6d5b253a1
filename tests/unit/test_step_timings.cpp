// The engine's breakdown of a step's wall-clock time (engine/step_timings.hpp): every step
// is counted, each part is timed where it runs, the parts fit in the time the steps took,
// and the setup's force evaluation is not counted as a step.
#include <gtest/gtest.h>

#include <chrono>

#include <omp.h>

#include "dustagg/engine/simulation.hpp"
#include "support/fixtures.hpp"

using namespace dustagg;

namespace {

// Runs `steps` steps; returns their wall time [s].
double timed_run(Simulation& sim, std::uint64_t steps) {
  const auto start = std::chrono::steady_clock::now();
  sim.run(steps);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

TEST(StepTimings, EveryPartOfEveryStepIsCountedOnce) {
  const int before = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    // 1100 monomers (five blocks of the contact pass): the list is rebuilt within 300 steps.
    Simulation sim = fixtures::stretched_cluster(1100, 23);
    // The setup evaluated the forces once: no step yet, nothing timed.
    EXPECT_EQ(sim.timings().steps, 0u);
    EXPECT_EQ(sim.timings().total_s(), 0.0);
    const std::uint64_t builds_before = sim.neighbor_list().build_count();
    const double wall = timed_run(sim, 300);
    const StepTimings& t = sim.timings();
    EXPECT_EQ(t.steps, 300u) << threads;
    EXPECT_GT(t.contact_pass_s, 0.0) << threads;
    EXPECT_GT(t.drift_s, 0.0) << threads;
    // Rebuilt during the steps: the rebuilds were timed.
    ASSERT_GT(sim.neighbor_list().build_count(), builds_before) << threads;
    EXPECT_GT(t.neighbor_s, 0.0) << threads;
    // The parts lie within the steps' wall time.
    EXPECT_LE(t.total_s(), wall) << threads;
    // One busy time per thread, each within the contact pass, at least one of them nonzero.
    ASSERT_EQ(t.thread_busy_s.size(), static_cast<std::size_t>(threads));
    for (double busy : t.thread_busy_s) {
      EXPECT_GE(busy, 0.0);
      EXPECT_LE(busy, t.contact_pass_s) << threads;
    }
    // Each pass waits for its slowest thread, which is busy no longer than the pass lasts.
    EXPECT_GE(t.slowest_thread_busy_s, t.mean_thread_busy_s()) << threads;
    EXPECT_LE(t.slowest_thread_busy_s, t.contact_pass_s) << threads;
    EXPECT_GE(t.thread_imbalance(), 1.0) << threads;
    if (threads == 1) {
      EXPECT_EQ(t.shared_gather_s, 0.0);  // nothing is shared on one thread
      EXPECT_EQ(t.slowest_thread_busy_s, t.thread_busy_s[0]);
    } else {
      // The two halves of one cluster have pairs across the split, which both threads step
      // (mirror_crossing_pairs): nothing is gathered (the gather's timing: State tests).
      EXPECT_GT(sim.mirrored_pairs(), 0u);
      EXPECT_EQ(t.shared_gather_s, 0.0);
    }
    // The difference of two readings is what the steps between them took.
    const StepTimings first = t;
    sim.run(50);
    const StepTimings d = sim.timings() - first;
    EXPECT_EQ(d.steps, 50u);
    EXPECT_GT(d.contact_pass_s, 0.0);
    EXPECT_LT(d.contact_pass_s, sim.timings().contact_pass_s);
    ASSERT_EQ(d.thread_busy_s.size(), static_cast<std::size_t>(threads));
    EXPECT_LE(d.thread_busy_s[0], sim.timings().thread_busy_s[0]);
  }
  omp_set_num_threads(before);
}
