// `dustagg run CONFIG.toml -o DIR [--resume | --overwrite] [--threads T]`: the options, the
// signals and the terminal; the run itself is run/pipeline.hpp. SIGINT and SIGTERM ask the
// run to stop after its current step with a checkpoint (exit status 128 + signal), which
// `--resume` continues.
#include <omp.h>

#include <csignal>
#include <memory>
#include <ostream>

#include "dustagg/app/commands.hpp"
#include "dustagg/app/progress.hpp"
#include "dustagg/run/pipeline.hpp"

namespace dustagg::app {

namespace {
extern "C" void on_stop_signal(int sig) { request_run_stop(sig); }
}  // namespace

void run_with_terminal(const RunRequest& request) {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  ProgressLine line;
  ConsoleLog console(line);
  std::ostream log(&console);
  RunHooks hooks;
  hooks.log = &log;
  hooks.on_step = [&](const RunProgress& p) { line.update(p); };
  run_config_file(request, hooks);
  log.flush();
}

void register_run(CLI::App& app) {
  struct Opts { RunRequest request; int threads = 0; };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("run", "run a configuration: generate -> compress -> stretch -> dynamics");
  cmd->add_option("config", o->request.config_path, "run configuration (TOML; docs/config.md)")->required();
  cmd->add_option("-o,--output", o->request.out_dir, "output folder (new or empty, or the run's own with --resume)")->required();
  cmd->add_flag("--overwrite", o->request.overwrite, "replace a finished or unfinished run in the output folder");
  cmd->add_flag("--resume", o->request.resume, "continue the run in the output folder from its newest intact checkpoint");
  cmd->add_option("--threads", o->threads, "threads of the step (results do not depend on it; default 1 or OMP_NUM_THREADS)")
      ->check(CLI::Range(1, 1024));
  cmd->callback([o] {
    if (o->threads > 0) omp_set_num_threads(o->threads);
    run_with_terminal(o->request);
  });
}

}  // namespace dustagg::app
