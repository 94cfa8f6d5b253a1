// Long runs survive: a run killed (SIGKILL) at random steps in every stage and phase, and
// resumed each time with --resume, writes exactly the files of the uninterrupted run; a
// damaged newest checkpoint is passed over for the one before it; a folder of another run
// is refused.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dustagg/core/random.hpp"
#include "dustagg/io/checkpoint.hpp"
#include "dustagg/io/error.hpp"
#include "dustagg/io/state_file.hpp"
#include "dustagg/physics/material.hpp"
#include "support/cli.hpp"
#include "support/tiny_tensile.hpp"

namespace fs = std::filesystem;
using dustagg::fixtures::fresh_dir;
using dustagg::fixtures::run_cli;
using dustagg::fixtures::slurp;
using dustagg::fixtures::killed;

namespace {

// Every stage and phase: relax (steps 1-300), shrink, settle, stretch, dynamics; about 59,000
// steps in all, a checkpoint every 777. The stretch takes its own time step (0.2 t_c, the
// others 0.1), which a resumed stretch must take again and the dynamics after it give back.
const char* kRun = R"([material]
preset = "ice"
[generate]
kind = "bcca"
n = 64
seed = 1
[compress]
target_filling_factor = 0.1
speed_factor = 3.0
relax_steps = 300
settle_steps = 500
average_steps = 200
[stretch]
boundary_speed = 0.5
average_steps = 300
stop_phi_fraction = 0.6
stop_stress_fraction = 0.0
snapshot_phi = [0.08]
dt_tc = 0.2
[dynamics]
steps = 700
[output]
thermo_every = 250
checkpoint_every_steps = 777
)";

const std::vector<std::string> kOutputs = {"stress.csv", "compress.tsv", "thermo.tsv", "compressed.state",
                                           "snapshot_phi0.0800.xyz", "final.state", "final.xyz"};

std::string binary() { return DUSTAGG_BINARY; }

// `dustagg run` with DUSTAGG_KILL_AT_STEP set (0: not set); the exit status as waitpid gives it.
// A resolved config as a dustagg from before `key` existed wrote it: without its lines.
std::string without_key_lines(const std::string& config, const std::string& key) {
  std::string out, line;
  std::istringstream in(config);
  while (std::getline(in, line))
    if (line.rfind(key + " =", 0) != 0) out += line + "\n";
  return out;
}

int run_killed_at(const fs::path& d, std::uint64_t step, bool resume) {
  const std::string cmd = (step ? "DUSTAGG_KILL_AT_STEP=" + std::to_string(step) + " " : std::string()) + binary() +
                          " run " + (d / "run.toml").string() + " -o " + (d / "out").string() +
                          (resume ? " --resume" : "") + " >>" + (d / "log.txt").string() + " 2>&1";
  return std::system(cmd.c_str());
}


void expect_same_outputs(const fs::path& a, const fs::path& b) {
  for (const std::string& f : kOutputs) {
    ASSERT_TRUE(fs::exists(b / f)) << f;
    EXPECT_TRUE(slurp(a / f) == slurp(b / f)) << f << " differs from the uninterrupted run's";
  }
}

}  // namespace

TEST(Resume, KilledAtRandomStepsAndResumedEqualsTheUninterruptedRun) {
  const fs::path ref = fresh_dir("resume_ref"), d = fresh_dir("resume_killed");
  std::ofstream(ref / "run.toml") << kRun;
  std::ofstream(d / "run.toml") << kRun;
  ASSERT_EQ(run_cli("run " + (ref / "run.toml").string() + " -o " + (ref / "out").string()).code, 0);
  const auto summary = nlohmann::json::parse(slurp(ref / "out" / "summary.json"));
  const std::uint64_t total = summary["steps"].get<std::uint64_t>();
  const std::uint64_t compress_end = 300 + summary["compress"]["compress_steps"].get<std::uint64_t>() + 500;
  ASSERT_GT(total, compress_end + 1000);

  // One random step in each of: relax, shrink, settle, stretch (twice), dynamics.
  dustagg::RandomGenerator rng(11, dustagg::RandomStream::TestCluster);
  auto pick = [&](std::uint64_t lo, std::uint64_t hi) { return lo + static_cast<std::uint64_t>(rng.uniform() * static_cast<double>(hi - lo)); };
  const std::uint64_t stretch_end = total - 700;
  std::vector<std::uint64_t> kills = {pick(1, 300),
                                      pick(301, compress_end - 500),
                                      pick(compress_end - 499, compress_end),
                                      pick(compress_end + 1, (compress_end + stretch_end) / 2),
                                      pick((compress_end + stretch_end) / 2, stretch_end),
                                      pick(stretch_end + 1, total)};
  std::sort(kills.begin(), kills.end());
  bool first = true;
  for (std::uint64_t k : kills) {
    const int status = run_killed_at(d, k, !first);
    first = false;
    ASSERT_TRUE(killed(status)) << "kill at step " << k;
    EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));
  }
  ASSERT_EQ(run_killed_at(d, 0, true), 0) << slurp(d / "log.txt");
  expect_same_outputs(ref / "out", d / "out");
  // The summary's stability bounds are those of the stretch's start and end also where the
  // stretch was continued from checkpoints (which keep the start's).
  const auto resumed = nlohmann::json::parse(slurp(d / "out" / "summary.json"));
  for (const char* k : {"omega_max_tc", "stable_dt_tc", "stable_dt_tc_final"}) {
    EXPECT_GT(summary["stretch"][k].get<double>(), 0.0) << k;
    EXPECT_EQ(resumed["stretch"][k].get<double>(), summary["stretch"][k].get<double>()) << k;
  }
  EXPECT_TRUE(dustagg::checkpoint_files((d / "out").string()).empty()) << "a finished run keeps no checkpoints";
  EXPECT_NE(slurp(d / "log.txt").find("resume: continuing the compress stage"), std::string::npos);
  // The last kill falls in the dynamics. It resumes there if a checkpoint (every 777 steps) came
  // between the dynamics' start and the kill; otherwise from the newest checkpoint in the
  // stretch. With this configuration the stretch ends on a checkpoint (step 34188 = 44 x 777)
  // and no checkpoint follows before the kill, so the run resumes at the stretch's last step,
  // whose stress table the stage had already closed (TableWriter::resume takes it back).
  const std::uint64_t kill_in_dynamics = kills.back();
  const std::uint64_t first_checkpoint_after_stretch = (stretch_end / 777 + 1) * 777;
  if (first_checkpoint_after_stretch < kill_in_dynamics)
    EXPECT_NE(slurp(d / "log.txt").find("resume: continuing the dynamics stage"), std::string::npos);
  else
    EXPECT_NE(slurp(d / "log.txt").find("resume: continuing the stretch stage from step " +
                                        std::to_string(stretch_end / 777 * 777)),
              std::string::npos)
        << slurp(d / "log.txt");
}

TEST(Resume, ADamagedNewestCheckpointIsPassedOverForThePreviousOne) {
  const fs::path ref = fresh_dir("resume_ref2"), d = fresh_dir("resume_damaged");
  std::ofstream(ref / "run.toml") << kRun;
  std::ofstream(d / "run.toml") << kRun;
  ASSERT_EQ(run_cli("run " + (ref / "run.toml").string() + " -o " + (ref / "out").string()).code, 0);
  for (const bool truncate : {false, true}) {
    fs::remove_all(d / "out");
    ASSERT_TRUE(killed(run_killed_at(d, 20000, false)));
    const auto files = dustagg::checkpoint_files((d / "out").string());
    ASSERT_EQ(files.size(), 2u);
    {
      std::string text = slurp(files[0]);
      if (truncate) text.resize(text.size() / 2);
      else text[text.size() / 3] ^= 0x01;  // one flipped bit
      std::ofstream(files[0], std::ios::trunc) << text;
    }
    EXPECT_THROW(dustagg::parse_checkpoint(slurp(files[0]), files[0]), dustagg::InputError);
    ASSERT_EQ(run_killed_at(d, 0, true), 0) << slurp(d / "log.txt");
    EXPECT_NE(slurp(d / "log.txt").find(truncate ? "truncated" : "checksum mismatch"), std::string::npos);
    expect_same_outputs(ref / "out", d / "out");
  }
}

TEST(Resume, RefusesAFolderOfAnotherRunAndAnUnfinishedRunWithoutResume) {
  const fs::path d = fresh_dir("resume_other");
  std::ofstream(d / "run.toml") << kRun;
  ASSERT_TRUE(killed(run_killed_at(d, 5000, false)));
  // Without --resume the unfinished run is not silently replaced.
  const auto again = run_cli("run " + (d / "run.toml").string() + " -o " + (d / "out").string(), d);
  EXPECT_NE(again.code, 0);
  EXPECT_NE(again.err.find("pass --resume"), std::string::npos) << again.err;
  // Another configuration cannot resume it.
  std::string other = kRun;
  other.replace(other.find("seed = 1"), 8, "seed = 2");
  std::ofstream(d / "other.toml") << other;
  const auto r = run_cli("run " + (d / "other.toml").string() + " -o " + (d / "out").string() + " --resume", d);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("holds a different run"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("seed"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));
  // A run started by a dustagg that lacked a key (here max_energy_drift) is named as such.
  std::string saved = slurp(d / "out" / "config.toml");
  const std::size_t at = saved.find("max_energy_drift =");
  ASSERT_NE(at, std::string::npos);
  saved.erase(at, saved.find('\n', at) - at + 1);
  std::ofstream(d / "out" / "config.toml", std::ios::trunc) << saved;
  const auto older = run_cli("run " + (d / "run.toml").string() + " -o " + (d / "out").string() + " --resume", d);
  EXPECT_NE(older.code, 0);
  EXPECT_NE(older.err.find("no key \"max_energy_drift\" at all: it was started by an older dustagg"), std::string::npos) << older.err;
}

// SIGTERM in the middle of a stage (here the stretch, whose stress table is open) writes a
// last checkpoint and stops; --resume then finishes the run with the uninterrupted outputs.
TEST(Resume, SigtermMidStageCheckpointsAndResumesExactly) {
  const fs::path ref = fresh_dir("resume_ref3"), d = fresh_dir("resume_sigterm");
  std::ofstream(ref / "run.toml") << kRun;
  std::ofstream(d / "run.toml") << kRun;
  ASSERT_EQ(run_cli("run " + (ref / "run.toml").string() + " -o " + (ref / "out").string()).code, 0);
  const pid_t pid = fork();
  if (pid == 0) {
    freopen((d / "first.txt").c_str(), "w", stdout);
    freopen((d / "first_err.txt").c_str(), "w", stderr);
    execl(DUSTAGG_BINARY, DUSTAGG_BINARY, "run", (d / "run.toml").c_str(), "-o", (d / "out").c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Once the stretch has begun (its table exists), ask the run to stop.
  for (int k = 0; k < 4000 && !fs::exists(d / "out" / "stress.csv.partial"); ++k) usleep(2000);
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  if (fs::exists(d / "out" / "summary.json")) GTEST_SKIP() << "the run finished before the signal arrived";
  EXPECT_NE(WEXITSTATUS(status), 0);
  EXPECT_NE(slurp(d / "first_err.txt").find("stopped by signal 15"), std::string::npos) << slurp(d / "first_err.txt");
  const auto files = dustagg::checkpoint_files((d / "out").string());
  ASSERT_FALSE(files.empty());
  const dustagg::RunCheckpoint c = dustagg::parse_checkpoint(slurp(files[0]), files[0]);
  EXPECT_EQ(c.stage, "stretch");
  EXPECT_EQ(c.table_bytes.count("stress.csv"), 1u);
  ASSERT_TRUE(fs::exists(d / "out" / "interrupted.state"));
  ASSERT_EQ(run_killed_at(d, 0, true), 0) << slurp(d / "log.txt");
  expect_same_outputs(ref / "out", d / "out");
  EXPECT_FALSE(fs::exists(d / "out" / "interrupted.state")) << "a finished run keeps no stale mid-run state";
}

// A run begun without [stretch] extend_phi_fraction (a config resolved before the key
// existed, or the paper's protocol) is the extended run as far as its stretch went: killed
// mid-stretch, it resumes under a config with the key, is killed again while it goes on past
// the old stop, and ends as the extended run from the start; finished with its maximum at the
// stop, it is another run and is refused.
TEST(Resume, ARunBegunWithoutTheStretchExtensionContinuesWithIt) {
  using dustagg::fixtures::with_line;
  const std::string plain =
      with_line(with_line(dustagg::fixtures::kTinyTensile, "stop_phi_fraction = 0.6", "stop_phi_fraction = 0.99"),
                "thermo_every = 100000", "thermo_every = 100\ncheckpoint_every_steps = 100");
  const std::string extended = with_line(plain, "stop_phi_fraction = 0.99", "stop_phi_fraction = 0.99\nextend_phi_fraction = 0.6");
  const fs::path ref = fresh_dir("extension_ref"), d = fresh_dir("extension_resumed"), done = fresh_dir("extension_done");
  std::ofstream(ref / "run.toml") << extended;
  ASSERT_EQ(run_cli("run " + (ref / "run.toml").string() + " -o " + (ref / "out").string()).code, 0);
  const auto summary = nlohmann::json::parse(slurp(ref / "out" / "summary.json"));
  const std::uint64_t stretch_start = summary["steps"].get<std::uint64_t>() - summary["stretch"]["steps"].get<std::uint64_t>();
  ASSERT_GT(summary["stretch"]["steps"].get<std::uint64_t>(), 900u) << "the extension is to be tested past the plain stop (600 steps)";

  // Killed 350 steps into the plain stretch, before its stop, and resumed with the key.
  std::ofstream(d / "run.toml") << plain;
  ASSERT_TRUE(killed(run_killed_at(d, stretch_start + 350, false)));
  EXPECT_EQ(slurp(d / "out" / "config.toml").find("extend_phi_fraction"), std::string::npos);
  std::ofstream(d / "run.toml", std::ios::trunc) << extended;
  // Killed again past the plain stop (600 steps in), while the stretch goes on, and finished
  // from a checkpoint (every 100 steps of the run) also past it.
  ASSERT_GT((stretch_start + 750) / 100 * 100, stretch_start + 600);
  ASSERT_TRUE(killed(run_killed_at(d, stretch_start + 750, true)));
  EXPECT_NE(slurp(d / "log.txt").find("[stretch] extend_phi_fraction existed, which change nothing of it"), std::string::npos) << slurp(d / "log.txt");
  EXPECT_NE(slurp(d / "log.txt").find("going on until the maximum lies"), std::string::npos) << slurp(d / "log.txt");
  ASSERT_EQ(run_killed_at(d, 0, true), 0) << slurp(d / "log.txt");
  EXPECT_NE(slurp(d / "log.txt").find("resume: continuing the stretch stage from step " + std::to_string((stretch_start + 750) / 100 * 100)),
            std::string::npos)
      << slurp(d / "log.txt");
  for (const char* f : {"stress.csv", "final.state", "config.toml"})
    EXPECT_TRUE(slurp(ref / "out" / f) == slurp(d / "out" / f)) << f << " differs from the extended run's";

  // Finished without the key, its maximum at the stop: the extended config is another run.
  std::ofstream(done / "run.toml") << plain;
  ASSERT_EQ(run_killed_at(done, 0, false), 0) << slurp(done / "log.txt");
  ASSERT_TRUE(nlohmann::json::parse(slurp(done / "out" / "summary.json"))["stretch"]["maximum_at_stop"].get<bool>());
  std::ofstream(done / "run.toml", std::ios::trunc) << extended;
  const auto r = run_cli("run " + (done / "run.toml").string() + " -o " + (done / "out").string() + " --resume", done);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("stretches on (extend_phi_fraction): pass --overwrite"), std::string::npos) << r.err;
}

// A run begun before the speed caps existed (a config.toml without max_speed_over_v_break) is
// the same run where the cap lies above every speed its faces took: finished, it is complete;
// where the cap would have slowed its compression or its stretch, it is another run, refused
// with the key and the speeds named.
TEST(Resume, ARunBegunBeforeTheSpeedCapsIsTheSameRunWhereTheyChangeNothing) {
  using dustagg::fixtures::with_line;
  // The tiny run's faces: the compression's up to 3 c_s,eff(0.1) = 6.5 m/s, v_b = 0.2
  // c_s,eff(0.1) = 0.44 m/s; ice's v_break is 5.41 m/s.
  const std::string base = with_line(dustagg::fixtures::kTinyTensile, "boundary_speed = 0.5", "boundary_speed_factor = 0.2");
  auto capped = [&](const std::string& compress_cap, const std::string& stretch_cap) {
    return with_line(with_line(base, "average_steps = 200", "average_steps = 200\nmax_speed_over_v_break = " + compress_cap),
                     "boundary_speed_factor = 0.2", "boundary_speed_factor = 0.2\nmax_speed_over_v_break = " + stretch_cap);
  };
  const fs::path d = fresh_dir("caps_added");
  std::ofstream(d / "run.toml") << capped("2", "2");
  ASSERT_EQ(run_killed_at(d, 0, false), 0) << slurp(d / "log.txt");
  // What a dustagg from before the caps wrote: the same resolved config without them.
  const std::string old_config = without_key_lines(slurp(d / "out" / "config.toml"), "max_speed_over_v_break");
  ASSERT_NE(old_config, slurp(d / "out" / "config.toml"));
  std::ofstream(d / "out" / "config.toml", std::ios::trunc) << old_config;
  ASSERT_EQ(run_killed_at(d, 0, true), 0) << slurp(d / "log.txt");
  EXPECT_NE(slurp(d / "log.txt").find("the run is complete"), std::string::npos) << slurp(d / "log.txt");

  // Caps that bind: 1 v_break = 5.41 m/s under the compression's 6.5, and 0.05 v_break = 0.27
  // m/s under v_b. Each alone makes another run.
  std::ofstream(d / "run.toml", std::ios::trunc) << capped("1", "2");
  EXPECT_NE(run_killed_at(d, 0, true), 0);
  EXPECT_NE(slurp(d / "log.txt").find("[compress] max_speed_over_v_break v_break = 5.41 m/s"), std::string::npos)
      << slurp(d / "log.txt");
  std::ofstream(d / "run.toml", std::ios::trunc) << capped("2", "0.05");
  EXPECT_NE(run_killed_at(d, 0, true), 0);
  EXPECT_NE(slurp(d / "log.txt").find("[stretch] max_speed_over_v_break v_break = 0.27 m/s"), std::string::npos)
      << slurp(d / "log.txt");
  EXPECT_NE(slurp(d / "log.txt").find("pass --overwrite"), std::string::npos);
}

// A run begun before [stretch] stop_stress_floor_Fc existed (no floor) is the same run where
// its stretch's stop by the stress's fall came from a maximum above the floor; where the
// maximum lay below it, the floor would have stretched on: another run, refused. (The tiny
// run's stress is the noise of 32 monomers, 0.02 pull-off forces over its section, under the
// default floor: the floors here are set from its maximum.)
TEST(Resume, ARunBegunBeforeTheStressFloorIsTheSameRunWhereItsMaximumLiesAboveIt) {
  using dustagg::fixtures::with_line;
  const std::string base = with_line(dustagg::fixtures::kTinyTensile, "stop_stress_fraction = 0.0",
                                     "stop_stress_fraction = 0.9\nstop_windows_below = 1");
  auto with_floor = [&](double floor_Fc) {
    return with_line(base, "stop_windows_below = 1", "stop_windows_below = 1\nstop_stress_floor_Fc = " + std::to_string(floor_Fc));
  };
  const fs::path d = fresh_dir("floor_added");
  std::ofstream(d / "run.toml") << with_floor(0.0);
  ASSERT_EQ(run_killed_at(d, 0, false), 0) << slurp(d / "log.txt");
  const auto summary = nlohmann::json::parse(slurp(d / "out" / "summary.json"));
  ASSERT_EQ(summary["stretch"]["stop_reason"].get<std::string>(), "stress stayed below stop_stress_fraction * maximum");
  // The maximum in pull-off forces over the section (the final state's y-z faces).
  const dustagg::SimulationState final_state = dustagg::read_state_file((d / "out" / "final.state").string());
  const double F_c = dustagg::physics::derive_pair_constants(dustagg::physics::ice_preset(), dustagg::physics::ice_preset()).F_c;
  const double peak_Fc = summary["tensile_strength_Pa"].get<double>() * final_state.box_length.y * final_state.box_length.z / F_c;
  ASSERT_GT(peak_Fc, 0.0);
  // What a dustagg from before the floor wrote: the same resolved config without the key.
  const std::string old_config = without_key_lines(slurp(d / "out" / "config.toml"), "stop_stress_floor_Fc");
  ASSERT_NE(old_config, slurp(d / "out" / "config.toml"));
  // A floor under its maximum: the run is complete.
  std::ofstream(d / "out" / "config.toml", std::ios::trunc) << old_config;
  std::ofstream(d / "run.toml", std::ios::trunc) << with_floor(0.5 * peak_Fc);
  ASSERT_EQ(run_killed_at(d, 0, true), 0) << slurp(d / "log.txt");
  EXPECT_NE(slurp(d / "log.txt").find("the run is complete"), std::string::npos) << slurp(d / "log.txt");
  // A floor over it: another run.
  std::ofstream(d / "out" / "config.toml", std::ios::trunc) << old_config;
  std::ofstream(d / "run.toml", std::ios::trunc) << with_floor(2.0 * peak_Fc);
  EXPECT_NE(run_killed_at(d, 0, true), 0);
  EXPECT_NE(slurp(d / "log.txt").find("a maximum below stop_stress_floor_Fc"), std::string::npos) << slurp(d / "log.txt");
  EXPECT_NE(slurp(d / "log.txt").find("pass --overwrite"), std::string::npos);
}
