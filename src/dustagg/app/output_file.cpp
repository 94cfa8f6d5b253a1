// A subcommand's -o file: kept if it exists, unless --overwrite (a folder is left to the
// writer, which names it).
#include <filesystem>

#include "dustagg/app/commands.hpp"
#include "dustagg/io/error.hpp"

namespace dustagg::app {

void refuse_existing_output(const std::string& path, bool overwrite) {
  if (!overwrite && std::filesystem::exists(path) && !std::filesystem::is_directory(path))
    throw InputError("-o: " + path + " exists (--overwrite replaces it)");
}

}  // namespace dustagg::app
