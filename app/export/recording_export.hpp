#pragma once
// Recording export for MATLAB users: a MAT-file (v5, through libmatio) with one double column vector per recorded
// column and run, named <run>_<column> (e.g. CTC_q1, CTC_tau2), plus <run>_columns, a cell array of "name [unit]"
// strings (UTF-16 text: it loads in scipy.io.loadmat, GNU Octave and MATLAB alike).
#include <set>
#include <string>
#include <vector>

#include "armlab/sim/recording.hpp"

struct _mat_t;

namespace armlab::gui {

/// A MATLAB variable name from free text: letters, digits and '_', starting with a letter, at most 63 characters.
std::string matlabName(const std::string& text);

/// Writes runs one at a time (so a caller never needs every run's rows in memory at once) into a temporary file
/// beside `path`, renamed to `path` by commit(); destroyed without commit() it removes the temporary file.
class MatFileWriter {
 public:
  /// Throws std::runtime_error naming the path if the file cannot be created.
  explicit MatFileWriter(std::string path);
  ~MatFileWriter();
  MatFileWriter(const MatFileWriter&) = delete;
  MatFileWriter& operator=(const MatFileWriter&) = delete;
  /// The run's rows with t in [fromTime, toTime] as <label>_<column> vectors. Throws on a write failure.
  void add(const std::string& label, const Recording& recording, double fromTime = -1e300, double toTime = 1e300);
  /// Closes the file and renames it to the path. Throws on failure.
  void commit();

 private:
  std::string path_;
  std::string temporary_;
  _mat_t* file_ = nullptr;
  std::set<std::string> used_;
};

/// Writes the runs (labels[i] names recordings[i]) with t in [fromTime, toTime] through a MatFileWriter.
void writeMatFile(const std::vector<std::string>& labels, const std::vector<Recording>& recordings,
                  const std::string& path, double fromTime = -1e300, double toTime = 1e300);

}  // namespace armlab::gui
