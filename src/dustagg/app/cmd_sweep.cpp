// `dustagg sweep SWEEP.toml -o DIR [-j J] [--shard K/M] [--status | --table]`: runs every point x seed
// as a separate `dustagg run` process into DIR/runs/<id>/, J at a time; a run with a
// summary.json is complete and not redone, so a killed sweep resumes where it stopped. With
// share_compression, a seed's compression runs only while one of its runs is still to do,
// and those runs start as soon as it is done. Then DIR/table.csv and DIR/fit.json are
// rebuilt from every finished run (shards on a shared disk merge there). --status lists what
// is finished and what is left, and runs nothing; --table only rebuilds the table and fit.
// SIGINT or SIGTERM to the sweep is passed on to its runs, which write a checkpoint and stop;
// the sweep starts nothing new, waits for them and exits with 128 + signal.
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>

#include "dustagg/app/commands.hpp"
#include "dustagg/io/checkpoint.hpp"
#include "dustagg/io/error.hpp"
#include "dustagg/sweep/sweep.hpp"

namespace dustagg::app {

namespace fs = std::filesystem;

namespace {

std::atomic<int> g_sweep_stop{0};

// The sweep's progress line after each finished run: how many of its runs are done, the run's
// tensile strength, and when the rest should be done at the rate so far.
class SweepProgress {
 public:
  SweepProgress(std::size_t done, std::size_t total) : done_(done), first_(done), total_(total) {
    start_ = std::chrono::steady_clock::now();
  }
  std::string after_run(const fs::path& run_dir) {
    ++done_;
    std::string out = " (" + std::to_string(done_) + "/" + std::to_string(total_) + " runs";
    try {
      std::ifstream f(run_dir / "summary.json");
      const auto j = nlohmann::json::parse(f);
      if (j.contains("tensile_strength_Pa")) {
        char buf[64];
        std::snprintf(buf, sizeof buf, ", P_max %.4g Pa", j["tensile_strength_Pa"].get<double>());
        out += buf;
      }
    } catch (const std::exception&) {
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (done_ > first_ && done_ < total_) {
      const double eta = elapsed / static_cast<double>(done_ - first_) * static_cast<double>(total_ - done_);
      char buf[64];
      if (eta < 7200) std::snprintf(buf, sizeof buf, ", ETA %.0f min", eta / 60.0);
      else std::snprintf(buf, sizeof buf, ", ETA %.1f h", eta / 3600.0);
      out += buf;
    }
    return out + ")";
  }

 private:
  std::size_t done_, first_, total_;
  std::chrono::steady_clock::time_point start_;
};
extern "C" void request_sweep_stop(int sig) { g_sweep_stop.store(sig); }

// Without SA_RESTART, so that the sweep's waitpid returns (EINTR) when the signal arrives.
void catch_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = request_sweep_stop;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

// Starts `dustagg run` for one folder. The child dies with the sweep (PR_SET_PDEATHSIG), so
// a killed sweep leaves no run behind that could race the resumed one. It executes
// /proc/self/exe, the sweep's own program, even where the file has been replaced (a rebuild
// or an upgrade while the sweep runs): every run of a sweep runs the same code.
pid_t spawn_run(const fs::path& run_dir) {
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const std::string cfg = (run_dir / "config.in.toml").string();
  const std::string out = run_dir.string();
  const std::string log = (run_dir / "log.txt").string();
  // --resume: a run the killed sweep left unfinished continues from its newest checkpoint.
  std::vector<std::string> args = {self, "run", cfg, "-o", out, "--resume"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string exec_failed = "dustagg sweep: cannot start the run process (" + self + "): ";
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("cannot start a run process for " + out);
  if (pid == 0) {
    ::signal(SIGINT, SIG_DFL);  // the run installs its own handlers
    ::signal(SIGTERM, SIG_DFL);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(1);  // the sweep died before prctl took effect
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    ::execv("/proc/self/exe", argv.data());
    const char* why = std::strerror(errno);
    [[maybe_unused]] ssize_t w = ::write(STDERR_FILENO, exec_failed.data(), exec_failed.size());
    w = ::write(STDERR_FILENO, why, std::strlen(why));
    w = ::write(STDERR_FILENO, "\n", 1);
    ::_exit(127);
  }
  return pid;
}

// How the sweep's jobs ended: runs that failed, and runs stopped by a signal (resumable).
struct BatchOutcome {
  std::size_t failed = 0, interrupted = 0, done_elsewhere = 0;
};

// One job of a sweep: a shared compression (into DIR/compressions/<id>/) or a run (into
// DIR/runs/<id>/).
struct Job {
  const SweepRun* run = nullptr;
  fs::path base;
  bool is_compression = false;
};

// Runs the jobs, J at a time. A run that starts from a shared compression waits until that
// compression has finished, and is skipped (counted as failed) if it did not. A free slot
// goes to the first waiting run that can start, else to the next compression: so a seed's
// stretches begin as soon as its compression is done, and whole seeds finish early, which is
// what a session or a batch allocation that ends midway keeps. Once the sweep is asked to
// stop, the running jobs get SIGTERM and nothing new starts.
BatchOutcome run_jobs(const std::vector<Job>& jobs_in_order, int jobs, const fs::path& comp_dir, SweepProgress& progress) {
  std::set<std::string> failed_compressions;  // a finished one is known by its summary.json
  std::vector<bool> started(jobs_in_order.size(), false);
  // Jobs whose folder another process (another sweep into the same folder) was writing:
  // they are tried again, or found finished, once that process lets go.
  std::vector<std::size_t> held;
  std::map<pid_t, std::size_t> running;
  BatchOutcome outcome;
  bool forwarded = false;
  auto start = [&](std::size_t k) {
    const Job& j = jobs_in_order[k];
    started[k] = true;
    const fs::path dir = j.base / j.run->id;
    fs::create_directories(dir);
    write_file_atomically((dir / "config.in.toml").string(), j.run->config_toml);
    running[spawn_run(dir)] = k;
  };
  // The next job to start: a run whose compression is done, else a compression; runs whose
  // compression failed are marked skipped on the way. -1: none can start now.
  auto next_job = [&]() -> long {
    long first_compression = -1;
    for (std::size_t k = 0; k < jobs_in_order.size(); ++k) {
      if (started[k]) continue;
      const Job& j = jobs_in_order[k];
      if (j.is_compression) {
        if (first_compression < 0) first_compression = static_cast<long>(k);
        continue;
      }
      const std::string& c = j.run->compression;
      if (c.empty() || fs::exists(comp_dir / c / "summary.json")) return static_cast<long>(k);
      if (failed_compressions.count(c)) {
        started[k] = true;
        ++outcome.failed;
        std::cout << "sweep: " << j.run->id << " skipped: its compression " << c << " did not finish\n";
      }
    }
    return first_compression;
  };
  for (;;) {
    while (!g_sweep_stop.load() && static_cast<int>(running.size()) < jobs) {
      const long k = next_job();
      if (k < 0) break;
      start(static_cast<std::size_t>(k));
    }
    if (running.empty() && !held.empty() && !g_sweep_stop.load()) {
      // Only jobs another process holds: look again in a little while.
      ::sleep(2);
      std::vector<std::size_t> still;
      for (std::size_t k : held) {
        const Job& j = jobs_in_order[k];
        if (fs::exists(j.base / j.run->id / "summary.json")) {
          ++outcome.done_elsewhere;
          std::cout << "sweep: " << j.run->id << " finished by the other process\n" << std::flush;
        } else {
          started[k] = false;  // tried again
          still.push_back(k);
        }
      }
      held.clear();
      if (!still.empty()) continue;
    }
    if (running.empty()) break;
    if (g_sweep_stop.load() && !forwarded) {
      for (const auto& [pid, k] : running) ::kill(pid, SIGTERM);
      forwarded = true;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;  // a stop signal: forward it above
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Job& j = jobs_in_order[it->second];
    if (WIFEXITED(status) && WEXITSTATUS(status) == kExitFolderLocked) {
      std::cout << "sweep: " << j.run->id << " is being written by another process: waiting for it\n" << std::flush;
      held.push_back(it->second);
      running.erase(it);
      continue;
    }
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    // A run the signal reached before it could install its handler dies of it: also resumable.
    const bool stopped = (WIFEXITED(status) && (WEXITSTATUS(status) == 128 + SIGTERM || WEXITSTATUS(status) == 128 + SIGINT)) ||
                         (WIFSIGNALED(status) && g_sweep_stop.load());
    if (stopped) ++outcome.interrupted;
    else if (!ok) ++outcome.failed;
    if (j.is_compression && !ok) failed_compressions.insert(j.run->id);
    std::cout << "sweep: " << j.run->id
              << (ok ? " finished" : stopped ? " interrupted (checkpoint written; rerun the sweep to continue it)" : " FAILED (see its log.txt)");
    if (ok && !j.is_compression) std::cout << progress.after_run(j.base / j.run->id);
    std::cout << "\n" << std::flush;
    running.erase(it);
  }
  return outcome;
}

}  // namespace

int run_sweep(const std::string& sweep_file, const std::string& out_dir, int jobs, const std::string& shard_text,
              bool status_only, bool table_only) {
  const SweepPlan plan = plan_sweep(sweep_file);
  auto write_table = [&] {
    const std::size_t missing = write_sweep_table(plan, out_dir);
    std::cout << "sweep: wrote " << out_dir << "/table.csv and fit.json (" << plan.runs.size() - missing << " of "
              << plan.runs.size() << " runs in the table)\n";
  };
  if (table_only) {  // from the runs finished so far, running nothing
    if (!fs::is_directory(fs::path(out_dir) / "runs"))
      throw InputError(out_dir + ": no runs/ folder: not the output folder of this sweep (nothing to tabulate)");
    write_table();
    return 0;
  }
  const auto shard = shard_text.empty() ? std::pair{1, 1} : parse_shard(shard_text);
  const fs::path runs_dir = fs::path(out_dir) / "runs", comp_dir = fs::path(out_dir) / "compressions";
  if (!status_only) fs::create_directories(runs_dir);
  std::size_t done_before = 0;
  std::vector<Job> queue;
  std::set<std::string> needed;  // the compressions that a run still to do starts from
  for (const SweepRun& r : plan.runs) {
    if (!in_shard(r.shard_key, shard)) continue;
    if (fs::exists(runs_dir / r.id / "summary.json")) { ++done_before; continue; }
    queue.push_back({&r, runs_dir, false});
    if (!r.compression.empty()) needed.insert(r.compression);
  }
  const std::size_t todo = queue.size();
  if (status_only) {  // what is done and what is left, without running anything
    auto state = [](const fs::path& d) {
      if (fs::exists(d / "summary.json")) return "finished";
      if (!checkpoint_files(d.string()).empty()) return "checkpointed";
      return fs::exists(d) ? "begun" : "to do";
    };
    for (const SweepRun& c : plan.compressions)
      if (in_shard(c.shard_key, shard))
        std::cout << "compression " << c.id << " " << state(comp_dir / c.id) << (needed.count(c.id) ? ", needed" : ", not needed")
                  << "\n";
    for (const SweepRun& r : plan.runs)
      if (in_shard(r.shard_key, shard))
        std::cout << "run " << r.id << " " << state(runs_dir / r.id)
                  << (r.compression.empty() ? "" : ", from compression " + r.compression) << "\n";
    return 0;
  }
  std::size_t comp_done = 0, comp_todo = 0;
  for (const SweepRun& c : plan.compressions) {
    if (!needed.count(c.id)) continue;  // every run from it is complete: it is not needed (nor its files)
    if (fs::exists(comp_dir / c.id / "summary.json")) { ++comp_done; continue; }
    queue.push_back({&c, comp_dir, true});
    ++comp_todo;
  }
  std::cout << "sweep: " << plan.runs.size() << " runs (" << plan.point_values.size() << " points x seeds); shard "
            << shard.first << "/" << shard.second << ": " << done_before << " already complete, " << todo
            << " to run, " << jobs << " at a time\n";
  if (!plan.compressions.empty())
    std::cout << "sweep: " << plan.compressions.size() << " shared compressions: " << comp_done << " needed and complete, "
              << comp_todo << " to run (each run starts once its compression is done)\n";
  if (comp_todo) fs::create_directories(comp_dir);
  catch_stop_signals();
  SweepProgress progress(done_before, done_before + todo);
  const BatchOutcome outcome = run_jobs(queue, jobs, comp_dir, progress);
  write_table();
  if (outcome.failed) throw std::runtime_error(std::to_string(outcome.failed) + " run(s) failed");
  if (const int sig = g_sweep_stop.load())
    throw StoppedBySignal(sig, "sweep stopped by signal " + std::to_string(sig) + " (" + std::to_string(outcome.interrupted) +
                                   " run(s) checkpointed); continue with the same command");
  return 0;
}

void register_sweep(CLI::App& app) {
  struct Opts { std::string file, out, shard; int jobs = 1; bool status = false, table = false; };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("sweep", "run a grid of configs x seeds in parallel, resumable, and tabulate P_max");
  cmd->add_option("sweep", o->file, "sweep file (TOML: base, seeds, [grid])")->required();
  cmd->add_option("-o,--output", o->out, "output folder")->required();
  cmd->add_option("-j,--jobs", o->jobs, "runs in parallel")->check(CLI::Range(1, 1024))->capture_default_str();
  cmd->add_option("--shard", o->shard, "run only slice K of M (K/M, 1-based), or slurm: the Slurm array task's slice");
  cmd->add_flag("--status", o->status,
                "list every compression and run with its state (finished, checkpointed, begun, to do) and run nothing");
  cmd->add_flag("--table", o->table, "rebuild table.csv and fit.json from the runs finished so far and run nothing")
      ->excludes("--status");
  cmd->callback([o] { run_sweep(o->file, o->out, o->jobs, o->shard, o->status, o->table); });
}

}  // namespace dustagg::app
