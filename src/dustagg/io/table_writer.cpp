#include "dustagg/io/table_writer.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace dustagg {

TableWriter::TableWriter(const std::string& path, const std::vector<std::string>& columns, char separator)
    : path_(path), out_(path + ".partial", std::ios::trunc), ncols_(columns.size()), sep_(separator) {
  if (!out_) throw std::runtime_error("cannot write " + path + ".partial");
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c) out_ << sep_;
    out_ << columns[c];
  }
  out_ << "\n";
}

TableWriter::TableWriter(const std::string& path, std::size_t ncols, char separator, std::uint64_t resume_at_bytes)
    : path_(path), ncols_(ncols), sep_(separator) {
  const std::string partial = path + ".partial";
  std::error_code ec;
  // A checkpoint taken at the stage's last step, and the run stopped after the stage had closed
  // its table: the closed table is the partial one plus what came after the checkpoint, so it
  // goes back to being the partial one.
  if (!std::filesystem::exists(partial, ec) && std::filesystem::exists(path, ec)) std::filesystem::rename(path, partial, ec);
  const std::uintmax_t size = std::filesystem::file_size(partial, ec);
  if (ec || size < resume_at_bytes)
    throw std::runtime_error("cannot resume " + partial + ": it is missing or shorter than the checkpoint records (" +
                             std::to_string(resume_at_bytes) + " bytes)");
  std::filesystem::resize_file(partial, resume_at_bytes);
  out_.open(partial, std::ios::app);
  if (!out_) throw std::runtime_error("cannot append to " + partial);
}

TableWriter TableWriter::resume(const std::string& path, std::size_t ncols, std::uint64_t resume_at_bytes, char separator) {
  return TableWriter(path, ncols, separator, resume_at_bytes);
}

std::uint64_t TableWriter::flushed_size() {
  out_.flush();
  if (!out_) throw std::runtime_error("write failed: " + path_ + ".partial (disk full?)");
  return static_cast<std::uint64_t>(out_.tellp());
}

void TableWriter::write(const std::vector<double>& values) {
  if (values.size() != ncols_) throw std::logic_error("table row has the wrong number of values");
  char buf[40];
  for (std::size_t c = 0; c < values.size(); ++c) {
    const double v = values[c];
    const bool integral = std::abs(v) < 9e15 && v == std::floor(v);
    std::snprintf(buf, sizeof buf, integral ? "%.0f" : "%.17g", v);
    if (c) out_ << sep_;
    out_ << buf;
  }
  out_ << "\n";
}

void TableWriter::close() {
  if (closed_) return;
  out_.flush();
  if (!out_) throw std::runtime_error("write failed: " + path_ + ".partial (disk full?)");
  out_.close();
  std::filesystem::rename(path_ + ".partial", path_);
  closed_ = true;
}

}  // namespace dustagg
