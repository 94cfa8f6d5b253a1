// Where a simulation's steps spend their wall-clock time, by part of the step (the breakdown
// LAMMPS prints after a run as Pair / Neigh / Modify / Other), and how evenly the threads
// share the contact pass. Accumulated over the steps one Simulation object takes in this
// process (a run resumed from a checkpoint counts its own steps only). A step reads the clock
// three times on one thread (four when it rebuilds the list; two more per thread on several),
// at about 40 ns a reading on a virtualised x86 clock. Timings never change a result.
#pragma once

#include <cstdint>
#include <vector>

namespace dustagg {

struct StepTimings {
  std::uint64_t steps = 0;
  std::uint64_t steps_after_own_drift = 0;  // steps whose threads went from their drift to the pass without a barrier
  double drift_s = 0.0;          // half kick, drift, remap at the faces, the displacement test
  double neighbor_s = 0.0;       // neighbour-list rebuilds, with the contact table's carry-over
  double contact_pass_s = 0.0;   // every pair: contacts stepped, formed, broken; forces, energies, virial; the closing half kick
  double shared_gather_s = 0.0;  // the monomers that two threads' pairs touch, summed from their slots (0 on one thread)
  // Per thread: seconds spent on its own pairs in the contact pass.
  std::vector<double> thread_busy_s;
  // Each pass lasts as long as its slowest thread: the sum over passes of the longest busy
  // time. Against the mean of thread_busy_s it is the threads' load imbalance (their waits
  // at the pass's end); what contact_pass_s holds beyond it is the start and end of the
  // threads' team and the reductions.
  double slowest_thread_busy_s = 0.0;

  double total_s() const { return drift_s + neighbor_s + contact_pass_s + shared_gather_s; }
  // What a stretch of wall_s seconds spent outside the steps' parts: output, checks, the
  // protocol's own work.
  double other_s(double wall_s) const { return wall_s > total_s() ? wall_s - total_s() : 0.0; }
  double mean_thread_busy_s() const {
    double sum = 0.0;
    for (double s : thread_busy_s) sum += s;
    return thread_busy_s.empty() ? 0.0 : sum / static_cast<double>(thread_busy_s.size());
  }
  // slowest_thread_busy_s over the mean busy time: 1 when every pass splits evenly; 0 when
  // nothing was timed.
  double thread_imbalance() const {
    const double mean = mean_thread_busy_s();
    return mean > 0.0 ? slowest_thread_busy_s / mean : 0.0;
  }

  // What was spent between two readings (later - earlier).
  friend StepTimings operator-(const StepTimings& later, const StepTimings& earlier) {
    StepTimings d = later;
    d.steps -= earlier.steps;
    d.steps_after_own_drift -= earlier.steps_after_own_drift;
    d.drift_s -= earlier.drift_s;
    d.neighbor_s -= earlier.neighbor_s;
    d.contact_pass_s -= earlier.contact_pass_s;
    d.shared_gather_s -= earlier.shared_gather_s;
    d.slowest_thread_busy_s -= earlier.slowest_thread_busy_s;
    for (std::size_t t = 0; t < d.thread_busy_s.size() && t < earlier.thread_busy_s.size(); ++t)
      d.thread_busy_s[t] -= earlier.thread_busy_s[t];
    return d;
  }
};

// For benchmarks (Simulation::time_thread_phases): when each thread of a step reached each
// part of it, in seconds after the step began, summed over the steps whose threads went from
// their own drift to the pass (the look-ahead's steps; the others are not counted). Divided
// by `steps`, the timeline of a mean step: what a thread waits for, and how long the step's
// serial set-up and the team's start and end take. Five clock readings per thread and three
// per step.
struct alignas(64) ThreadPhases {  // one thread's, a cache line of its own
  double entered_s = 0.0;       // inside the step's parallel region
  double halo_written_s = 0.0;  // its halo entries written and flagged
  double drifted_s = 0.0;       // its monomers kicked, drifted and remapped
  double halo_read_s = 0.0;     // the other threads' halo entries ready (their flags seen)
  double passed_s = 0.0;        // its share of the contact pass done
};
struct StepTimeline {
  std::uint64_t steps = 0;
  std::vector<ThreadPhases> threads;
  double requested_s = 0.0;  // the serial set-up done, the parallel region asked for
  double joined_s = 0.0;     // the parallel region ended
  double done_s = 0.0;    // the step returned
};

}  // namespace dustagg
