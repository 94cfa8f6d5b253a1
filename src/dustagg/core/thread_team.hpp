// A team of threads that lives from one parallel part of a step to the next: the calling
// thread is member 0, the others are workers that wait between parts by spinning on one
// counter (then, after a while without work, asleep in the kernel). Starting a part costs
// the workers one cache line from the caller's core, ending it one line back: 0.9 us with
// the two cores on different dies, where an OpenMP parallel region (libgomp) takes 2.9 us
// (bench/sync_costs.cpp, docs/performance.md), several per cent of a step of 4096 monomers.
//
//   ThreadTeam::shared().run(threads, [&](int member, int size) { ... barrier(); ... });
//
// One team serves the whole program (ThreadTeam::shared(), as OpenMP has one pool), so that
// the workers of one simulation never wait beside another's. While one caller runs a part,
// another caller's run() (another thread of the program, or a part that calls run() again)
// gets a team of one: its body runs on its own thread alone (size 1), which every part of
// the engine handles (each splits its work over the team it gets).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <type_traits>
#include <vector>

namespace dustagg {

class ThreadTeam {
 public:
  ThreadTeam() = default;
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;
  ~ThreadTeam();

  // The program's team.
  static ThreadTeam& shared();

  // Runs body(member, size) on `threads` threads (member 0 on the caller) and returns when
  // every member has returned. threads <= 1, or the team busy: the body on the caller alone.
  template <class Body>
  void run(int threads, Body&& body) {
    if (threads <= 1 || busy_.exchange(true, std::memory_order_acquire)) {
      run_alone(body);
      return;
    }
    using F = std::remove_reference_t<Body>;
    auto call = [](void* b, int member, int size) { (*static_cast<F*>(b))(member, size); };
    run_erased(threads, call, const_cast<void*>(static_cast<const void*>(&body)));
  }

  // Inside a part: every member waits here until all have arrived. Elsewhere (a body run
  // alone) it returns at once.
  void barrier();

  // The workers started: one less than the largest team run so far.
  int workers() const { return static_cast<int>(threads_.size()); }

 private:
  using Call = void (*)(void*, int, int);
  template <class Body>
  void run_alone(Body& body);
  void run_erased(int threads, Call call, void* body);
  void start_workers(int count);
  void stop_workers();

  struct alignas(64) Done {  // one worker's last finished part, a cache line of its own
    std::atomic<std::uint64_t> part{0};
  };
  // What the caller publishes before it advances part_ (read by the workers after it).
  Call call_ = nullptr;
  void* body_ = nullptr;
  int size_ = 1;
  std::atomic<bool> busy_{false};                    // a caller is running a part
  alignas(64) std::atomic<std::uint64_t> part_{0};  // the part the workers are to run
  std::atomic<int> sleeping_{0};                     // workers asleep on part_
  std::atomic<bool> stop_{false};
  alignas(64) std::atomic<int> arrived_{0};            // members at the barrier
  std::atomic<std::uint64_t> barrier_passed_{0};       // barriers passed so far
  std::unique_ptr<Done[]> done_;
  std::vector<std::thread> threads_;
};

namespace detail {
// The team whose part this thread is running (its barrier is theirs), or none.
inline thread_local const ThreadTeam* current_team = nullptr;
}  // namespace detail

template <class Body>
void ThreadTeam::run_alone(Body& body) {
  const ThreadTeam* outer = detail::current_team;
  detail::current_team = nullptr;  // a barrier in this body is no barrier of a team's part
  try {
    body(0, 1);
  } catch (...) {
    detail::current_team = outer;
    throw;
  }
  detail::current_team = outer;
}

}  // namespace dustagg
