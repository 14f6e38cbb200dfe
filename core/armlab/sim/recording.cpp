#include "armlab/sim/recording.hpp"

#include <algorithm>
#include <charconv>
#include <stdexcept>

#include "armlab/util/atomic_file.hpp"

namespace armlab {

void Recording::configure(int dof, const std::vector<std::string>& internalNamesWithUnits,
                          const std::vector<bool>& prismatic) {
  dof_ = dof;
  columns_.clear();
  columns_.push_back({"t", "s", {}});
  for (int j = 1; j <= dof; ++j) {
    const std::string i = std::to_string(j);
    // A prismatic joint (the SCARA's d3) in m, m/s and N (issue 11: its CSV columns said rad and N·m).
    const bool slides = static_cast<std::size_t>(j - 1) < prismatic.size() && prismatic[static_cast<std::size_t>(j - 1)];
    const std::string length = slides ? "m" : "rad", rate = slides ? "m/s" : "rad/s", effort = slides ? "N" : "N·m";
    columns_.push_back({"q" + i, length, {}});
    columns_.push_back({"dq" + i, rate, {}});
    columns_.push_back({"q" + i + "_d", length, {}});
    columns_.push_back({"dq" + i + "_d", rate, {}});
    columns_.push_back({"e" + i, length, {}});
    columns_.push_back({"de" + i, rate, {}});
    columns_.push_back({"tau" + i, effort, {}});
    columns_.push_back({"tau_d" + i, effort, {}});
  }
  for (const std::string& full : internalNamesWithUnits) {
    // "name [unit]" → name, unit
    const auto open = full.find(" [");
    if (open != std::string::npos && full.back() == ']')
      columns_.push_back({full.substr(0, open), full.substr(open + 2, full.size() - open - 3), {}});
    else
      columns_.push_back({full, "", {}});
  }
}

int Recording::find(const std::string& name) const {
  for (int i = 0; i < columnCount(); ++i)
    if (columns_[i].name == name) return i;
  return -1;
}

void Recording::append(const double* row) {
  if (rowCount() % kRowsPerLine == 0) prefetchAhead();
  for (auto& column : columns_) column.values.push_back(*row++);
}

void Recording::prefetchAhead() {
  // Each column is its own write stream (17 for the 2-link arm). When the machine's shared cache is busy, a row's
  // stores miss, and because stores commit in order one missing line holds up every later store of the step: a
  // 10 s CTC run took 4–5.5 ms instead of 2.7 while the same run without recording stayed at 2.4–2.7 (bench/core,
  // interleaved in one process). So, once per cache line of a column, the line 64 rows ahead is asked for with
  // write intent; by the time the simulation gets there it is in the cache.
  constexpr std::size_t kRowsAhead = 64;
  const std::size_t next = rowCount();
  for (auto& column : columns_) {
    if (next + kRowsAhead < column.values.capacity()) __builtin_prefetch(column.values.data() + next + kRowsAhead, 1);
  }
}

void Recording::reserve(std::size_t rows) {
  for (auto& column : columns_) column.values.reserve(rows);
}

void Recording::clear() {
  for (auto& column : columns_) column.values.clear();
}

void Recording::copyRowsTo(std::size_t first, std::size_t last, Recording& out) const {
  if (out.columnCount() != columnCount()) {
    out.dof_ = dof_;
    out.columns_.clear();
    for (const auto& column : columns_) out.columns_.push_back({column.name, column.unit, {}});
  }
  last = std::min(last, rowCount());
  for (int c = 0; c < columnCount(); ++c) {
    const auto& source = columns_[c].values;
    if (first < last) out.columns_[c].values.insert(out.columns_[c].values.end(), source.begin() + first,
                                                    source.begin() + last);
  }
}

void Recording::eraseFirstRows(std::size_t count) {
  count = std::min(count, rowCount());
  for (auto& column : columns_)
    column.values.erase(column.values.begin(), column.values.begin() + static_cast<std::ptrdiff_t>(count));
}

void writeCsv(const Recording& recording, std::ostream& out, double fromTime, double toTime) {
  const int columns = recording.columnCount();
  for (int c = 0; c < columns; ++c) {
    const auto& column = recording.column(c);
    out << (c ? "," : "") << column.name;
    if (!column.unit.empty()) out << " [" << column.unit << "]";
  }
  out << '\n';
  char buffer[32];
  const auto& time = recording.column(Recording::kTime).values;
  for (std::size_t r = 0; r < recording.rowCount(); ++r) {
    if (time[r] < fromTime || time[r] > toTime) continue;
    for (int c = 0; c < columns; ++c) {
      // Shortest representation that round-trips: the CSV holds the recorded doubles exactly.
      const auto result = std::to_chars(buffer, buffer + sizeof buffer, recording.column(c).values[r]);
      if (c) out << ',';
      out.write(buffer, result.ptr - buffer);
    }
    out << '\n';
  }
}

void writeCsvAtomically(const Recording& recording, const std::string& path, double fromTime, double toTime) {
  writeFileAtomically(path, [&](std::ostream& out) { writeCsv(recording, out, fromTime, toTime); });
}

}  // namespace armlab
