#include "recording_export.hpp"

#include <matio.h>

#include <cctype>
#include <filesystem>
#include <set>
#include <stdexcept>

namespace armlab::gui {

std::string matlabName(const std::string& text) {
  std::string name;
  for (unsigned char c : text) name += std::isalnum(c) ? static_cast<char>(c) : '_';
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) name = "r_" + name;
  if (name.size() > 63) name.resize(63);
  return name;
}

void writeMatFile(const std::vector<std::string>& labels, const std::vector<Recording>& recordings,
                  const std::string& path, double fromTime, double toTime) {
  if (labels.size() != recordings.size()) throw std::runtime_error("MAT export: labels and recordings differ in number");
  const std::string temporary = path + ".tmp.mat";
  mat_t* file = Mat_CreateVer(temporary.c_str(), nullptr, MAT_FT_MAT5);
  if (!file) throw std::runtime_error("MAT export: cannot create " + path);
  std::set<std::string> used;
  bool ok = true;
  for (std::size_t r = 0; r < recordings.size() && ok; ++r) {
    const Recording& recording = recordings[r];
    std::string prefix = matlabName(labels[r]);
    while (used.count(prefix)) prefix += "_";
    used.insert(prefix);
    if (recording.columnCount() == 0) continue;
    const auto& time = recording.column(Recording::kTime).values;
    std::size_t first = 0, last = time.size();
    while (first < last && time[first] < fromTime) ++first;
    while (last > first && time[last - 1] > toTime) --last;
    std::string units;
    for (int c = 0; c < recording.columnCount() && ok; ++c) {
      const RecordingColumn& column = recording.column(c);
      std::vector<double> values(column.values.begin() + static_cast<long>(first), column.values.begin() + static_cast<long>(last));
      size_t dims[2] = {values.size(), 1};
      const std::string name = matlabName(prefix + "_" + column.name);
      matvar_t* variable = Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, values.data(), 0);
      ok = variable && Mat_VarWrite(file, variable, MAT_COMPRESSION_NONE) == 0;
      if (variable) Mat_VarFree(variable);
      units += column.name + " [" + column.unit + "]\n";
    }
    if (ok) {
      size_t dims[2] = {1, units.size()};
      const std::string name = matlabName(prefix + "_columns");
      matvar_t* variable = Mat_VarCreate(name.c_str(), MAT_C_CHAR, MAT_T_UINT8, 2, dims, units.data(), 0);
      ok = variable && Mat_VarWrite(file, variable, MAT_COMPRESSION_NONE) == 0;
      if (variable) Mat_VarFree(variable);
    }
  }
  Mat_Close(file);
  std::error_code error;
  if (!ok) {
    std::filesystem::remove(temporary, error);
    throw std::runtime_error("MAT export: writing " + path + " failed");
  }
  std::filesystem::rename(temporary, path, error);
  if (error) throw std::runtime_error("MAT export: " + path + ": " + error.message());
}

}  // namespace armlab::gui
