#include "dustagg/run/run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "dustagg/io/checkpoint.hpp"
#include "dustagg/io/error.hpp"

namespace dustagg {

namespace fs = std::filesystem;

namespace {

bool starts_with(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }
bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

}  // namespace

bool is_run_output_name(const std::string& name) {
  static const char* const fixed[] = {
      "config.toml",      "thermo.tsv",        "initial.xyz",       "compress.tsv",   "compressed.state",
      "compressed.xyz",   "stress.csv",        "final.xyz",         "final.state",    "summary.json",
      "input_order.tsv",  "interrupted.state", "before_fault.state", ".dustagg.lock", "trajectory.gsd",
      "config.in.toml",   "log.txt"};  // the last two: a sweep's, for the run it starts in the folder
  std::string n = name;
  for (const char* suffix : {".tmp", ".partial"})
    if (ends_with(n, suffix)) n.resize(n.size() - std::string(suffix).size());
  // A temporary of write_file_atomically: NAME.<pid>.tmp.
  if (ends_with(name, ".tmp")) {
    const std::size_t dot = n.find_last_of('.');
    if (dot != std::string::npos && dot + 1 < n.size() && n.find_first_not_of("0123456789", dot + 1) == std::string::npos) n.resize(dot);
  }
  for (const char* f : fixed)
    if (n == f) return true;
  return (starts_with(n, "checkpoint_") && ends_with(n, ".ckpt")) ||
         (starts_with(n, "compressed_phi") && ends_with(n, ".state")) ||
         (starts_with(n, "snapshot_phi") && ends_with(n, ".xyz"));
}

FolderContents inspect_run_folder(const std::string& dir) {
  FolderContents c;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return c;
  c.checkpoints = checkpoint_files(dir);
  const bool summary = fs::exists(fs::path(dir) / "summary.json");
  const bool run_here = summary || fs::exists(fs::path(dir) / "config.toml") || !c.checkpoints.empty();
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    // Without a run's config, summary or checkpoint, a file by a run's name is not a run's
    // (a user's thermo.tsv): only what a sweep puts into a run folder before the run is.
    const bool sweeps = name == "config.in.toml" || name == "log.txt" || name == ".dustagg.lock";
    // The temporary of a file dustagg was writing when it was killed (NAME.<pid>.tmp): its
    // name is dustagg's, whatever else the folder holds. It is left alone: another process
    // may be writing it now.
    const bool temporary = ends_with(name, ".tmp") && is_run_output_name(name);
    if (run_here ? !is_run_output_name(name) : !(sweeps || temporary)) c.foreign.push_back(name);
  }
  std::sort(c.foreign.begin(), c.foreign.end());
  if (!c.foreign.empty()) c.kind = FolderKind::Foreign;
  else if (summary) c.kind = FolderKind::Finished;
  else if (run_here) c.kind = FolderKind::Unfinished;
  return c;
}

void clear_run_outputs(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    // A sweep's own files for the run stay: it wrote them for this very run.
    if (is_run_output_name(name) && name != ".dustagg.lock" && name != "config.in.toml" && name != "log.txt" &&
        e.is_regular_file())
      fs::remove(e.path());
  }
}

void lock_run_folder(const std::string& dir) {
  const fs::path lock = fs::path(dir) / ".dustagg.lock";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(dir + ": cannot create the lock file (is the folder writable?)");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0)
    throw FolderLocked(dir + ": another dustagg process is writing to this output folder");
  // The descriptor stays open (and the lock held) until the process exits.
}

std::string run_identity(const std::string& text) {
  // The [particles] section of a resolved config: its path lines give way to the checksum
  // line where there is one, else to their canonical form.
  std::istringstream in(text);
  std::string line, out, section;
  std::vector<std::string> particles;
  bool has_checksum = false;
  auto flush_particles = [&] {
    for (const std::string& l : particles) {
      const bool path_line = starts_with(l, "file = ") || starts_with(l, "state = ");
      if (path_line && has_checksum) continue;
      if (path_line) {
        const std::size_t q = l.find('"'), r = l.rfind('"');
        if (q != std::string::npos && r > q) {
          std::error_code ec;
          const fs::path canonical = fs::weakly_canonical(l.substr(q + 1, r - q - 1), ec);
          out += l.substr(0, q + 1) + (ec ? l.substr(q + 1, r - q - 1) : canonical.string()) + "\"\n";
          continue;
        }
      }
      out += l + "\n";
    }
    particles.clear();
    has_checksum = false;
  };
  while (std::getline(in, line)) {
    // Which preset the defaults came from is said for the reader; every value is explicit.
    if (section.empty() && starts_with(line, "protocol = ")) continue;
    if (starts_with(line, "[")) {
      flush_particles();
      section = line;
    }
    if (section == "[particles]" && !starts_with(line, "[")) {
      has_checksum = has_checksum || starts_with(line, "checksum = ");
      particles.push_back(line);
    } else {
      out += line + "\n";
    }
  }
  flush_particles();
  return out;
}

std::string run_difference(const std::string& there_text, const std::string& here_text) {
  const std::string a = run_identity(there_text), b = run_identity(here_text);
  if (a == b) return "";
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(sa, la)), gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga && !gb) return "";
    if (!ga || !gb || la != lb) {
      std::string where = "\"" + (ga ? la : std::string("(end)")) + "\" there, \"" + (gb ? lb : std::string("(end)")) + "\" here";
      // A key the folder's run never had: most likely added by a newer dustagg than started it.
      const std::string key = gb ? lb.substr(0, lb.find(" =")) : "";
      if (gb && lb.find(" =") != std::string::npos && a.find("\n" + key + " =") == std::string::npos)
        where += "; the folder's run has no key \"" + key + "\" at all: it was started by an older dustagg, which can finish it";
      return where;
    }
  }
}

const std::vector<std::string>& keys_added_later() {
  static const std::vector<std::string> keys = {"[stretch] extend_phi_fraction", "[compress] max_speed_over_v_break",
                                                "[stretch] max_speed_over_v_break", "[stretch] stop_stress_floor_Fc"};
  return keys;
}

std::optional<std::vector<std::string>> differs_only_by_keys_added_later(const std::string& there, const std::string& here) {
  // The later keys a text has, and the text without the later keys listed in `drop`.
  auto scan = [](const std::string& text, const std::vector<std::string>& drop, std::vector<std::string>& has) {
    std::istringstream in(text);
    std::string line, out, section;
    while (std::getline(in, line)) {
      if (starts_with(line, "[")) section = line;
      bool dropped = false;
      for (const std::string& k : keys_added_later()) {
        const std::size_t space = k.find(' ');
        if (section != k.substr(0, space) || !starts_with(line, (k.substr(space + 1) + " = ").c_str())) continue;
        has.push_back(k);
        dropped = std::find(drop.begin(), drop.end(), k) != drop.end();
      }
      if (!dropped) out += line + "\n";
    }
    return out;
  };
  std::vector<std::string> there_has, here_has, added;
  scan(there, {}, there_has);
  scan(here, {}, here_has);
  for (const std::string& k : here_has)
    if (std::find(there_has.begin(), there_has.end(), k) == there_has.end()) added.push_back(k);
  if (added.empty()) return std::nullopt;
  // Every other line, the later keys both have included, must be the same run.
  std::vector<std::string> ignored;
  if (!run_difference(there, scan(here, added, ignored)).empty()) return std::nullopt;
  return added;
}

// The legacy test is stretch.hpp's maximum_at_stop on the windows stress.csv kept.
bool stretch_stopped_at_maximum(const std::string& dir, const nlohmann::json& summary) {
  const fs::path run_dir(dir);
  if (!summary.contains("stretch")) return false;
  const nlohmann::json& st = summary["stretch"];
  if (st.contains("maximum_at_stop")) return st["maximum_at_stop"].get<bool>();
  std::ifstream csv(run_dir / "stress.csv");
  if (!csv || !st.contains("window_at_max")) return false;
  std::uint64_t lines = 0;
  for (std::string line; std::getline(csv, line);) lines += !line.empty();
  if (lines < 2) return false;
  const toml::table cfg = toml::parse_file((run_dir / "config.toml").string());
  const auto below = cfg["stretch"]["stop_windows_below"].value<std::int64_t>();
  if (!below) return false;
  const std::uint64_t windows = lines - 1;
  return windows - 1 - st["window_at_max"].get<std::uint64_t>() < static_cast<std::uint64_t>(*below);
}

}  // namespace dustagg
