// An A/B timing of two engine variants that a virtual machine's noise does not swamp.
// Alternating whole runs of two binaries can scatter by 20-30% per pair there: the machine's speed
// drifts over seconds to minutes, and two binaries also differ in code and data alignment.
// Here the benchmark aggregate steps in short turns (a few ms each) that alternate between the
// two variants, so a drift of the machine's speed hits both alike; two copies of the
// simulation swap variants between pairs of turns, which cancels what their different
// memory addresses do to the speed.
//
//   build/bench/dustagg_ab N VARIANT [TURNS=400] [STEPS_PER_TURN=20]
//
// VARIANT (A against B): "none" (the same settings twice: the method's own bias), "threads"
// (1 thread against 2), "scaling" (below), "balance" (2 threads, the even split against the
// balancer's), "region" (2 threads, two parallel regions a step against one), "halo" (2
// threads, other threads' monomers read in place and the shared ones gathered by an even
// split, against the halo copy and the owners' gather), "ahead" (2 threads, the barrier
// between the drift and the pass in every step, against the pass after each thread's own
// drift where the look-ahead allows it), "mirror" (2 threads, the crossing pairs stepped by the
// earlier thread alone, their forces on the later thread's monomers gathered from slots,
// against both threads stepping them, each for its own monomer), "stream" (2 threads, the halo
// written with ordinary stores against streaming ones), "batch"
// (batch_contact_pass off against on), "prefetch" (the second monomers' prefetch never
// against always; the other variants use the default), "timeline" (below). None of
// these changes a result (the program checks that both copies end on the same bits). Prints
// both speeds, the speed ratio B/A (the geometric mean of the two copies' medians of the
// per-pair ratios) with the quartiles, and the ratio of the total times. The aggregate
// (bench/data/aggN.xyz from bench/make_aggregates.sh, or DUSTAGG_BENCH_DATA) in Morton order,
// stretched along x, its stress evaluated every step as the stretch does.
//
// "scaling" sets two threads against what this machine gives two jobs that share nothing. Each
// round steps each copy alone on one thread, then each on two threads, then both copies at
// once, each on one thread of its own (two independent runs, on the two cores). The first is
// the one-thread speed, the second the two-thread speed; the third, as the combined speed of
// the two copies over the one-thread speed, is the machine's own two-core ratio at that
// moment: on a virtual machine it can vary from about 1.5 to 2.0 within minutes, and so does
// what two threads can give. Prints the medians of the
// per-round ratios: two threads over one, the machine's two-core ratio, and their quotient,
// the share of the machine's two cores that two threads turn into speed. Every run on two
// threads also prints how long a cache line takes between the two threads and back, before
// and after: what decides how much the lines the threads share cost.
//
// "timeline" steps the aggregate TURNS x STEPS_PER_TURN steps on two threads with the clock
// read at each part of each thread's step (Simulation::time_thread_phases), then as many on one
// thread, and prints the mean step's timeline: when each thread entered the step's region,
// had written its halo entries, had drifted, had the other's halo entries, had done its pass;
// when the region ended and the step returned; beside the one-thread step. Then every step of
// both runs (the neighbour rebuilds and the steps with a barrier too) by part, as StepTimings
// books them: on two threads "drift" runs to the first thread's pass and so holds the halo
// entries and the wait for the others'; "pass" holds the region's end and the reductions.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <omp.h>
#include <string>
#include <tuple>
#include <vector>

#include "benchmark_aggregate.hpp"
#include "line_round_trip.hpp"

using namespace dustagg;

namespace {

struct Variant {
  int threads = 1;
  bool batch = true;
  std::size_t prefetch_from = EngineTuning{}.prefetch_second_monomers_from;  // the default
  bool balance = EngineTuning{}.balance_threads;
  bool one_region = EngineTuning{}.one_region_per_step;
  bool halo = EngineTuning{}.halo_copy;
  bool owner_gathers = EngineTuning{}.owner_gathers;
  bool after_own_drift = EngineTuning{}.pass_after_own_drift;
  bool mirrors = EngineTuning{}.mirror_crossing_pairs;
  bool streaming = EngineTuning{}.halo_streaming_stores;
  int id = 0;  // 0: A, 1: B
};

// The threads' split each variant's balanced turns ended with: its next balanced turn goes
// on from there, whichever copy runs it (both step the same trajectory), so that two
// variants which balance towards different splits do not undo each other's (turns without
// the balancer run the even split).
std::vector<double> balanced_split[2];

Simulation load(int n, const SimulationSettings& s) {
  const std::string path = bench::aggregate_path(n);
  ParticleFile f;
  try {
    f = read_extxyz(path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dustagg_ab: cannot read the aggregate %s (bash bench/make_aggregates.sh makes N = 4096 and "
                 "16384; DUSTAGG_BENCH_DATA names another folder): %s\n", path.c_str(), e.what());
    std::exit(2);
  }
  Simulation sim(bench::aggregate_particles(f, s, true), PeriodicBox(f.box_length), s);
  sim.set_length_rate({0.1, 0.0, 0.0});  // faces at 0.05 m/s, as bench/compare_lammps.sh stretches
  return sim;
}

double seconds_for(Simulation& sim, int steps, const Variant& v) {
  omp_set_num_threads(v.threads);
  sim.set_result_neutral_options(v.batch, v.prefetch_from, v.balance, v.one_region, v.halo, v.owner_gathers, v.after_own_drift,
                                 v.mirrors, v.streaming);
  sim.set_thread_shares(v.balance ? balanced_split[v.id] : std::vector<double>{});
  const auto t0 = std::chrono::steady_clock::now();
  double sink = 0.0;
  for (int k = 0; k < steps; ++k) {
    sim.step();
    sink += sim.stress()[0];  // the stretch records P_x every step
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (v.balance) balanced_split[v.id] = sim.thread_shares();
  return sink == sink ? seconds : -seconds;  // (keeps the stress from being optimised away)
}

// Both copies at once, each on one thread of its own (two jobs that share nothing but the
// machine): the seconds until both are done.
double seconds_for_both_alone(Simulation (&sims)[2], int steps, const Variant& one_thread) {
  const auto t0 = std::chrono::steady_clock::now();
  double sink = 0.0;
  double part[2] = {0.0, 0.0};
  // The engine's own team, so that no other team's workers wait beside it.
  ThreadTeam::shared().run(2, [&](int c, int) { part[c] = seconds_for(sims[c], steps, one_thread); });  // sets this thread's own count to 1
  sink = part[0] + part[1];
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sink > 0.0 ? seconds : -seconds;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// The two copies must end on the same bits: no variant may change a result.
int check_same_trajectory(const Simulation& a, const Simulation& b) {
  const Particles& p0 = a.particles();
  const Particles& p1 = b.particles();
  if (std::memcmp(p0.x.data(), p1.x.data(), p0.x.size() * sizeof(Vec3)) != 0 ||
      std::memcmp(p0.v.data(), p1.v.data(), p0.v.size() * sizeof(Vec3)) != 0) {
    std::printf("the copies' trajectories differ: a variant changed a result\n");
    return 1;
  }
  return 0;
}

int check_same_trajectory(const Simulation (&sims)[2]) { return check_same_trajectory(sims[0], sims[1]); }

// A cache line's round trip between the two threads [ns]: the median of 20 rounds of 2000
// exchanges (bench/line_round_trip.hpp).
double line_round_trip_ns() {
  std::vector<double> rounds;
  for (int r = 0; r < 20; ++r) rounds.push_back(1e3 * bench::line_round_trip_us(2000));
  std::sort(rounds.begin(), rounds.end());
  return rounds[rounds.size() / 2];
}

// The "scaling" rounds (top of the file). The one-thread copies (`sims`) and the two-thread
// ones (`teams`) are separate, so that neither changes its thread count: a run keeps its
// count, and each change assigns the threads' monomers again (O(N + pairs), 15 us at N =
// 4096), which a run never pays. Every copy steps 2 turns a round (the two-thread copies
// two turns of "pairs", timed as one on average), so all four stay on the same trajectory.
int report_scaling(Simulation (&sims)[2], Simulation (&teams)[2], int n, int rounds, int steps, const Variant& one,
                   const Variant& two) {
  const double round_trip_before = line_round_trip_ns();
  std::vector<double> threads_ratio, machine_ratio, share;
  double total_one = 0.0, total_two = 0.0, total_both = 0.0;
  for (int r = 0; r < rounds; ++r) {
    // The order within a round turns over every round, so that no kind always follows another.
    double t_one = 0.0, t_two = 0.0, t_both = 0.0;
    auto singles = [&] { for (int c = 0; c < 2; ++c) t_one += seconds_for(sims[c], steps, one); };
    auto pairs = [&] { for (int c = 0; c < 2; ++c) t_two += 0.5 * seconds_for(teams[c], steps, two); };
    if (r % 2 == 0) { singles(); pairs(); t_both = seconds_for_both_alone(sims, steps, one); pairs(); }
    else { pairs(); t_both = seconds_for_both_alone(sims, steps, one); pairs(); singles(); }
    total_one += t_one;
    total_two += t_two;
    total_both += t_both;
    threads_ratio.push_back(t_one / t_two);           // both over the same 2 x steps
    machine_ratio.push_back(t_one / t_both);          // 2 x steps alone against 2 x steps at once
    share.push_back(threads_ratio.back() / machine_ratio.back());
  }
  const double ps = 2.0 * static_cast<double>(n) * steps * rounds;
  std::printf("N = %d, scaling, %d rounds of %d steps per copy and kind\n", n, rounds, steps);
  std::printf("one thread: %.3e particle-steps/s, two threads: %.3e, two independent one-thread runs at once: %.3e together\n",
              ps / total_one, ps / total_two, ps / total_both);
  std::printf("two threads / one thread: %.3f (quartiles %.3f-%.3f)\n", quantile(threads_ratio, 0.5),
              quantile(threads_ratio, 0.25), quantile(threads_ratio, 0.75));
  std::printf("the machine's two-core ratio (two independent runs at once / one alone): %.3f (quartiles %.3f-%.3f)\n",
              quantile(machine_ratio, 0.5), quantile(machine_ratio, 0.25), quantile(machine_ratio, 0.75));
  std::printf("share of the machine's two cores that two threads give: %.3f (quartiles %.3f-%.3f)\n", quantile(share, 0.5),
              quantile(share, 0.25), quantile(share, 0.75));
  std::printf("a cache line between the two threads and back: %.0f ns before, %.0f ns after\n", round_trip_before,
              line_round_trip_ns());
  return check_same_trajectory(sims) | check_same_trajectory(teams) | check_same_trajectory(sims[0], teams[0]);
}

int report_timeline(Simulation& sim, int n, int turns, int steps, const Variant& one, const Variant& two) {
  const double round_trip_before = line_round_trip_ns();
  sim.time_thread_phases(true);
  const StepTimings before_two = sim.timings();
  double two_s = 0.0;
  for (int t = 0; t < turns; ++t) two_s += seconds_for(sim, steps, two);
  const StepTimings parts_two = sim.timings() - before_two;
  const StepTimeline timeline = sim.timeline();
  sim.time_thread_phases(false);
  const StepTimings before_one = sim.timings();
  double one_s = 0.0;
  for (int t = 0; t < turns; ++t) one_s += seconds_for(sim, steps, one);
  const StepTimings parts_one = sim.timings() - before_one;
  const double one_step_us = 1e6 * one_s / (static_cast<double>(turns) * steps);
  if (timeline.steps == 0) {
    std::printf("timeline: no step took the pass after each thread's own drift\n");
    return 1;
  }
  const double per = 1e6 / static_cast<double>(timeline.steps);
  std::printf("N = %d, timeline of a mean two-thread step (%llu of %d steps), in us after the step began\n", n,
              static_cast<unsigned long long>(timeline.steps), turns * steps);
  std::printf("serial set-up done, region asked for %.2f\n", timeline.requested_s * per);
  std::printf("%-8s %10s %14s %10s %14s %10s\n", "thread", "entered", "halo written", "drifted", "halo of others", "passed");
  for (std::size_t t = 0; t < timeline.threads.size(); ++t) {
    const ThreadPhases& p = timeline.threads[t];
    std::printf("%-8zu %10.2f %14.2f %10.2f %14.2f %10.2f\n", t, p.entered_s * per, p.halo_written_s * per, p.drifted_s * per,
                p.halo_read_s * per, p.passed_s * per);
  }
  std::printf("region ended %.2f, step done %.2f; one thread's step %.2f (half of it %.2f)\n", timeline.joined_s * per,
              timeline.done_s * per, one_step_us, 0.5 * one_step_us);
  // Every step, the neighbour rebuilds and the steps that took a barrier included, by part.
  const double all = 1e6 / (static_cast<double>(turns) * steps);
  std::printf("every step, per step in us:  %8s %8s %10s %8s %8s %8s\n", "step", "drift", "neighbour", "pass", "gather", "other");
  for (const auto& [name, parts, wall_s] : {std::tuple{"two threads", parts_two, two_s}, std::tuple{"one thread", parts_one, one_s}})
    std::printf("%-28s %8.2f %8.2f %10.2f %8.2f %8.2f %8.2f\n", name, wall_s * all, parts.drift_s * all, parts.neighbor_s * all,
                parts.contact_pass_s * all, parts.shared_gather_s * all, parts.other_s(wall_s) * all);
  std::printf("a cache line between the two threads and back: %.0f ns before, %.0f ns after\n", round_trip_before,
              line_round_trip_ns());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: dustagg_ab N none|threads|scaling|timeline|balance|region|halo|ahead|mirror|stream|batch|prefetch [TURNS=400] [STEPS_PER_TURN=20]\n");
    return 2;
  }
  const int n = std::atoi(argv[1]);
  const std::string variant = argv[2];
  const int turns = argc > 3 ? std::atoi(argv[3]) : 400;
  const int steps = argc > 4 ? std::atoi(argv[4]) : 20;
  if (n <= 0 || turns <= 0 || steps <= 0) {
    std::fprintf(stderr, "dustagg_ab: N, TURNS and STEPS_PER_TURN must be positive integers\n");
    return 2;
  }
  Variant a, b;
  b.id = 1;
  const bool scaling = variant == "scaling", timeline = variant == "timeline";
  if (variant == "threads" || scaling || timeline) {
    b.threads = 2;
  } else if (variant == "batch") {
    a.batch = false;
  } else if (variant == "balance") {
    a.threads = b.threads = 2;
    a.balance = false;
  } else if (variant == "region") {
    a.threads = b.threads = 2;
    a.one_region = false;
    b.one_region = true;
  } else if (variant == "halo") {
    a.threads = b.threads = 2;
    a.halo = a.owner_gathers = false;
  } else if (variant == "ahead") {
    a.threads = b.threads = 2;
    a.after_own_drift = false;
  } else if (variant == "mirror") {
    a.threads = b.threads = 2;
    a.mirrors = false;
    b.mirrors = true;
  } else if (variant == "stream") {
    a.threads = b.threads = 2;
    a.streaming = false;
    b.streaming = true;
  } else if (variant == "prefetch") {
    a.prefetch_from = std::numeric_limits<std::size_t>::max();
    b.prefetch_from = 0;
  } else if (variant != "none") {
    std::fprintf(stderr, "dustagg_ab: unknown variant '%s' (allowed: none, threads, scaling, timeline, balance, region, halo, ahead, mirror, stream, batch, prefetch)\n", variant.c_str());
    return 2;
  }
  SimulationSettings s = bench::aggregate_settings();
  s.tuning.min_particles_per_thread = 1;  // two threads at any N
  // Two copies of the simulation step the same trajectory, so a turn of each covers the same
  // steps (with the same neighbour rebuilds). They swap variants from one pair of turns to the
  // next: the two copies' arrays lie at different addresses, which by itself moves the speed
  // by a few per cent, and the swap cancels that.
  Simulation sims[2] = {load(n, s), load(n, s)};
  for (int c = 0; c < 2; ++c) seconds_for(sims[c], 200, a);  // past the first snap-in transient

  if (scaling) {
    Simulation teams[2] = {sims[0], sims[1]};  // the two-thread copies, at the same state
    return report_scaling(sims, teams, n, turns, steps, a, b);
  }
  if (timeline) return report_timeline(sims[0], n, turns, steps, a, b);

  const bool two_threads = a.threads == 2 || b.threads == 2;
  const double round_trip_before = two_threads ? line_round_trip_ns() : 0.0;
  std::vector<double> ratio[2];  // speed B / speed A per pair of turns, by which copy ran A
  double total_a = 0.0, total_b = 0.0;
  for (int t = 0; t < turns; ++t) {
    const int copy_a = t % 2;  // the copy that runs A in this pair
    // Which variant goes first alternates too, so that neither always follows the other.
    const bool a_first = (t / 2) % 2 == 0;
    double ta, tb;
    if (a_first) {
      ta = seconds_for(sims[copy_a], steps, a);
      tb = seconds_for(sims[1 - copy_a], steps, b);
    } else {
      tb = seconds_for(sims[1 - copy_a], steps, b);
      ta = seconds_for(sims[copy_a], steps, a);
    }
    total_a += ta;
    total_b += tb;
    ratio[copy_a].push_back(ta / tb);
  }
  const double ps = static_cast<double>(n) * steps * turns;
  const double m0 = quantile(ratio[0], 0.5), m1 = quantile(ratio[1], 0.5);
  std::vector<double> all = ratio[0];
  all.insert(all.end(), ratio[1].begin(), ratio[1].end());
  std::printf("N = %d, variant %s, %d turn pairs of %d steps\n", n, variant.c_str(), turns, steps);
  std::printf("A: %.3e particle-steps/s, B: %.3e\n", ps / total_a, ps / total_b);
  std::printf("speed B / A: %.3f (geometric mean of the two copies' medians, %.3f and %.3f; quartiles of all "
              "pairs %.3f-%.3f), total times %.3f\n",
              std::sqrt(m0 * m1), m0, m1, quantile(all, 0.25), quantile(all, 0.75), total_a / total_b);
  if (two_threads)
    std::printf("a cache line between the two threads and back: %.0f ns before, %.0f ns after\n", round_trip_before,
                line_round_trip_ns());
  if (variant == "mirror") {  // one more step of B for each copy (the same trajectory), for its ownership
    for (Simulation& sim : sims) seconds_for(sim, 1, b);
    std::printf("crossing pairs stepped by both threads: %zu of the list's %zu\n", sims[0].mirrored_pairs(),
                sims[0].neighbor_list().pairs().size());
  }
  return check_same_trajectory(sims);
}
