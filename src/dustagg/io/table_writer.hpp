// A table (TSV by default, CSV with separator ',') written to NAME.partial and renamed to NAME on close(), so that a crash never
// leaves a table that looks complete. Numbers at full precision (17 significant digits).
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace dustagg {

class TableWriter {
 public:
  TableWriter(const std::string& path, const std::vector<std::string>& columns, char separator = '\t');
  // Continues a table from a checkpoint: NAME.partial is cut back to the `resume_at_bytes` it
  // held when the checkpoint was written (rows written after it are dropped) and appended to.
  // Where the table was closed after the checkpoint (the checkpoint came at the stage's last
  // step), NAME is taken back as NAME.partial.
  static TableWriter resume(const std::string& path, std::size_t ncols, std::uint64_t resume_at_bytes,
                            char separator = '\t');
  // Flushes and returns the bytes written so far, header included: what a checkpoint records.
  std::uint64_t flushed_size();
  // One row; integer-valued columns listed in `integer_columns` print without a fraction.
  void write(const std::vector<double>& values);
  void close();
  const std::string& path() const { return path_; }

 private:
  TableWriter(const std::string& path, std::size_t ncols, char separator, std::uint64_t resume_at_bytes);
  std::string path_;
  std::ofstream out_;
  std::size_t ncols_;
  char sep_;
  bool closed_ = false;
};

}  // namespace dustagg
