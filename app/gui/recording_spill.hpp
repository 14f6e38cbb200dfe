#pragma once
// The older rows of a run's full-rate Recording, moved out of memory into an append-only binary file so that a long
// run keeps a flat resident set while every sample stays available for CSV/MAT export and the final metrics.
//
// File layout: a sequence of chunks, each `std::uint64_t rows` followed by the chunk's columns one after another
// (rows doubles each, native byte order). Columns stay contiguous, as in Recording, so neither direction transposes.
// The file is an unnamed temporary file (std::tmpfile): it has no name in the temporary folder, so it is gone when
// the spill is destroyed and also when the process is killed or crashes.
#include <cstddef>
#include <cstdio>

#include "armlab/sim/recording.hpp"

namespace armlab::gui {

class RecordingSpill {
 public:
  /// Creates the temporary file; throws std::runtime_error on failure.
  RecordingSpill();
  ~RecordingSpill();  // closes, which removes the file
  RecordingSpill(const RecordingSpill&) = delete;
  RecordingSpill& operator=(const RecordingSpill&) = delete;

  /// Appends rows [0, rows) of `recording` as one chunk. Throws std::runtime_error on a write failure.
  void append(const Recording& recording, std::size_t rows);
  /// Appends every spilled row, in order, to `out` (configured like the spilled recording).
  void readInto(Recording& out) const;

  std::size_t rows() const { return rows_; }
  std::size_t bytes() const { return bytes_; }

 private:
  std::FILE* file_ = nullptr;
  std::size_t rows_ = 0;
  std::size_t bytes_ = 0;
  int columns_ = -1;
};

}  // namespace armlab::gui
