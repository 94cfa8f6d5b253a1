// The time for a cache line to go from one thread of a team of two to the other and back:
// what every datum one thread writes and the other reads costs at least. A virtual machine's
// two vCPUs may sit on one die (about 0.1 us) or on two (0.3-0.5 us), and can move between
// the two within minutes (docs/performance.md, "Two threads"). Used by bench/sync_costs.cpp
// and bench/interleaved_ab.cpp.
#pragma once

#include <atomic>
#include <omp.h>

#include "dustagg/core/thread_team.hpp"
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace dustagg::bench {

// What a waiting thread does between two looks at a flag.
inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

// The mean round trip over `repeats` exchanges through one atomic [us]; needs a team of two.
inline double line_round_trip_us(int repeats) {
  alignas(64) static std::atomic<int> token{0};
  token.store(0);
  double t0 = 0.0, t1 = 0.0;
  ThreadTeam& team = ThreadTeam::shared();  // the engine's own team (core/thread_team.hpp)
  team.run(2, [&](int me, int) {
    team.barrier();
    if (me == 0) t0 = omp_get_wtime();
    for (int r = 0; r < repeats; ++r) {
      // Thread 0 writes the odd values, thread 1 the even ones: each waits for the other's.
      const int mine = 2 * r + 1 + me;
      while (token.load(std::memory_order_acquire) != mine - 1) relax();
      token.store(mine, std::memory_order_release);
    }
    if (me == 0) {
      while (token.load(std::memory_order_acquire) != 2 * repeats) relax();
      t1 = omp_get_wtime();
    }
  });
  return (t1 - t0) / repeats * 1e6;
}

}  // namespace dustagg::bench
