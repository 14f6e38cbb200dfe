#include "recording_export.hpp"

#include "armlab/util/matio_library.hpp"

#include <cctype>
#include <filesystem>
#include <stdexcept>

namespace armlab::gui {

namespace {
/// UTF-8 → UTF-16 code units (invalid bytes become U+FFFD). MAT-files hold text as UTF-16, which scipy and Octave
/// both decode; matio's 8-bit char arrays declared one character per byte, so "N·m" (4 bytes, 3 characters) made
/// scipy.io.loadmat fail ("buffer is too small for requested array").
std::u16string utf16(const std::string& text) {
  std::u16string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = static_cast<unsigned char>(text[i]);
    const int length = byte < 0x80 ? 1 : (byte >> 5) == 0x6 ? 2 : (byte >> 4) == 0xE ? 3 : (byte >> 3) == 0x1E ? 4 : 0;
    char32_t code = length == 1 ? byte : length == 2 ? byte & 0x1F : length == 3 ? byte & 0x0F : byte & 0x07;
    bool valid = length > 0 && i + length <= text.size();
    for (int k = 1; valid && k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      valid = (next & 0xC0) == 0x80;
      code = (code << 6) | (next & 0x3F);
    }
    if (!valid) {
      out += u'\uFFFD';
      ++i;
      continue;
    }
    if (code >= 0x10000) {
      code -= 0x10000;
      out += static_cast<char16_t>(0xD800 + (code >> 10));
      out += static_cast<char16_t>(0xDC00 + (code & 0x3FF));
    } else {
      out += static_cast<char16_t>(code);
    }
    i += length;
  }
  return out;
}
}  // namespace

std::string matlabName(const std::string& text) {
  // Each run of other characters one '_' ("SMC (sat)" → SMC_sat, not SMC__sat_); '_' itself is kept as written.
  std::string name;
  for (unsigned char c : text) {
    if (std::isalnum(c) || c == '_') name += static_cast<char>(c);
    else if (!name.empty() && name.back() != '_') name += '_';
  }
  while (!name.empty() && name.back() == '_' && !text.empty() && text.back() != '_') name.pop_back();
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) name = "r_" + name;
  if (name.size() > 63) name.resize(63);
  return name;
}

MatFileWriter::MatFileWriter(std::string path) : path_(std::move(path)), temporary_(path_ + ".tmp.mat") {
  file_ = matioLibrary().createVer(temporary_.c_str(), nullptr, MAT_FT_MAT5);
  if (!file_) throw std::runtime_error("MAT export: cannot create " + path_);
}

MatFileWriter::~MatFileWriter() {
  if (!file_) return;
  matioLibrary().close(file_);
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
    matvar_t* variable = matioLibrary().varCreate(name.c_str(), type, data, 2, dims, values, MAT_F_DONT_COPY_DATA);
    const bool ok = variable && matioLibrary().varWrite(file_, variable, MAT_COMPRESSION_NONE) == 0;
    if (variable) matioLibrary().varFree(variable);
    if (!ok) throw std::runtime_error("MAT export: writing " + name + " to " + path_ + " failed");
  };
  std::vector<std::u16string> names;
  for (int c = 0; c < recording.columnCount(); ++c) {
    const RecordingColumn& column = recording.column(c);
    // matio takes a non-const pointer; with MAT_F_DONT_COPY_DATA it only reads the values (and does not free them).
    write(matlabName(prefix + "_" + column.name), MAT_C_DOUBLE, MAT_T_DOUBLE, last - first, 1,
          const_cast<double*>(column.values.data() + first));
    names.push_back(utf16(column.name + " [" + column.unit + "]"));
  }
  // <run>_columns: a cell array (one row per column) of "name [unit]" strings, as MATLAB's cellstr.
  const std::string cellName = matlabName(prefix + "_columns");
  size_t cellDims[2] = {names.size(), 1};
  matvar_t* cell = matioLibrary().varCreate(cellName.c_str(), MAT_C_CELL, MAT_T_CELL, 2, cellDims, nullptr, 0);
  bool ok = cell != nullptr;
  for (std::size_t i = 0; ok && i < names.size(); ++i) {
    size_t dims[2] = {1, names[i].size()};
    // Copied by matio (no MAT_F_DONT_COPY_DATA), and freed with the cell.
    matvar_t* text = matioLibrary().varCreate(nullptr, MAT_C_CHAR, MAT_T_UTF16, 2, dims, names[i].data(), 0);
    ok = text != nullptr;
    // Returns the cell's previous element (none here), so its result tells nothing about success.
    if (ok) matioLibrary().varSetCell(cell, static_cast<int>(i), text);
  }
  ok = ok && matioLibrary().varWrite(file_, cell, MAT_COMPRESSION_NONE) == 0;
  if (cell) matioLibrary().varFree(cell);
  if (!ok) throw std::runtime_error("MAT export: writing " + cellName + " to " + path_ + " failed");
}

void MatFileWriter::commit() {
  if (!file_) throw std::runtime_error("MAT export: " + path_ + " is already closed");
  const int closed = matioLibrary().close(file_);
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
