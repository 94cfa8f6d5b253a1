#include "dustagg/core/thread_team.hpp"

#include <chrono>
#include <exception>

namespace dustagg {
namespace {

// A short wait, then the CPU given up: where another job shares it, the thread waited for
// may be waiting for this one's CPU.
inline void spin_or_yield(int& spins) {
  if (++spins < 4096) {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  } else {
    std::this_thread::yield();
  }
}

// How long a worker spins for the next part before it sleeps: longer than the gaps between
// the parts of a run's steps (a step of 16384 monomers on two threads is about 0.3 ms), short
// enough not to hold a core for long that another thread of the program needs (the wake-up
// from sleep costs tens of us).
constexpr auto kSpinBeforeSleep = std::chrono::microseconds(200);

}  // namespace

ThreadTeam& ThreadTeam::shared() {
  static ThreadTeam team;
  return team;
}

ThreadTeam::~ThreadTeam() { stop_workers(); }

void ThreadTeam::stop_workers() {
  if (threads_.empty()) return;
  stop_.store(true, std::memory_order_seq_cst);
  part_.fetch_add(1, std::memory_order_seq_cst);
  part_.notify_all();
  for (std::thread& t : threads_) t.join();
  threads_.clear();
  stop_.store(false, std::memory_order_seq_cst);
}

void ThreadTeam::start_workers(int count) {
  stop_workers();  // a larger team: the old workers go, new ones come
  const std::uint64_t now = part_.load(std::memory_order_relaxed);
  done_ = std::make_unique<Done[]>(static_cast<std::size_t>(count));
  for (int w = 0; w < count; ++w) done_[static_cast<std::size_t>(w)].part.store(now, std::memory_order_relaxed);
  for (int w = 0; w < count; ++w) threads_.emplace_back([this, w, now] {
    std::uint64_t seen = now;
    const int member = w + 1;
    detail::current_team = this;
    for (;;) {
      // The next part: spin on the counter, then sleep on it.
      std::uint64_t part;
      int spins = 0;
      auto since = std::chrono::steady_clock::now();
      while ((part = part_.load(std::memory_order_acquire)) == seen) {
        spin_or_yield(spins);  // (yields after a while: the caller may be waiting for this CPU)
        if ((spins & 255) != 0) continue;
        if (std::chrono::steady_clock::now() - since < kSpinBeforeSleep) continue;
        sleeping_.fetch_add(1, std::memory_order_seq_cst);
        part_.wait(seen, std::memory_order_seq_cst);
        sleeping_.fetch_sub(1, std::memory_order_seq_cst);
        since = std::chrono::steady_clock::now();
      }
      seen = part;
      if (stop_.load(std::memory_order_acquire)) return;
      if (member < size_) call_(body_, member, size_);
      done_[static_cast<std::size_t>(w)].part.store(part, std::memory_order_release);
    }
  });
}

void ThreadTeam::run_erased(int threads, Call call, void* body) {
  if (threads - 1 > workers()) {
    try {
      start_workers(threads - 1);
    } catch (...) {  // no threads to be had: the team stays usable, this part fails
      busy_.store(false, std::memory_order_release);
      throw;
    }
  }
  call_ = call;
  body_ = body;
  size_ = threads;
  const std::uint64_t part = part_.load(std::memory_order_relaxed) + 1;
  part_.store(part, std::memory_order_seq_cst);
  if (sleeping_.load(std::memory_order_seq_cst) > 0) part_.notify_all();
  const ThreadTeam* outer = detail::current_team;
  detail::current_team = this;
  std::exception_ptr error;
  try {
    call(body, 0, threads);
  } catch (...) {
    error = std::current_exception();  // thrown on, once the workers are done with the part
  }
  detail::current_team = outer;
  for (int w = 0; w < workers(); ++w) {
    int spins = 0;
    while (done_[static_cast<std::size_t>(w)].part.load(std::memory_order_acquire) != part) spin_or_yield(spins);
  }
  busy_.store(false, std::memory_order_release);
  if (error) std::rethrow_exception(error);
}

void ThreadTeam::barrier() {
  if (detail::current_team != this) return;  // a body run alone
  const std::uint64_t passed = barrier_passed_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == size_) {
    arrived_.store(0, std::memory_order_relaxed);
    barrier_passed_.store(passed + 1, std::memory_order_release);
    return;
  }
  int spins = 0;
  while (barrier_passed_.load(std::memory_order_acquire) == passed) spin_or_yield(spins);
}

}  // namespace dustagg
