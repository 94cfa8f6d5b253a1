// The output folder's rules (run/run_folder.hpp), through the CLI: a run is recognised by its
// content whatever the spelling of its paths, a user's files are never overwritten, a wrong
// resume fails, a finished run is cleaned up, two sweeps share a folder, the summary counts
// the whole run, the energy guard holds across a resume, and bad paths get one clear line.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dustagg/io/error.hpp"
#include "dustagg/run/run_folder.hpp"
#include "support/cli.hpp"

namespace fs = std::filesystem;
using dustagg::fixtures::fresh_dir;
using dustagg::fixtures::run_cli;
using dustagg::fixtures::slurp;
using dustagg::fixtures::killed;

namespace {

// 16 jostled ice monomers (examples/cluster16.xyz), a checkpoint every 5000 steps.
std::string dynamics_config(std::uint64_t steps, const std::string& extra_output = "") {
  return "[particles]\nfile = \"cluster16.xyz\"\n[integrator]\ndamping_kn = 0.0\n[dynamics]\nsteps = " + std::to_string(steps) +
         "\n[output]\nthermo_every = 1000\ncheckpoint_every_steps = 5000\ncheckpoint_every_minutes = 0\n" + extra_output;
}

fs::path folder_with_cluster(const std::string& name, const std::string& config) {
  const fs::path d = fresh_dir(name);
  fs::copy_file(fs::path(DUSTAGG_SOURCE_DIR) / "examples" / "cluster16.xyz", d / "cluster16.xyz");
  std::ofstream(d / "dynck.toml") << config;
  return d;
}

// `cd DIR && [DUSTAGG_KILL_AT_STEP=K] dustagg ARGS`; the status as std::system gives it.
int run_in(const fs::path& dir, const std::string& args, std::uint64_t kill_at = 0, const fs::path& log = "/dev/null") {
  const std::string cmd = "cd " + dir.string() + " && " +
                          (kill_at ? "DUSTAGG_KILL_AT_STEP=" + std::to_string(kill_at) + " " : std::string()) + DUSTAGG_BINARY +
                          " " + args + " >>" + log.string() + " 2>&1";
  return std::system(cmd.c_str());
}
int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }

}  // namespace

// The run is the same run whichever spelling of its config and folder continues it: relative
// from its own directory, absolute or with "./" from another.
TEST(RunFolder, AKilledRunResumesFromAnotherDirectoryWithOtherSpellingsOfItsPaths) {
  const fs::path d = folder_with_cluster("respell", dynamics_config(20000));
  ASSERT_EQ(run_in(d, "run dynck.toml -o ref"), 0);
  ASSERT_TRUE(killed(run_in(d, "run dynck.toml -o pth", 12000)));
  ASSERT_TRUE(killed(run_in("/", "run " + (d / "dynck.toml").string() + " -o " + (d / "pth").string() + " --resume", 17000)));
  const fs::path log = d / "resume.log";
  ASSERT_EQ(run_in(d.parent_path(), "run ./" + d.filename().string() + "/dynck.toml -o " + d.filename().string() + "/./pth --resume", 0, log), 0)
      << slurp(log);
  EXPECT_TRUE(slurp(d / "ref" / "final.state") == slurp(d / "pth" / "final.state"));
  EXPECT_TRUE(slurp(d / "ref" / "thermo.tsv") == slurp(d / "pth" / "thermo.tsv"));
  // The summary counts the neighbour builds of the whole run, not of its last process.
  const auto ref = nlohmann::json::parse(slurp(d / "ref" / "summary.json"));
  const auto resumed = nlohmann::json::parse(slurp(d / "pth" / "summary.json"));
  // (Each of the three processes builds its list when it starts, with the first skin again
  // (EngineTuning::adaptive_skin), so the whole run builds it a few times more or less than
  // the uninterrupted one; when a list is rebuilt changes no result.)
  const int total = resumed["neighbor_rebuilds"].get<int>(), last = resumed["timing"]["neighbor_rebuilds"].get<int>();
  const int uninterrupted = ref["neighbor_rebuilds"].get<int>();
  EXPECT_NEAR(total, uninterrupted, 4 + uninterrupted / 10);
  EXPECT_LT(last, total);
  EXPECT_GT(last, 0);
  // The input is named by its content: the resolved config records its checksum.
  EXPECT_NE(slurp(d / "pth" / "config.toml").find("checksum = \"fnv1a64:"), std::string::npos);
}

TEST(RunFolder, AUsersFilesAreNeverOverwrittenWithoutOverwrite) {
  const fs::path d = folder_with_cluster("userfile", dynamics_config(2000));
  fs::create_directories(d / "out");
  std::ofstream(d / "out" / "thermo.tsv") << "mine\n";
  const dustagg::fixtures::CliResult r = run_cli("run " + (d / "dynck.toml").string() + " -o " + (d / "out").string(), d);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("holds files that dustagg does not write (thermo.tsv)"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(d / "out" / "thermo.tsv"), "mine\n");
  EXPECT_FALSE(fs::exists(d / "out" / "config.toml"));
  // ... and --resume does not take it for a run either.
  EXPECT_EQ(run_cli("run " + (d / "dynck.toml").string() + " -o " + (d / "out").string() + " --resume", d).code, 2);
  EXPECT_EQ(slurp(d / "out" / "thermo.tsv"), "mine\n");
  EXPECT_EQ(run_cli("run " + (d / "dynck.toml").string() + " -o " + (d / "out").string() + " --overwrite", d).code, 0);
}

// A run killed before its first checkpoint leaves its config.toml and partial tables: another
// config is refused there, with or without --resume; its own config starts it again.
TEST(RunFolder, ARunKilledBeforeItsFirstCheckpointIsNotReusedByAnother) {
  const fs::path d = folder_with_cluster("early_kill", dynamics_config(8000));
  ASSERT_EQ(run_in(d, "run dynck.toml -o ref"), 0);
  ASSERT_TRUE(killed(run_in(d, "run dynck.toml -o out", 2500)));
  ASSERT_TRUE(fs::exists(d / "out" / "config.toml"));
  std::ofstream(d / "other.toml") << dynamics_config(9000);
  const dustagg::fixtures::CliResult fresh = run_cli("run " + (d / "other.toml").string() + " -o " + (d / "out").string(), d);
  EXPECT_EQ(fresh.code, 2);
  EXPECT_NE(fresh.err.find("holds an unfinished run (no checkpoint): pass --resume"), std::string::npos) << fresh.err;
  const dustagg::fixtures::CliResult other = run_cli("run " + (d / "other.toml").string() + " -o " + (d / "out").string() + " --resume", d);
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("run of another configuration"), std::string::npos) << other.err;
  const fs::path log = d / "again.log";
  ASSERT_EQ(run_in(d, "run dynck.toml -o out --resume", 0, log), 0) << slurp(log);
  EXPECT_NE(slurp(log).find("stopped before its first checkpoint: starting it again"), std::string::npos) << slurp(log);
  EXPECT_TRUE(slurp(d / "ref" / "final.state") == slurp(d / "out" / "final.state"));
  EXPECT_TRUE(slurp(d / "ref" / "thermo.tsv") == slurp(d / "out" / "thermo.tsv"));
}

TEST(RunFolder, ResumingAFinishedRunOfAnotherConfigFailsAndOfItsOwnCleansUp) {
  const fs::path d = folder_with_cluster("finished", dynamics_config(2000));
  ASSERT_EQ(run_in(d, "run dynck.toml -o out"), 0);
  std::ofstream(d / "other.toml") << dynamics_config(3000);
  const dustagg::fixtures::CliResult other = run_cli("run " + (d / "other.toml").string() + " -o " + (d / "out").string() + " --resume", d);
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("holds a finished run of another configuration"), std::string::npos) << other.err;
  // What a kill right after summary.json leaves: a checkpoint beside the finished run.
  std::ofstream(d / "out" / "checkpoint_000000001000.ckpt") << "left over\n";
  std::ofstream(d / "out" / "interrupted.state") << "left over\n";
  const dustagg::fixtures::CliResult own = run_cli("run " + (d / "dynck.toml").string() + " -o " + (d / "out").string() + " --resume", d);
  EXPECT_EQ(own.code, 0) << own.err;
  EXPECT_NE(own.out.find("nothing to resume; removed its stale checkpoints"), std::string::npos) << own.out;
  EXPECT_FALSE(fs::exists(d / "out" / "checkpoint_000000001000.ckpt"));
  EXPECT_FALSE(fs::exists(d / "out" / "interrupted.state"));
}

// The guard's reference is the first process's energy balance, kept in the checkpoint: a run
// resumed one step before the guard stopped the uninterrupted run stops at the same step.
TEST(RunFolder, TheEnergyGuardHoldsAcrossAResume) {
  // A limit the uninterrupted run passes until after its first checkpoints and then exceeds:
  // bisected (in log) between one it never exceeds and one it exceeds early.
  const fs::path d = fresh_dir("guard");
  fs::copy_file(fs::path(DUSTAGG_SOURCE_DIR) / "examples" / "cluster16.xyz", d / "cluster16.xyz");
  auto try_limit = [&](double limit, std::uint64_t& fault_at, std::string& message) {
    std::ofstream(d / "dynck.toml") << "[particles]\nfile = \"cluster16.xyz\"\n[integrator]\ndamping_kn = 0.0\nmax_energy_drift = "
                                    << limit << "\n[dynamics]\nsteps = 60000\n[output]\nthermo_every = 500\n"
                                    << "checkpoint_every_steps = 1000\ncheckpoint_every_minutes = 0\n";
    fs::remove_all(d / "ref");
    const fs::path log = d / "ref.log";
    fs::remove(log);
    const int code = exit_code(run_in(d, "run dynck.toml -o ref", 0, log));
    if (code == 0) return false;
    const std::string text = slurp(log);
    const std::size_t at = text.find("numerical fault at step ");
    EXPECT_NE(at, std::string::npos) << text;
    if (at == std::string::npos) return false;
    fault_at = std::stoull(text.substr(at + 24));
    message = text.substr(at, text.find("; the last good state", at) - at);
    return true;
  };
  double pass = 1e-2, fail = 1e-12;
  std::uint64_t fault_step = 0;
  std::string message;
  for (int k = 0; k < 40 && fault_step <= 3000; ++k) {
    const double mid = std::sqrt(pass * fail);
    std::uint64_t at = 0;
    if (!try_limit(mid, at, message)) pass = mid;
    else if (at <= 3000) fail = mid;
    else fault_step = at;
  }
  ASSERT_GT(fault_step, 3000u) << "no limit lets the run pass its first checkpoints and then stops it";
  ASSERT_TRUE(killed(run_in(d, "run dynck.toml -o out", fault_step - 1)));
  const fs::path log = d / "resumed.log";
  EXPECT_EQ(exit_code(run_in(d, "run dynck.toml -o out --resume", 0, log)), 1) << slurp(log);
  EXPECT_NE(slurp(log).find(message), std::string::npos) << "expected: " << message << "\n" << slurp(log);
}

// Two sweeps into one folder (e.g. a job started twice): every run is done once, and waiting
// for a run the other sweep holds is not a failure.
TEST(RunFolder, TwoSweepsIntoOneFolderBothSucceed) {
  const fs::path d = fresh_dir("two_sweeps");
  std::ofstream(d / "base.toml") << "[generate]\nkind = \"bcca\"\nn = 32\n[compress]\ntarget_filling_factor = 0.1\n"
                                    "speed_factor = 2.0\nsettle_steps = 200\n[stretch]\nboundary_speed = 0.3\naverage_steps = 500\n"
                                    "stop_phi_fraction = 0.8\n[output]\nthermo_every = 5000\n";
  std::ofstream(d / "sweep.toml") << "base = \"base.toml\"\nseeds = [1, 2]\n[grid]\n\"compress.target_filling_factor\" = [0.1, 0.15]\n";
  const std::string cmd = std::string(DUSTAGG_BINARY) + " sweep " + (d / "sweep.toml").string() + " -o " + (d / "out").string();
  const std::string both = "(" + cmd + " > " + (d / "a.log").string() + " 2>&1; echo $? > " + (d / "a.rc").string() + ") & (" + cmd +
                           " > " + (d / "b.log").string() + " 2>&1; echo $? > " + (d / "b.rc").string() + ") & wait";
  ASSERT_EQ(std::system(("bash -c '" + both + "'").c_str()), 0);
  EXPECT_EQ(slurp(d / "a.rc"), "0\n") << slurp(d / "a.log");
  EXPECT_EQ(slurp(d / "b.rc"), "0\n") << slurp(d / "b.log");
  const std::string table = slurp(d / "out" / "table.csv");
  EXPECT_NE(table.find(",2,"), std::string::npos) << table;  // both points with their two seeds
  for (const char* id : {"p0_s1", "p0_s2", "p1_s1", "p1_s2"}) EXPECT_TRUE(fs::exists(d / "out" / "runs" / id / "summary.json")) << id;
}

// Two processes writing one file (two sweeps sharing a folder write its table) each write
// their own temporary: neither renames the other's half-written copy away.
TEST(RunFolder, AnAtomicWriteLeavesAnotherProcessesTemporaryAlone) {
  const fs::path d = fresh_dir("atomic_write");
  const fs::path target = d / "table.csv";
  for (const std::string other : {"table.csv.tmp", "table.csv.1.tmp"}) std::ofstream(d / other) << "half";
  dustagg::write_file_atomically(target.string(), "whole\n");
  EXPECT_EQ(slurp(target), "whole\n");
  for (const std::string other : {"table.csv.tmp", "table.csv.1.tmp"}) EXPECT_EQ(slurp(d / other), "half") << other;
  // A temporary left by a killed process is still known as the run's own.
  EXPECT_TRUE(dustagg::is_run_output_name("summary.json.4242.tmp"));
  EXPECT_FALSE(dustagg::is_run_output_name("notes.4242.tmp"));
}

// A sweep killed while it wrote a run's config.in.toml leaves its temporary beside it; the
// next sweep's run in that folder takes it for dustagg's own, not a user's file (a flaky
// failure of Sweep.KilledSweepResumesWithoutRedoingWork before).
TEST(RunFolder, ATemporaryLeftByAKilledSweepIsNotAUsersFile) {
  const fs::path d = folder_with_cluster("stale_temporary", dynamics_config(200));
  std::string cfg = dynamics_config(200);
  cfg.replace(cfg.find("cluster16.xyz"), 13, (d / "cluster16.xyz").string());  // as a sweep writes it: the path resolved
  fs::create_directories(d / "out");
  std::ofstream(d / "out" / "config.in.toml") << cfg;
  std::ofstream(d / "out" / "config.in.toml.4242.tmp") << "[particles]\nfile = \"clus";
  const fs::path log = d / "run.log";
  EXPECT_EQ(exit_code(run_in(d, "run out/config.in.toml -o out", 0, log)), 0) << slurp(log);
  EXPECT_TRUE(fs::exists(d / "out" / "summary.json"));
  // A file of another name still is the user's.
  fs::create_directories(d / "out2");
  std::ofstream(d / "out2" / "config.in.toml") << cfg;
  std::ofstream(d / "out2" / "notes.4242.tmp") << "mine";
  EXPECT_EQ(exit_code(run_in(d, "run out2/config.in.toml -o out2", 0, log)), 2);
  EXPECT_NE(slurp(log).find("notes.4242.tmp"), std::string::npos);
  EXPECT_EQ(slurp(d / "out2" / "notes.4242.tmp"), "mine");
}

TEST(RunFolder, BadPathsGetOneClearLine) {
  const fs::path d = folder_with_cluster("bad_paths", dynamics_config(100));
  struct Case { std::string args, expect; };
  std::ofstream(d / "binary.xyz", std::ios::binary) << std::string("\x7f" "ELF\x02\x01\x01\0\0\0\0", 12);
  std::ofstream(d / "bin.toml") << "[particles]\nfile = \"binary.xyz\"\n[dynamics]\nsteps = 10\n";
  fs::create_directories(d / "gdir");
  const std::vector<Case> cases = {
      {"run " + d.string() + " -o " + (d / "o1").string(), d.string() + ": is a folder, not a config file"},
      {"run " + (d / "dynck.toml").string() + " -o ''", "-o: the output folder's name is empty"},
      {"run " + (d / "bin.toml").string() + " -o " + (d / "o2").string(), "binary.xyz: not a text file"},
      {"generate bcca -n 16 -o " + (d / "gdir").string(), "gdir: is a folder; give a file name"},
      {"generate bcca -n 16 --seed -1 -o " + (d / "s.xyz").string(), "--seed: Value -1 not in range 0 to 9223372036854775807"},
      {"rn " + (d / "dynck.toml").string(), "unknown subcommand 'rn' (did you mean 'run'?)"},
  };
  for (const Case& c : cases) {
    const dustagg::fixtures::CliResult r = run_cli(c.args, d);
    EXPECT_NE(r.code, 0) << c.args;
    const std::string all = r.err + r.out;
    EXPECT_NE(all.find(c.expect), std::string::npos) << c.args << ": " << all;
    EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 2) << c.args << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(d / "gdir.tmp"));
  EXPECT_FALSE(fs::exists(d / "o1"));
  EXPECT_FALSE(fs::exists(d / "o2"));
}

// A share_compression sweep whose compression is killed midway (SIGKILL), then run again from
// another working directory with other spellings of its paths, ends with the files of a
// sweep that never stopped.
TEST(RunFolder, AKilledSweepRerunFromAnotherDirectoryEqualsAnUninterruptedOne) {
  const fs::path d = fresh_dir("sweep_kill");
  std::ofstream(d / "base.toml") << "[generate]\nkind = \"bcca\"\nn = 32\n[compress]\ntarget_filling_factor = 0.15\n"
                                    "speed_factor = 0.25\nsettle_steps = 300\n[stretch]\nboundary_speed = 0.3\naverage_steps = 500\n"
                                    "stop_phi_fraction = 0.8\n[output]\nthermo_every = 5000\ncheckpoint_every_steps = 1000\n"
                                    "checkpoint_every_minutes = 0\n";
  std::ofstream(d / "sweep.toml") << "base = \"base.toml\"\nseeds = [3]\nshare_compression = true\n"
                                     "[grid]\n\"compress.target_filling_factor\" = [0.1, 0.15]\n";
  ASSERT_EQ(run_in(d, "sweep sweep.toml -o ref"), 0);
  const std::uint64_t compress_steps =
      nlohmann::json::parse(slurp(d / "ref" / "compressions" / "c0_s3" / "summary.json"))["steps"].get<std::uint64_t>();
  ASSERT_GT(compress_steps, 3000u);
  // Every run of the sweep kills itself at that step: the compression midway, after a checkpoint.
  EXPECT_NE(exit_code(run_in(d, "sweep sweep.toml -o out", compress_steps / 2)), 0);
  ASSERT_FALSE(fs::exists(d / "out" / "compressions" / "c0_s3" / "summary.json"));
  const fs::path log = d / "rerun.log";
  ASSERT_EQ(run_in("/", "sweep " + (d / "." / "sweep.toml").string() + " -o " + (d / "out").string(), 0, log), 0) << slurp(log);
  for (const char* f : {"runs/p0_s3/stress.csv", "runs/p1_s3/stress.csv", "runs/p1_s3/final.state", "compressions/c0_s3/compress.tsv",
                        "table.csv"})
    EXPECT_TRUE(slurp(d / "ref" / f) == slurp(d / "out" / f)) << f;
}

// A Slurm array job: each task runs `dustagg sweep --shard slurm` with the variables Slurm
// sets (task ids 0-2 of --array=0-2); together they run every run once, and the table any of
// them writes last is the one of a sweep run whole.
TEST(RunFolder, ASlurmArraysShardsTogetherAreTheWholeSweep) {
  const fs::path d = fresh_dir("slurm");
  std::ofstream(d / "base.toml") << "[generate]\nkind = \"bcca\"\nn = 32\n[compress]\ntarget_filling_factor = 0.1\n"
                                    "speed_factor = 2.0\nsettle_steps = 200\n[stretch]\nboundary_speed = 0.3\naverage_steps = 500\n"
                                    "stop_phi_fraction = 0.8\n[output]\nthermo_every = 5000\n";
  std::ofstream(d / "sweep.toml") << "base = \"base.toml\"\nseeds = [1, 2]\n[grid]\n\"compress.target_filling_factor\" = [0.1, 0.15]\n";
  ASSERT_EQ(run_in(d, "sweep sweep.toml -o whole"), 0);
  for (int task = 0; task < 3; ++task) {
    const std::string env = "SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=2 SLURM_ARRAY_TASK_COUNT=3 ";
    const int status = std::system(("cd " + d.string() + " && " + env + DUSTAGG_BINARY + " sweep sweep.toml -o array --shard slurm > task" +
                                    std::to_string(task) + ".log 2>&1").c_str());
    ASSERT_EQ(exit_code(status), 0) << slurp(d / ("task" + std::to_string(task) + ".log"));
    EXPECT_NE(slurp(d / ("task" + std::to_string(task) + ".log")).find("shard " + std::to_string(task + 1) + "/3"), std::string::npos);
  }
  EXPECT_EQ(slurp(d / "whole" / "table.csv"), slurp(d / "array" / "table.csv"));
  for (const char* id : {"p0_s1", "p0_s2", "p1_s1", "p1_s2"})
    EXPECT_EQ(slurp(d / "whole" / "runs" / id / "stress.csv"), slurp(d / "array" / "runs" / id / "stress.csv")) << id;
  // Outside an array job it says what is missing.
  const dustagg::fixtures::CliResult r = run_cli("sweep " + (d / "sweep.toml").string() + " -o " + (d / "x").string() + " --shard slurm", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("SLURM_ARRAY_TASK_ID is not set"), std::string::npos) << r.err;
}
