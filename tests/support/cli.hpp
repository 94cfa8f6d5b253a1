// Running the `dustagg` binary from tests: exit code, stdout and stderr; scratch folders.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>

namespace dustagg::fixtures {

namespace fs = std::filesystem;

struct CliResult { int code; std::string out, err; };

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Scratch files and folders of this test process, removed when it exits with every test
// passed (kept after a failure, and always with DUSTAGG_KEEP_TEST_DIRS=1, for a look inside).
class Scratch {
 public:
  // GoogleTest's UnitTest is a function-local static: constructed here first, it is destroyed
  // after this object, whose destructor asks it whether every test passed. (Which static is
  // initialised first otherwise depends on the link order of the test files.)
  Scratch() { ::testing::UnitTest::GetInstance(); }
  void add(const fs::path& p) { paths_.push_back(p); }
  ~Scratch() {
    if (std::getenv("DUSTAGG_KEEP_TEST_DIRS") || !::testing::UnitTest::GetInstance()->Passed()) return;
    std::error_code ec;
    for (const fs::path& p : paths_) fs::remove_all(p, ec);
  }

 private:
  std::vector<fs::path> paths_;
};
inline Scratch scratch;

// A new empty folder under the temp dir, unique to this test process.
inline fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("dustagg_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  scratch.add(d);
  return d;
}

// Runs `dustagg ARGS`, capturing its output in files under `scratch`.
inline CliResult run_cli(const std::string& args, const fs::path& scratch = fs::temp_directory_path()) {
  const std::string tag = std::to_string(::getpid());
  const fs::path out = scratch / ("stdout_" + tag + ".txt"), err = scratch / ("stderr_" + tag + ".txt");
  fixtures::scratch.add(out);
  fixtures::scratch.add(err);
  const int status = std::system((std::string(DUSTAGG_BINARY) + " " + args + " >" + out.string() + " 2>" + err.string()).c_str());
  return {WEXITSTATUS(status), slurp(out), slurp(err)};
}

// A std::system status: killed by SIGKILL (directly, or as the shell reports it: 128 + 9).
inline bool killed(int status) {
  return (WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) || (WIFEXITED(status) && WEXITSTATUS(status) == 128 + SIGKILL);
}

}  // namespace dustagg::fixtures
