// A run's output folder: what it may hold, when a run may write into it, and whether the run
// it holds is the same run as the one asked for.
//
// A folder is one of: absent or empty; a finished run (summary.json); an unfinished one (its
// config.toml, with or without checkpoints); or it holds files that dustagg does not write
// (a user's). A new run goes only into the first kind; `--resume` continues an unfinished
// run of the same configuration (or finds a finished one complete); `--overwrite` replaces a
// run, removing the files dustagg writes and nothing else. While a process writes a folder it
// holds a lock (.dustagg.lock), so that two processes never write one folder.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dustagg {

enum class FolderKind { Empty, Finished, Unfinished, Foreign };

struct FolderContents {
  FolderKind kind = FolderKind::Empty;
  std::vector<std::string> foreign;      // names of files dustagg does not write
  std::vector<std::string> checkpoints;  // checkpoint files, newest first
};

// Whether `name` is a file a run (or a sweep, for its runs) writes into an output folder.
bool is_run_output_name(const std::string& name);
FolderContents inspect_run_folder(const std::string& dir);

// Removes every file a run writes (see is_run_output_name) and nothing else.
void clear_run_outputs(const std::string& dir);

// Holds an exclusive lock on DIR/.dustagg.lock for the life of the process; InputError if
// another process holds it.
void lock_run_folder(const std::string& dir);

// A run's identity: its resolved configuration with each input file's path replaced by its
// checksum, so that the same run is recognised whichever spelling of its paths (relative,
// absolute, from another directory, a moved folder) started it. Resolved configs written
// before input checksums existed keep their canonical paths.
std::string run_identity(const std::string& resolved_config_toml);
// "" when the two resolved configs are the same run; else where they first differ.
std::string run_difference(const std::string& there, const std::string& here);

// The keys added to the resolved config after runs had been begun without them, as
// "[section] key": [stretch] extend_phi_fraction and the two max_speed_over_v_break. Each
// changes nothing of some runs (the pipeline decides which: an extension a stretch never
// reached, a cap above every speed the run's faces take), which are then the same run.
const std::vector<std::string>& keys_added_later();

// Whether the finished run in `dir` (its summary.json parsed as `summary`) stopped its stretch
// with the stress still at its maximum: summary.json stretch.maximum_at_stop, or for a run
// finished before that flag, the same test on its stress.csv windows and its config.toml's
// stop_windows_below. False for a run without a stretch.
bool stretch_stopped_at_maximum(const std::string& dir, const nlohmann::json& summary);

// If the resolved config `there` lacks some of keys_added_later() that `here` has and is
// `here` in everything else: those keys. Otherwise (the same run, or another): nothing.
std::optional<std::vector<std::string>> differs_only_by_keys_added_later(const std::string& there, const std::string& here);

}  // namespace dustagg
