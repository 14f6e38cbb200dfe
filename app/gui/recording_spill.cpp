#include "recording_spill.hpp"

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace armlab::gui {

namespace {
[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("recording spill file: " + what + " (" + std::strerror(errno) + ")");
}
}  // namespace

RecordingSpill::RecordingSpill() {
  // Opened "wb+": written by the simulation thread, read back (after a flush) for an export.
  file_ = std::tmpfile();
  if (!file_) fail("cannot create a temporary file");
}

RecordingSpill::~RecordingSpill() {
  if (file_) std::fclose(file_);
}

void RecordingSpill::append(const Recording& recording, std::size_t rows) {
  rows = std::min(rows, recording.rowCount());
  if (rows == 0) return;
  if (columns_ < 0) columns_ = recording.columnCount();
  if (columns_ != recording.columnCount()) throw std::runtime_error("recording spill file: column count changed");
  const std::uint64_t count = rows;
  if (std::fseek(file_, 0, SEEK_END) != 0 || std::fwrite(&count, sizeof count, 1, file_) != 1) fail("write failed");
  for (int c = 0; c < columns_; ++c)
    if (std::fwrite(recording.column(c).values.data(), sizeof(double), rows, file_) != rows) fail("write failed");
  rows_ += rows;
  bytes_ += sizeof count + rows * static_cast<std::size_t>(columns_) * sizeof(double);
}

void RecordingSpill::readInto(Recording& out) const {
  if (rows_ == 0) return;
  if (out.columnCount() != columns_) throw std::runtime_error("recording spill file: column count differs");
  if (std::fflush(file_) != 0 || std::fseek(file_, 0, SEEK_SET) != 0) fail("cannot read back");
  out.reserve(out.rowCount() + rows_);
  std::vector<double> row(static_cast<std::size_t>(columns_));
  std::vector<std::vector<double>> chunk(static_cast<std::size_t>(columns_));
  std::size_t read = 0;
  while (read < rows_) {
    std::uint64_t count = 0;
    if (std::fread(&count, sizeof count, 1, file_) != 1) fail("truncated file");
    for (int c = 0; c < columns_; ++c) {
      chunk[static_cast<std::size_t>(c)].resize(count);
      if (std::fread(chunk[static_cast<std::size_t>(c)].data(), sizeof(double), count, file_) != count) fail("truncated file");
    }
    for (std::uint64_t r = 0; r < count; ++r) {
      for (int c = 0; c < columns_; ++c) row[static_cast<std::size_t>(c)] = chunk[static_cast<std::size_t>(c)][r];
      out.append(row.data());
    }
    read += count;
  }
}

}  // namespace armlab::gui
