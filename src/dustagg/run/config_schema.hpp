// Every key of a run configuration, in one table: its section, type, default, allowed range,
// unit and meaning. The TOML reader (run/config_file.cpp) takes each key's range from here,
// and `dustagg config reference` prints the table as docs/config.md, so the validator and the
// reference cannot drift apart (a test compares the file with the binary's output, another
// the defaults with what a minimal config resolves to).
#pragma once

#include <string>
#include <vector>

namespace dustagg {

struct ConfigKey {
  enum class Type { Number, Integer, String, Bool, FillingFactors, Vec3, RadiusTable };
  const char* section;       // "" for a top-level key
  const char* key;
  Type type;
  const char* default_text;  // as the reference shows it: a value, "required", "none", ...
  double lo, hi;             // allowed range (numbers, integers, each array element)
  bool lo_open;              // lo itself excluded
  const char* unit;          // "m", "m/s", "t_c", "" ...
  const char* choices;       // strings: the allowed values, "a|b"; else ""
  const char* doc;           // what it means, one or two sentences
};

const std::vector<ConfigKey>& config_schema();
// The key of a section; throws std::logic_error for a key the table lacks (a programming
// error: the reader asked for a key the schema does not define).
const ConfigKey& config_key(const std::string& section, const std::string& key);
// The keys of one section, in table order.
std::vector<std::string> config_keys_of(const std::string& section);
// The sections, in the order a resolved config writes them.
const std::vector<std::string>& config_sections();

// docs/config.md: every section and key as Markdown tables.
std::string config_reference_markdown();

}  // namespace dustagg
