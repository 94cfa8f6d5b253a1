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

// The timeline of the parts of each thread's step (Simulation::time_thread_phases): counted in
// the steps whose passes follow each thread's own drift, in the order a step runs them, and
// without a bit of difference to the steps it times.
TEST(StepTimings, TheTimelineOfEachThreadIsInOrderAndChangesNoBit) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(2);
  Simulation timed = fixtures::stretched_cluster(1100, 23);
  Simulation plain = fixtures::stretched_cluster(1100, 23);
  timed.time_thread_phases(true);
  const double wall = timed_run(timed, 300);
  plain.run(300);
  const StepTimeline& line = timed.timeline();
  EXPECT_GT(line.steps, 200u);  // most steps take the look-ahead's path
  EXPECT_LE(line.steps, 300u);
  EXPECT_EQ(line.steps, timed.timings().steps_after_own_drift);
  ASSERT_EQ(line.threads.size(), 2u);
  for (const ThreadPhases& p : line.threads) {
    EXPECT_GT(p.entered_s, 0.0);
    EXPECT_LE(p.entered_s, p.halo_written_s);
    EXPECT_LE(p.halo_written_s, p.drifted_s);
    EXPECT_LE(p.drifted_s, p.halo_read_s);
    EXPECT_LE(p.halo_read_s, p.passed_s);
    EXPECT_LE(p.passed_s, line.joined_s);
  }
  EXPECT_LE(line.joined_s, line.done_s);
  EXPECT_LE(line.done_s, wall);
  for (std::size_t i = 0; i < plain.particles().size(); ++i) {
    ASSERT_EQ(timed.particles().x[i].x, plain.particles().x[i].x) << i;
    ASSERT_EQ(timed.particles().v[i].y, plain.particles().v[i].y) << i;
  }
  EXPECT_EQ(timed.total_energy(), plain.total_energy());
  // Off again: cleared, and the steps after it are not counted.
  timed.time_thread_phases(false);
  timed.run(20);
  EXPECT_EQ(timed.timeline().steps, 0u);
  omp_set_num_threads(before);
}
