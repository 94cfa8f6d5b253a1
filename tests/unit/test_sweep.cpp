// End to end through the binary: a tiny tensile run writes every file consistently; a
// sweep killed midway resumes without redoing work; shards merge to the unsharded table.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "dustagg/sweep/sweep.hpp"
#include "support/cli.hpp"
#include "support/tiny_tensile.hpp"

namespace fs = std::filesystem;

namespace {

using dustagg::fixtures::slurp;

fs::path sweep_dir(const std::string& name) { return dustagg::fixtures::fresh_dir("sweep_" + name); }

using dustagg::fixtures::kTinyTensile;

// kTinyTensile with its line `line` replaced by `with`, run into the folder out/ of a fresh
// folder `name`: the CLI's result, that run folder, and its summary.json (empty if it failed).
struct TinyRun {
  dustagg::fixtures::CliResult cli;
  fs::path out;
  nlohmann::json summary;
};
TinyRun run_tiny_tensile(const std::string& name, const std::string& line, const std::string& with) {
  const fs::path d = sweep_dir(name);
  std::ofstream(d / "t.toml") << dustagg::fixtures::with_line(kTinyTensile, line, with);
  TinyRun r{dustagg::fixtures::run_cli("run " + (d / "t.toml").string() + " -o " + (d / "out").string(), d), d / "out", {}};
  if (r.cli.code == 0) r.summary = nlohmann::json::parse(slurp(r.out / "summary.json"));
  return r;
}

// The rows of a CSV table of numbers (stress.csv), after its header line, which goes to `header`.
std::vector<std::vector<double>> csv_rows(const std::string& text, std::string& header) {
  std::istringstream csv(text);
  std::getline(csv, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(csv, line);) {
    std::stringstream ss(line);
    rows.emplace_back();
    for (std::string c; std::getline(ss, c, ',');) rows.back().push_back(std::stod(c));
  }
  return rows;
}

int run(const std::string& args) {
  return WEXITSTATUS(std::system((std::string(DUSTAGG_BINARY) + " " + args + " >/dev/null 2>&1").c_str()));
}

void write_sweep(const fs::path& d, const std::string& seeds = "[1, 2, 3]") {
  std::ofstream(d / "tiny.toml") << kTinyTensile;
  std::ofstream(d / "sweep.toml") << "base = \"tiny.toml\"\nseeds = " << seeds
                                  << "\n[grid]\n\"compress.target_filling_factor\" = [0.1, 0.2]\n";
}

}  // namespace

TEST(Tensile, TinyRunWritesEveryFileConsistently) {
  const fs::path d = sweep_dir("tensile");
  std::ofstream(d / "t.toml") << kTinyTensile;
  ASSERT_EQ(run("run " + (d / "t.toml").string() + " -o " + (d / "out").string()), 0);
  for (const char* f : {"config.toml", "thermo.tsv", "initial.xyz", "compress.tsv", "compressed.state", "compressed.xyz",
                        "stress.csv", "snapshot_phi0.0800.xyz", "final.xyz", "final.state", "summary.json"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  const auto s = nlohmann::json::parse(slurp(d / "out" / "summary.json"));
  for (const char* k : {"tensile_strength_Pa", "phi_init", "phi_at_max", "material", "N", "seed", "k_n", "dt_s", "steps", "wall_time_s"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_TRUE(s["stretch"].contains("boundary_speed_m_s"));
  EXPECT_NEAR(s["phi_init"].get<double>(), 0.1, 1e-12);
  // The strength is the largest window of stress.csv, at the phi of that row.
  std::string header;
  double best = -1e300, phi_best = 0, last_phi = 1, lx0 = 0;
  int rows = 0, row_best = -1;
  for (const std::vector<double>& v : csv_rows(slurp(d / "out" / "stress.csv"), header)) {
    if (rows == 0) lx0 = v[2] - 2 * 0.5 * v[1];  // L_x = L_x0 + 2 v_b t, v_b = 0.5 m/s
    if (v[4] > best) { best = v[4]; phi_best = v[3]; row_best = rows; }
    EXPECT_LT(v[3], last_phi);  // phi falls as the box stretches
    last_phi = v[3];
    ++rows;
  }
  EXPECT_EQ(header.substr(0, 45), "step,stretch_time_s,Lx_m,phi,tensile_stress_x");
  EXPECT_GT(rows, 3);
  EXPECT_DOUBLE_EQ(best, s["tensile_strength_Pa"].get<double>());
  EXPECT_DOUBLE_EQ(phi_best, s["phi_at_max"].get<double>());
  EXPECT_LE(last_phi, 0.6 * 0.1 + 0.01);
  EXPECT_EQ(s["stretch"]["window_at_max"].get<int>(), row_best);
  EXPECT_EQ(s["stretch"]["maximum_may_be_unresolved"].get<bool>(), row_best <= 1);
  // The maximum among the last stop_windows_below (paper-2019: 3) windows: a lower bound.
  EXPECT_EQ(s["stretch"]["maximum_at_stop"].get<bool>(), rows - 1 - row_best < 3);
  // The strain at the maximum, and the strain of one window at the start.
  const double phi0 = s["phi_init"].get<double>();
  EXPECT_NEAR(s["stretch"]["strain_at_max"].get<double>(), phi0 / phi_best - 1, 1e-12);
  const double window_strain = 2 * 0.5 * 300 * s["dt_s"].get<double>() / lx0;
  EXPECT_NEAR(s["stretch"]["window_strain"].get<double>(), window_strain, 1e-9 * window_strain);
}

// [stretch] dt_tc: the stretch of a run that compresses at 0.1 t_c and stretches at 0.2 equals,
// byte for byte, the stretch of its compressed state in a run of its own at 0.2 t_c (as
// scripts/dt_check_N1024.sh stretches saved aggregates); the summary gives both steps.
TEST(Tensile, TheStretchsOwnTimeStepEqualsAStretchOfTheCompressedStateAtThatStep) {
  const fs::path d = sweep_dir("stretch_dt");
  std::string whole = kTinyTensile;
  whole.replace(whole.find("[output]"), 8, "dt_tc = 0.2\n[output]");
  std::ofstream(d / "whole.toml") << whole;
  ASSERT_EQ(run("run " + (d / "whole.toml").string() + " -o " + (d / "whole").string()), 0);
  std::string stretch = kTinyTensile;
  stretch = stretch.substr(stretch.find("[stretch]"));
  std::ofstream(d / "stretch.toml") << "protocol = \"paper-2019\"\n[material]\npreset = \"ice\"\n[particles]\nstate = \""
                                    << (d / "whole" / "compressed.state").string()
                                    << "\"\n[integrator]\ndt_tc = 0.2\n" << stretch;
  ASSERT_EQ(run("run " + (d / "stretch.toml").string() + " -o " + (d / "stretch").string()), 0);
  const std::string a = slurp(d / "whole" / "stress.csv");
  EXPECT_GT(a.size(), 200u);
  EXPECT_EQ(a, slurp(d / "stretch" / "stress.csv"));
  const auto s = nlohmann::json::parse(slurp(d / "whole" / "summary.json"));
  EXPECT_DOUBLE_EQ(s["stretch"]["dt_s"].get<double>(), 2.0 * s["dt_s"].get<double>());
  EXPECT_NE(slurp(d / "whole" / "config.toml").find("dt_tc = 0.2"), std::string::npos);
}

// [stretch] average_strain sets the window by strain: average_steps = round(strain L_x0 / (2 v_b dt)).
TEST(Tensile, AWindowGivenAsAStrainSpansThatStrain) {
  const TinyRun r = run_tiny_tensile("window_strain", "average_steps = 300", "average_strain = 0.004");
  ASSERT_EQ(r.cli.code, 0) << r.cli.err;
  const nlohmann::json& s = r.summary;
  std::string header;
  const auto rows = csv_rows(slurp(r.out / "stress.csv"), header);
  ASSERT_FALSE(rows.empty());
  const std::vector<double>& v = rows.front();
  const double dt = s["dt_s"].get<double>(), lx0 = v[2] - 2 * 0.5 * v[1];  // first row: L_x = L_x0 + 2 v_b t
  const auto steps = s["stretch"]["average_steps"].get<std::uint64_t>();
  EXPECT_EQ(steps, static_cast<std::uint64_t>(std::llround(0.004 * lx0 / (2 * 0.5 * dt))));
  EXPECT_NEAR(s["stretch"]["window_strain"].get<double>(), 0.004, 2 * 0.5 * dt / lx0);  // within one step
  EXPECT_EQ(s["stretch"]["average_strain"].get<double>(), 0.004);
  EXPECT_NEAR(v[1], steps * dt, 1e-6 * steps * dt);  // the first window closes after that many steps
  // Both window keys at once are refused, by name.
  const TinyRun both = run_tiny_tensile("window_strain_both", "average_steps = 300", "average_strain = 0.004\naverage_steps = 300");
  EXPECT_NE(both.cli.code, 0);
  EXPECT_NE(both.cli.err.find("[stretch] average_strain and average_steps both set the stress window"), std::string::npos)
      << both.cli.err;
}

// A maximum in the first two windows may lie below the peak (the stress rose and fell within
// about a window): the run says so, on its output and in summary.json.
TEST(Tensile, AMaximumInTheFirstWindowsIsFlagged) {
  // The tiny stretch takes about 42,000 steps: two windows that count, so the maximum is early.
  const TinyRun r = run_tiny_tensile("early_max", "average_steps = 300", "average_steps = 20000");
  ASSERT_EQ(r.cli.code, 0) << r.cli.err;
  ASSERT_LE(r.summary["stretch"]["window_at_max"].get<int>(), 1) << "the stretch got longer: make the windows longer";
  EXPECT_TRUE(r.summary["stretch"]["maximum_may_be_unresolved"].get<bool>());
  EXPECT_NE(r.cli.out.find("stretch: warning: the maximum is in window"), std::string::npos) << r.cli.out;
}

// A stretch that stops (at stop_phi_fraction phi_init) while its stress is still at its
// maximum has a lower bound for its tensile strength: the run says so, on its output and in
// summary.json.
TEST(Tensile, AMaximumAtTheStopIsFlagged) {
  const TinyRun r = run_tiny_tensile("max_at_stop", "stop_phi_fraction = 0.6", "stop_phi_fraction = 0.98");
  ASSERT_EQ(r.cli.code, 0) << r.cli.err;
  EXPECT_TRUE(r.summary["stretch"]["maximum_at_stop"].get<bool>()) << r.summary["stretch"].dump();
  EXPECT_NE(r.cli.out.find("the stress was still at its maximum when the stretch stopped"), std::string::npos) << r.cli.out;
}

// With extend_phi_fraction, a stress still at its maximum at stop_phi_fraction stretches on:
// the stretch is the stopped one's up to its stop, then the longer stretch's, and finds the
// longer stretch's maximum (stress.csv row for row, the strength to the bit). (The 32
// monomers' stress stays under the default stop_stress_floor_Fc, from which an extension goes
// on whatever the maximum does: the floor is off here.)
TEST(Tensile, AStressStillRisingAtTheStopStretchesOnToItsMaximum) {
  const TinyRun stopped = run_tiny_tensile("rising_stopped", "stop_phi_fraction = 0.6", "stop_phi_fraction = 0.99");
  const TinyRun extended = run_tiny_tensile("rising_extended", "stop_phi_fraction = 0.6",
                                            "stop_phi_fraction = 0.99\nextend_phi_fraction = 0.6\nstop_stress_floor_Fc = 0");
  const TinyRun longer = run_tiny_tensile("rising_longer", "stop_phi_fraction = 0.6", "stop_phi_fraction = 0.6");
  for (const TinyRun* r : {&stopped, &extended, &longer}) ASSERT_EQ(r->cli.code, 0) << r->cli.err;
  ASSERT_TRUE(stopped.summary["stretch"]["maximum_at_stop"].get<bool>()) << "the case to test: a maximum at the stop";
  EXPECT_FALSE(extended.summary["stretch"]["maximum_at_stop"].get<bool>()) << extended.summary["stretch"].dump();
  EXPECT_EQ(extended.cli.out.find("the stress was still at its maximum"), std::string::npos) << extended.cli.out;
  EXPECT_NE(extended.cli.out.find("stretch: the stress is still at its maximum at phi = 0.99 phi_init: going on"), std::string::npos)
      << extended.cli.out;
  EXPECT_EQ(extended.summary["tensile_strength_Pa"].get<double>(), longer.summary["tensile_strength_Pa"].get<double>());
  EXPECT_GT(extended.summary["tensile_strength_Pa"].get<double>(), stopped.summary["tensile_strength_Pa"].get<double>());
  const double phi_init = extended.summary["phi_init"].get<double>();
  const double reached = extended.summary["stretch"]["phi_final"].get<double>() / phi_init;
  EXPECT_LT(reached, 0.99);
  EXPECT_GT(reached, 0.6) << "stretched on to the extension's end: the maximum was not found before it";
  std::string h1, h2, h3;
  const auto a = csv_rows(slurp(stopped.out / "stress.csv"), h1), b = csv_rows(slurp(extended.out / "stress.csv"), h2),
             c = csv_rows(slurp(longer.out / "stress.csv"), h3);
  ASSERT_LT(a.size(), b.size());
  ASSERT_LT(b.size(), c.size());
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (k < a.size()) {
      EXPECT_EQ(a[k], b[k]) << "window " << k;
    }
    EXPECT_EQ(b[k], c[k]) << "window " << k;
  }
}

// A point whose stretch stopped with its stress still at its maximum is a lower bound: the
// table counts it and the fit leaves it out (P = 1000 phi^2 at the other three points). One
// says so in its summary; one finished before that flag, and its stress table says it.
TEST(Sweep, AFitLeavesOutThePointsThatHoldALowerBound) {
  const fs::path d = sweep_dir("lower_bound");
  std::ofstream(d / "tiny.toml") << kTinyTensile;
  std::ofstream(d / "sweep.toml") << "base = \"tiny.toml\"\nseeds = [1]\n[grid]\n"
                                     "\"compress.target_filling_factor\" = [0.02, 0.05, 0.1, 0.2, 0.4]\n";
  const dustagg::SweepPlan plan = dustagg::plan_sweep((d / "sweep.toml").string());
  ASSERT_EQ(plan.runs.size(), 5u);
  const double phis[] = {0.02, 0.05, 0.1, 0.2, 0.4};
  for (const dustagg::SweepRun& r : plan.runs) {
    const double phi = phis[r.point];
    const bool bound = r.point <= 1, legacy = r.point == 0;  // far below the law: still rising at the stop
    nlohmann::json stretch{{"window_at_max", 4}};
    if (!legacy) stretch["maximum_at_stop"] = bound;
    nlohmann::json j{{"tensile_strength_Pa", bound ? 0.1 : 1000.0 * phi * phi}, {"phi_at_max", 0.5 * phi},
                     {"phi_init", phi}, {"r0_m", 1e-7}, {"gamma_J_m2", 0.1}, {"stretch", stretch}};
    const fs::path run = d / "out/runs" / r.id;
    fs::create_directories(run);
    std::ofstream(run / "summary.json") << j.dump();
    if (legacy) {  // five windows, the maximum in the last; a stop after 3 windows below
      std::ofstream(run / "stress.csv") << "step,phi\n1,0.02\n2,0.02\n3,0.02\n4,0.02\n5,0.02\n";
      std::ofstream(run / "config.toml") << "[stretch]\nstop_windows_below = 3\n";
    }
  }
  EXPECT_EQ(dustagg::write_sweep_table(plan, (d / "out").string()), 0u);
  std::string header;
  const auto rows = csv_rows(slurp(d / "out/table.csv"), header);
  ASSERT_EQ(header.substr(header.rfind(',') + 1), "lower_bounds");
  ASSERT_EQ(rows.size(), 5u);
  for (const auto& row : rows) EXPECT_EQ(row.back(), row[0] <= 1 ? 1.0 : 0.0) << "point " << row[0];
  const auto fit = nlohmann::json::parse(slurp(d / "out/fit.json"))[0];
  EXPECT_EQ(fit["points"].get<int>(), 3);
  EXPECT_NEAR(fit["beta"].get<double>(), 2.0, 1e-9) << fit.dump();
  EXPECT_NEAR(fit["P0_Pa"].get<double>(), 1000.0, 1e-6) << fit.dump();
  ASSERT_EQ(fit["left_out_phi_init"].size(), 2u);
  EXPECT_DOUBLE_EQ(fit["left_out_phi_init"][0].get<double>(), 0.02);
  EXPECT_DOUBLE_EQ(fit["left_out_phi_init"][1].get<double>(), 0.05);
}

TEST(Sweep, KilledSweepResumesWithoutRedoingWork) {
  const fs::path d = sweep_dir("resume");
  write_sweep(d, "[1, 2, 3, 4]");
  const pid_t pid = fork();
  if (pid == 0) {
    execl(DUSTAGG_BINARY, DUSTAGG_BINARY, "sweep", (d / "sweep.toml").c_str(), "-o", (d / "out").c_str(), "-j", "1",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for the first finished run, then kill the sweep (its current child is orphaned
  // mid-run, as after a crash of the scheduler).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(d / "out/runs/p0_s1/summary.json") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  ASSERT_TRUE(fs::exists(d / "out/runs/p0_s1/summary.json"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let an orphaned run finish or die
  std::map<std::string, fs::file_time_type> done;
  for (const auto& e : fs::directory_iterator(d / "out/runs"))
    if (fs::exists(e.path() / "summary.json")) done[e.path().filename()] = fs::last_write_time(e.path() / "summary.json");
  ASSERT_LT(done.size(), 8u) << "the sweep finished before it was killed: nothing to resume";

  ASSERT_EQ(run("sweep " + (d / "sweep.toml").string() + " -o " + (d / "out").string() + " -j 2"), 0);
  for (const auto& [id, t] : done) EXPECT_EQ(fs::last_write_time(d / "out/runs" / id / "summary.json"), t) << id << " was redone";
  int complete = 0;
  for (const auto& e : fs::directory_iterator(d / "out/runs")) complete += fs::exists(e.path() / "summary.json");
  EXPECT_EQ(complete, 8);
  EXPECT_TRUE(fs::exists(d / "out/table.csv"));
}

// A sweep's program file replaced while it runs (a rebuild, an upgrade): the runs it starts
// afterwards still start, from the sweep's own program, and the sweep completes.
TEST(Sweep, RunsStillStartWhenTheProgramFileIsReplacedMidSweep) {
  const fs::path d = sweep_dir("replaced");
  write_sweep(d, "[1, 2]");
  const fs::path copy = d / "dustagg_copy";
  fs::copy_file(DUSTAGG_BINARY, copy);
  fs::permissions(copy, fs::perms::owner_all);
  const pid_t pid = fork();
  if (pid == 0) {
    freopen((d / "err.txt").c_str(), "w", stderr);
    execl(copy.c_str(), copy.c_str(), "sweep", (d / "sweep.toml").c_str(), "-o", (d / "out").c_str(), "-j", "1",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Once the first run has finished, the program file goes away (as a linker or a package
  // manager removes it before writing the new one); at least two runs are still to start.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(d / "out/runs/p0_s1/summary.json") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  fs::remove(copy);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << slurp(d / "err.txt");
  int complete = 0;
  for (const auto& e : fs::directory_iterator(d / "out/runs")) complete += fs::exists(e.path() / "summary.json");
  EXPECT_EQ(complete, 4);
}

// SIGTERM to the sweep (a scheduler's time limit, Ctrl-C) reaches the running runs, which
// checkpoint and stop; the sweep starts nothing more and exits with 128 + 15; the same command
// then finishes the sweep with the table of a sweep never stopped.
TEST(Sweep, SigtermStopsTheRunsWithCheckpointsAndTheSweepFinishesTheSameTable) {
  const fs::path d = sweep_dir("sigterm"), ref = sweep_dir("sigterm_ref");
  write_sweep(d, "[1, 2, 3, 4]");
  write_sweep(ref, "[1, 2, 3, 4]");
  ASSERT_EQ(run("sweep " + (ref / "sweep.toml").string() + " -o " + (ref / "out").string() + " -j 2"), 0);
  const pid_t pid = fork();
  if (pid == 0) {
    freopen((d / "first.txt").c_str(), "w", stdout);
    freopen((d / "first_err.txt").c_str(), "w", stderr);
    execl(DUSTAGG_BINARY, DUSTAGG_BINARY, "sweep", (d / "sweep.toml").c_str(), "-o", (d / "out").c_str(), "-j", "1",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Once the second run has begun its stretch, ask the sweep to stop.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(d / "out/runs/p0_s2/stress.csv.partial") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << slurp(d / "first_err.txt");
  EXPECT_NE(slurp(d / "first_err.txt").find("sweep stopped by signal 15"), std::string::npos) << slurp(d / "first_err.txt");
  int complete = 0;
  for (const auto& e : fs::directory_iterator(d / "out/runs")) complete += fs::exists(e.path() / "summary.json");
  EXPECT_LT(complete, 8) << "nothing was started after the signal";
  if (!fs::exists(d / "out/runs/p0_s2/summary.json")) {
    EXPECT_NE(slurp(d / "first.txt").find("p0_s2 interrupted"), std::string::npos) << slurp(d / "first.txt");
    bool checkpoint = false;
    for (const auto& e : fs::directory_iterator(d / "out/runs/p0_s2")) checkpoint |= e.path().extension() == ".ckpt";
    EXPECT_TRUE(checkpoint);
  }
  ASSERT_EQ(run("sweep " + (d / "sweep.toml").string() + " -o " + (d / "out").string() + " -j 2"), 0);
  EXPECT_EQ(slurp(d / "out/table.csv"), slurp(ref / "out/table.csv"));
}

TEST(Sweep, ShardsMergeToTheUnshardedTable) {
  const fs::path a = sweep_dir("shards"), b = sweep_dir("whole");
  write_sweep(a);
  write_sweep(b);
  ASSERT_EQ(run("sweep " + (a / "sweep.toml").string() + " -o " + (a / "out").string() + " --shard 1/2"), 0);
  const std::string partial = slurp(a / "out/table.csv");
  ASSERT_EQ(run("sweep " + (a / "sweep.toml").string() + " -o " + (a / "out").string() + " --shard 2/2"), 0);
  ASSERT_EQ(run("sweep " + (b / "sweep.toml").string() + " -o " + (b / "out").string() + " -j 2"), 0);
  EXPECT_NE(partial, slurp(b / "out/table.csv"));
  EXPECT_EQ(slurp(a / "out/table.csv"), slurp(b / "out/table.csv"));
  EXPECT_EQ(slurp(a / "out/fit.json"), slurp(b / "out/fit.json"));
  // --table rebuilds the table from the finished runs alone, running nothing.
  fs::remove(b / "out/table.csv");
  fs::remove(b / "out/fit.json");
  ASSERT_EQ(run("sweep " + (b / "sweep.toml").string() + " -o " + (b / "out").string() + " --table"), 0);
  EXPECT_EQ(slurp(a / "out/table.csv"), slurp(b / "out/table.csv"));
  EXPECT_EQ(slurp(a / "out/fit.json"), slurp(b / "out/fit.json"));
  EXPECT_NE(run("sweep " + (b / "sweep.toml").string() + " -o " + (b / "nowhere").string() + " --table"), 0);
  // The table feeds the strength model.
  EXPECT_EQ(run("model strength --material ice --phi 0.1 --fit " + (b / "out/table.csv").string()), 0);
}

TEST(Sweep, ShardArithmetic) {
  EXPECT_EQ(dustagg::parse_shard("2/5"), (std::pair<int, int>{2, 5}));
  EXPECT_THROW(dustagg::parse_shard("0/5"), std::exception);
  EXPECT_THROW(dustagg::parse_shard("6/5"), std::exception);
  EXPECT_THROW(dustagg::parse_shard("a/b"), std::exception);
  int covered = 0;
  for (std::size_t run = 0; run < 17; ++run)
    for (int k = 1; k <= 4; ++k) covered += dustagg::in_shard(run, {k, 4});
  EXPECT_EQ(covered, 17);  // every run in exactly one shard
}

// [compress] from a saved state (a slow reload, docs/physics.md, "The protocol"): a compressed state shrinks on
// from its own box; a stretched one is refused with the reason.
TEST(Tensile, ASavedStateCompressesFurtherAndAStretchedOneIsRefused) {
  const fs::path d = sweep_dir("recompress");
  std::ofstream(d / "t.toml") << kTinyTensile;
  ASSERT_EQ(run("run " + (d / "t.toml").string() + " -o " + (d / "first").string()), 0);
  auto from_state = [&](const std::string& name, const std::string& state) {
    std::ofstream(d / (name + ".toml")) << "[material]\npreset = \"ice\"\n[particles]\nstate = \"" << state
                                        << "\"\n[compress]\ntarget_filling_factor = 0.15\nspeed_factor = 1.0\n"
                                           "settle_steps = 200\naverage_steps = 200\n";
    return dustagg::fixtures::run_cli("run " + (d / (name + ".toml")).string() + " -o " + (d / name).string(), d);
  };
  const auto again = from_state("again", "first/compressed.state");
  ASSERT_EQ(again.code, 0) << again.err;
  const auto s = nlohmann::json::parse(slurp(d / "again" / "summary.json"));
  EXPECT_NEAR(s["compress"]["phi_init"].get<double>(), 0.15, 1e-12);
  EXPECT_NE(again.out.find("from the saved state's box"), std::string::npos) << again.out;
  const auto stretched = from_state("stretched", "first/final.state");
  EXPECT_NE(stretched.code, 0);
  EXPECT_NE(stretched.err.find("shrinks a cubic box"), std::string::npos) << stretched.err;
  EXPECT_FALSE(fs::exists(d / "stretched" / "summary.json"));
}

// share_compression: one compression per seed to the highest target, snapshots at the others;
// the runs only stretch. The lowest target's aggregate is the one its own compression gives,
// bit for bit, so its strengths equal the unshared sweep's; the other point is there too.
TEST(Sweep, SharedCompressionGivesTheLowestTargetsStrengthExactly) {
  const fs::path a = sweep_dir("unshared"), b = sweep_dir("shared");
  write_sweep(a, "[1, 2]");
  write_sweep(b, "[1, 2]");
  std::ofstream(b / "sweep.toml", std::ios::app) << "share_compression = true\n";
  {  // TOML: a top-level key must come before [grid]
    std::string text = slurp(b / "sweep.toml");
    text.erase(text.find("share_compression = true\n"));
    text = "share_compression = true\n" + text;
    std::ofstream(b / "sweep.toml", std::ios::trunc) << text;
  }
  ASSERT_EQ(run("sweep " + (a / "sweep.toml").string() + " -o " + (a / "out").string() + " -j 2"), 0);
  ASSERT_EQ(run("sweep " + (b / "sweep.toml").string() + " -o " + (b / "out").string() + " -j 2"), 0);
  for (const char* c : {"c0_s1", "c1_s2"}) {
    EXPECT_TRUE(fs::exists(b / "out/compressions" / c / "compressed_phi0.1.state")) << c;
    EXPECT_TRUE(fs::exists(b / "out/compressions" / c / "compressed.state")) << c;
    EXPECT_FALSE(fs::exists(b / "out/compressions" / c / "stress.csv")) << c;
  }
  EXPECT_NE(slurp(b / "out/runs/p0_s1/config.in.toml").find("compressions/c0_s1/compressed_phi0.1.state"), std::string::npos);
  EXPECT_NE(slurp(b / "out/runs/p1_s2/config.in.toml").find("compressions/c1_s2/compressed.state"), std::string::npos);
  auto strengths = [](const fs::path& out, const char* id) {
    const auto j = nlohmann::json::parse(slurp(out / "runs" / id / "summary.json"));
    return j["tensile_strength_Pa"].get<double>();
  };
  for (const char* id : {"p0_s1", "p0_s2"}) EXPECT_EQ(strengths(a / "out", id), strengths(b / "out", id)) << id;
  for (const char* id : {"p1_s1", "p1_s2"}) {
    const double sa = strengths(a / "out", id), sb = strengths(b / "out", id);
    EXPECT_GT(sb, 0.0) << id;
    std::printf("%s: P_max %.6g Pa own compression, %.6g Pa shared\n", id, sa, sb);
  }
  const std::string table = slurp(b / "out/table.csv");
  EXPECT_NE(table.find("\n0,0.10000000000000001,"), std::string::npos) << table;
  EXPECT_NE(table.find("\n1,0.20000000000000001,"), std::string::npos) << table;

  // Every run is complete: the compressions are not needed again, not even their files.
  fs::remove_all(b / "out/compressions");
  ASSERT_EQ(run("sweep " + (b / "sweep.toml").string() + " -o " + (b / "out").string() + " -j 2"), 0);
  EXPECT_FALSE(fs::exists(b / "out/compressions"));
  EXPECT_EQ(slurp(b / "out/table.csv"), table);
}

// With share_compression, a seed's runs start as soon as its compression is done, before the
// next seed's compression: whole seeds finish first, and a sweep stopped midway keeps them.
TEST(Sweep, SharedCompressionRunsASeedsStretchesBeforeTheNextSeedsCompression) {
  const fs::path d = sweep_dir("shared_order");
  write_sweep(d, "[1, 2]");
  std::string text = slurp(d / "sweep.toml");
  std::ofstream(d / "sweep.toml", std::ios::trunc) << "share_compression = true\n" << text;
  const std::string sweep_args = "sweep " + (d / "sweep.toml").string() + " -o " + (d / "out").string();
  // --status lists what is left, and runs nothing.
  const auto before = dustagg::fixtures::run_cli(sweep_args + " --status", d);
  ASSERT_EQ(before.code, 0) << before.err;
  EXPECT_NE(before.out.find("compression c1_s2 to do, needed\n"), std::string::npos) << before.out;
  EXPECT_NE(before.out.find("run p1_s2 to do, from compression c1_s2\n"), std::string::npos) << before.out;
  EXPECT_FALSE(fs::exists(d / "out/runs"));
  const auto swept = dustagg::fixtures::run_cli(sweep_args + " -j 1", d);
  ASSERT_EQ(swept.code, 0) << swept.err;
  std::istringstream in(swept.out);
  std::string line, order;
  while (std::getline(in, line)) {
    const std::size_t f = line.find(" finished");
    if (line.rfind("sweep: ", 0) == 0 && f != std::string::npos) order += line.substr(7, f - 7) + " ";
  }
  EXPECT_EQ(order, "c0_s1 p0_s1 p1_s1 c1_s2 p0_s2 p1_s2 ") << swept.out;
  // Each finished run says how far the sweep is and what it measured.
  EXPECT_NE(swept.out.find("sweep: p0_s1 finished (1/4 runs, P_max "), std::string::npos) << swept.out;
  EXPECT_NE(swept.out.find("sweep: p1_s2 finished (4/4 runs, P_max "), std::string::npos) << swept.out;
  const auto after = dustagg::fixtures::run_cli(sweep_args + " --status", d);
  EXPECT_NE(after.out.find("compression c0_s1 finished, not needed\n"), std::string::npos) << after.out;
  EXPECT_NE(after.out.find("run p0_s2 finished, from compression c1_s2\n"), std::string::npos) << after.out;
}
