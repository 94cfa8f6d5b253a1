// The engine's thread team (core/thread_team.hpp): every member runs each part once, the
// barrier holds every member until all have arrived, a caller that finds the team busy (or
// calls it from inside a part) runs alone, an exception on the caller comes out after the
// workers are done, and a worker that fell asleep between parts wakes for the next one.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "dustagg/core/thread_team.hpp"

using namespace dustagg;

namespace {

// The size of the team that the next part gets (the caller's member reads it).
int size_of_a_part(ThreadTeam& team) {
  int size_seen = 0;
  team.run(2, [&](int member, int size) {
    if (member == 0) size_seen = size;
  });
  return size_seen;
}

}  // namespace

TEST(ThreadTeam, EveryMemberRunsEachPartOnceOnItsOwnThread) {
  ThreadTeam team;
  for (int threads : {1, 2, 3, 2}) {
    std::vector<int> runs(static_cast<std::size_t>(threads), 0);
    std::vector<std::thread::id> ids(static_cast<std::size_t>(threads));
    int size_seen = 0;
    team.run(threads, [&](int member, int size) {
      ++runs[static_cast<std::size_t>(member)];
      ids[static_cast<std::size_t>(member)] = std::this_thread::get_id();
      if (member == 0) size_seen = size;
    });
    EXPECT_EQ(size_seen, threads);
    for (int m = 0; m < threads; ++m) EXPECT_EQ(runs[static_cast<std::size_t>(m)], 1) << threads << " threads, member " << m;
    EXPECT_EQ(ids[0], std::this_thread::get_id());  // the caller is member 0
    for (int a = 0; a < threads; ++a)
      for (int b = a + 1; b < threads; ++b) EXPECT_NE(ids[static_cast<std::size_t>(a)], ids[static_cast<std::size_t>(b)]);
  }
  EXPECT_EQ(team.workers(), 2);
}

TEST(ThreadTeam, TheBarrierHoldsEveryMemberUntilAllHaveArrived) {
  ThreadTeam team;
  constexpr int kRounds = 2000;
  for (int threads : {2, 3}) {
    std::atomic<int> arrived{0};
    std::atomic<int> early{0};  // a member that passed a barrier before all had arrived at it
    team.run(threads, [&](int, int size) {
      for (int r = 1; r <= kRounds; ++r) {
        arrived.fetch_add(1);
        team.barrier();
        if (arrived.load() < r * size) early.fetch_add(1);
        team.barrier();  // nobody arrives at round r + 1 before every member has checked round r
      }
    });
    EXPECT_EQ(early.load(), 0) << threads << " threads";
    EXPECT_EQ(arrived.load(), kRounds * threads);
  }
}

TEST(ThreadTeam, ACallerThatFindsTheTeamBusyRunsAlone) {
  ThreadTeam team;
  std::atomic<bool> inside{false}, release{false};
  int outer_size = 0, nested_size = 0, other_size = 0;
  std::thread other;
  team.run(2, [&](int member, int size) {
    if (member != 0) return;
    outer_size = size;
    // A part that calls run() again: that body runs on this thread alone, and its barrier
    // is no barrier of the team's (the other member is not in it).
    team.run(2, [&](int, int s) {
      nested_size = s;
      team.barrier();
    });
    // Another thread of the program meanwhile: alone too.
    inside = true;
    other = std::thread([&] {
      team.run(2, [&](int, int s) {
        other_size = s;
        team.barrier();
      });
      release = true;
    });
    while (!release.load()) std::this_thread::yield();
  });
  other.join();
  EXPECT_TRUE(inside.load());
  EXPECT_EQ(outer_size, 2);
  EXPECT_EQ(nested_size, 1);
  EXPECT_EQ(other_size, 1);
  EXPECT_EQ(size_of_a_part(team), 2);  // the team is free again
}

TEST(ThreadTeam, AnExceptionOfTheCallerComesOutOnceTheWorkersAreDone) {
  ThreadTeam team;
  std::atomic<int> worker_done{0};
  EXPECT_THROW(team.run(2,
                        [&](int member, int) {
                          if (member == 0) throw std::runtime_error("part failed");
                          std::this_thread::sleep_for(std::chrono::milliseconds(20));
                          worker_done = 1;
                        }),
               std::runtime_error);
  EXPECT_EQ(worker_done.load(), 1);
  EXPECT_EQ(size_of_a_part(team), 2);
}

TEST(ThreadTeam, AWorkerAsleepBetweenPartsWakesForTheNext) {
  ThreadTeam team;
  std::atomic<int> runs{0};
  for (int part = 0; part < 5; ++part) {
    team.run(2, [&](int, int) { runs.fetch_add(1); });
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // well past the workers' spin
  }
  EXPECT_EQ(runs.load(), 10);
}
