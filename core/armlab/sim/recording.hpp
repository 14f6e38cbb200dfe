#pragma once
// Columnar, append-only time-series of a run (Drake vector_log_sink: the log never feeds back into the run).
// Charts, the CSV exporter and the metrics all read it.
#include <ostream>
#include <string>
#include <vector>

#include "armlab/util/types.hpp"

namespace armlab {

struct RecordingColumn {
  std::string name;  ///< e.g. "q1", "tau2", "theta_hat_alpha"
  std::string unit;  ///< e.g. "rad", "N·m"
  std::vector<double> values;
};

class Recording {
 public:
  /// Standard layout for an n-joint run: t, then per joint q, dq, q_d, dq_d, e, de, tau, tau_d; then `internals`.
  /// `prismatic[j]`: joint j slides (its columns in m, m/s, N); missing entries are revolute (rad, rad/s, N·m).
  void configure(int dof, const std::vector<std::string>& internalNamesWithUnits, const std::vector<bool>& prismatic = {});
  int dof() const { return dof_; }
  int columnCount() const { return static_cast<int>(columns_.size()); }
  std::size_t rowCount() const { return columns_.empty() ? 0 : columns_.front().values.size(); }
  const RecordingColumn& column(int index) const { return columns_[index]; }
  const std::vector<RecordingColumn>& columns() const { return columns_; }
  /// Index of a column by name, or −1.
  int find(const std::string& name) const;
  /// Appends one row; `row` must have columnCount() entries.
  void append(const double* row);
  /// Appends one row value by value, in column order, without a row buffer: call add() once per column.
  class RowAppender {
   public:
    void add(double value) { (column_++)->values.push_back(value); }
    /// The number of columns written so far.
    int written() const { return static_cast<int>(column_ - first_); }

   private:
    friend class Recording;
    explicit RowAppender(RecordingColumn* first) : first_(first), column_(first) {}
    RecordingColumn* first_;
    RecordingColumn* column_;
  };
  /// The appender of the next row (the simulator's, per step: it writes each value once, from where it is).
  RowAppender appendRow() {
    if (rowCount() % kRowsPerLine == 0) prefetchAhead();
    return RowAppender(columns_.data());
  }
  void reserve(std::size_t rows);
  void clear();
  /// Copies rows [first, last) into `out` (configured alike), for a GUI hand-off under a short lock.
  void copyRowsTo(std::size_t first, std::size_t last, Recording& out) const;
  /// Removes the first `count` rows (all if fewer), keeping the columns' reserved storage, so that a holder that
  /// has moved those rows elsewhere (the workbench spills them to disk) appends into the same memory again.
  void eraseFirstRows(std::size_t count);

  // Column indices of the standard layout, for joint j (0-based).
  static constexpr int kTime = 0;
  static constexpr int kPerJoint = 8;
  int positionColumn(int j) const { return 1 + kPerJoint * j + 0; }
  int velocityColumn(int j) const { return 1 + kPerJoint * j + 1; }
  int desiredPositionColumn(int j) const { return 1 + kPerJoint * j + 2; }
  int desiredVelocityColumn(int j) const { return 1 + kPerJoint * j + 3; }
  int errorColumn(int j) const { return 1 + kPerJoint * j + 4; }
  int errorRateColumn(int j) const { return 1 + kPerJoint * j + 5; }
  int torqueColumn(int j) const { return 1 + kPerJoint * j + 6; }
  int disturbanceColumn(int j) const { return 1 + kPerJoint * j + 7; }
  int firstInternalColumn() const { return 1 + kPerJoint * dof_; }

 private:
  static constexpr std::size_t kRowsPerLine = 64 / sizeof(double);
  // Once per cache line of the columns (every kRowsPerLine rows), before the row is written.
  void prefetchAhead();
  int dof_ = 0;
  std::vector<RecordingColumn> columns_;
};

/// Writes the recording (rows with t in [fromTime, toTime]) as CSV to `out` (the format of writeCsvAtomically).
void writeCsv(const Recording& recording, std::ostream& out, double fromTime = -1e300, double toTime = 1e300);

/// Writes the recording (rows with t in [fromTime, toTime]) as CSV: a header "name [unit]" per column, full
/// precision. Written to a temporary file in the same folder and renamed, so a failure never leaves a partial file.
/// Throws std::runtime_error naming the path on an I/O failure.
void writeCsvAtomically(const Recording& recording, const std::string& path, double fromTime = -1e300,
                        double toTime = 1e300);

}  // namespace armlab
