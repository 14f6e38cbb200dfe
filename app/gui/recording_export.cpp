#include "recording_export.hpp"

#include <matio.h>

#include <cctype>
#include <filesystem>
#include <stdexcept>

namespace armlab::gui {

std::string matlabName(const std::string& text) {
  std::string name;
  for (unsigned char c : text) name += std::isalnum(c) ? static_cast<char>(c) : '_';
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) name = "r_" + name;
  if (name.size() > 63) name.resize(63);
  return name;
}

MatFileWriter::MatFileWriter(std::string path) : path_(std::move(path)), temporary_(path_ + ".tmp.mat") {
  file_ = Mat_CreateVer(temporary_.c_str(), nullptr, MAT_FT_MAT5);
  if (!file_) throw std::runtime_error("MAT export: cannot create " + path_);
}

MatFileWriter::~MatFileWriter() {
  if (!file_) return;
  Mat_Close(file_);
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

void MatFileWriter::add(const std::string& label, const Recording& recording, double fromTime, double toTime) {
  if (!file_) throw std::runtime_error("MAT export: " + path_ + " is already closed");
  std::string prefix = matlabName(label);
  while (used_.count(prefix)) prefix += "_";
  used_.insert(prefix);
  if (recording.columnCount() == 0) return;
  const auto& time = recording.column(Recording::kTime).values;
  std::size_t first = 0, last = time.size();
  while (first < last && time[first] < fromTime) ++first;
  while (last > first && time[last - 1] > toTime) --last;
  const auto write = [&](const std::string& name, matio_classes type, matio_types data, std::size_t rows, std::size_t cols,
                         void* values) {
    size_t dims[2] = {rows, cols};
    matvar_t* variable = Mat_VarCreate(name.c_str(), type, data, 2, dims, values, MAT_F_DONT_COPY_DATA);
    const bool ok = variable && Mat_VarWrite(file_, variable, MAT_COMPRESSION_NONE) == 0;
    if (variable) Mat_VarFree(variable);
    if (!ok) throw std::runtime_error("MAT export: writing " + name + " to " + path_ + " failed");
  };
  std::string units;
  for (int c = 0; c < recording.columnCount(); ++c) {
    const RecordingColumn& column = recording.column(c);
    // matio takes a non-const pointer; with MAT_F_DONT_COPY_DATA it only reads the values (and does not free them).
    write(matlabName(prefix + "_" + column.name), MAT_C_DOUBLE, MAT_T_DOUBLE, last - first, 1,
          const_cast<double*>(column.values.data() + first));
    units += column.name + " [" + column.unit + "]\n";
  }
  write(matlabName(prefix + "_columns"), MAT_C_CHAR, MAT_T_UINT8, 1, units.size(), units.data());
}

void MatFileWriter::commit() {
  if (!file_) throw std::runtime_error("MAT export: " + path_ + " is already closed");
  const int closed = Mat_Close(file_);
  file_ = nullptr;
  std::error_code error;
  if (closed != 0) {
    std::filesystem::remove(temporary_, error);
    throw std::runtime_error("MAT export: closing " + path_ + " failed");
  }
  std::filesystem::rename(temporary_, path_, error);
  if (error) {
    std::filesystem::remove(temporary_, error);
    throw std::runtime_error("MAT export: " + path_ + ": " + error.message());
  }
}

void writeMatFile(const std::vector<std::string>& labels, const std::vector<Recording>& recordings,
                  const std::string& path, double fromTime, double toTime) {
  if (labels.size() != recordings.size()) throw std::runtime_error("MAT export: labels and recordings differ in number");
  MatFileWriter writer(path);
  for (std::size_t r = 0; r < recordings.size(); ++r) writer.add(labels[r], recordings[r], fromTime, toTime);
  writer.commit();
}

}  // namespace armlab::gui
