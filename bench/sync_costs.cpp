// What two threads pay to meet on this machine, the costs behind the two-thread speed-up of
// a step (docs/performance.md, "Two threads"): a part of the engine's thread team
// (core/thread_team.hpp) started and ended (a step runs one), its barrier, the same with
// OpenMP (a parallel region and its barrier, which the engine used before), a barrier that
// only spins, and the round trip of one cache line between the two threads (what every
// datum that one thread writes and the other reads costs at least).
//
//   build/bench/dustagg_sync [REPEATS=200000]
//
// Prints the median of three measurements of each, in microseconds.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <omp.h>
#include <thread>
#include <vector>

#include "dustagg/core/thread_team.hpp"
#include "line_round_trip.hpp"

namespace {

using dustagg::bench::line_round_trip_us;
using dustagg::bench::relax;

// Two threads meet when both have arrived; the last to arrive starts the next generation.
class SpinBarrier {
 public:
  void wait() {
    const int generation = generation_.load(std::memory_order_relaxed);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) == 1) {
      arrived_.store(0, std::memory_order_relaxed);
      generation_.store(generation + 1, std::memory_order_release);
    } else {
      while (generation_.load(std::memory_order_acquire) == generation) relax();
    }
  }

 private:
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<int> generation_{0};
};

double median_of_three(double (*measure)(int), int repeats) {
  std::vector<double> t;
  for (int k = 0; k < 3; ++k) t.push_back(measure(repeats));
  std::sort(t.begin(), t.end());
  return t[1];
}

double team_part_us(int repeats) {
  volatile int sink = 0;
  dustagg::ThreadTeam& team = dustagg::ThreadTeam::shared();
  const double t0 = omp_get_wtime();
  for (int r = 0; r < repeats; ++r) team.run(2, [&](int member, int) { sink = sink + member; });
  return (omp_get_wtime() - t0) / repeats * 1e6;
}

double team_barrier_us(int repeats) {
  double t0 = 0.0, t1 = 0.0;
  dustagg::ThreadTeam& team = dustagg::ThreadTeam::shared();
  team.run(2, [&](int member, int) {
    team.barrier();
    if (member == 0) t0 = omp_get_wtime();
    for (int r = 0; r < repeats; ++r) team.barrier();
    if (member == 0) t1 = omp_get_wtime();
  });
  return (t1 - t0) / repeats * 1e6;
}

double region_us(int repeats) {
  volatile int sink = 0;
  const double t0 = omp_get_wtime();
  for (int r = 0; r < repeats; ++r) {
#pragma omp parallel num_threads(2)
    sink = sink + omp_get_thread_num();
  }
  return (omp_get_wtime() - t0) / repeats * 1e6;
}

double omp_barrier_us(int repeats) {
  double t0 = 0.0, t1 = 0.0;
#pragma omp parallel num_threads(2)
  {
#pragma omp barrier
#pragma omp single
    t0 = omp_get_wtime();  // (its own barrier at the end)
    for (int r = 0; r < repeats; ++r) {
#pragma omp barrier
    }
#pragma omp single
    t1 = omp_get_wtime();
  }
  return (t1 - t0) / repeats * 1e6;
}

double spin_barrier_us(int repeats) {
  SpinBarrier barrier;
  double t0 = 0.0, t1 = 0.0;
#pragma omp parallel num_threads(2)
  {
#pragma omp barrier
#pragma omp single
    t0 = omp_get_wtime();
    for (int r = 0; r < repeats; ++r) barrier.wait();
#pragma omp single
    t1 = omp_get_wtime();
  }
  return (t1 - t0) / repeats * 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 200000;
  if (repeats <= 0) {
    std::fprintf(stderr, "usage: dustagg_sync [REPEATS=200000] (a positive integer)\n");
    return 2;
  }
  if (omp_get_num_procs() < 2) {  // the spinning waits would then wait for a thread that cannot run
    std::fprintf(stderr, "dustagg_sync: needs two CPUs (this machine has %d)\n", omp_get_num_procs());
    return 2;
  }
  int team = 0;
#pragma omp parallel num_threads(2)
#pragma omp single
  team = omp_get_num_threads();
  if (team != 2) {
    std::fprintf(stderr, "dustagg_sync: needs a team of two threads (got %d)\n", team);
    return 2;
  }
  std::printf("two threads, medians of 3 x %d:\n", repeats);
  // (OpenMP's idle worker spins for some milliseconds after a region: let it go to sleep
  // before the team's measurements, which it would otherwise compete with for a CPU.)
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::printf("  a part of the engine's thread team started and ended: %.2f us\n", median_of_three(team_part_us, repeats));
  std::printf("  the team's barrier: %.2f us\n", median_of_three(team_barrier_us, repeats));
  std::printf("  an OpenMP parallel region started and ended: %.2f us\n", median_of_three(region_us, repeats));
  std::printf("  an OpenMP barrier: %.2f us\n", median_of_three(omp_barrier_us, repeats));
  std::printf("  a spinning barrier: %.2f us\n", median_of_three(spin_barrier_us, repeats));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::printf("  a cache line there and back between the threads: %.3f us\n", median_of_three(line_round_trip_us, repeats));
  return 0;
}
