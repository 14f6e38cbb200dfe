#include "armlab/util/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <system_error>

#include "armlab/util/error.hpp"

namespace armlab {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void failOutput(const std::string& path, const std::string& why) {
  throw OutputError("cannot write " + quoteInput(path, 200) + ": " + why);
}

/// Checks that `path` can be a file: its folder exists and it is not itself a folder.
void checkTargetPath(const std::string& path) {
  if (path.empty()) throw OutputError("cannot write a file with an empty name");
  std::error_code error;
  const fs::path target(path);
  if (fs::is_directory(target, error)) failOutput(path, "it is a folder");
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(folder, error)) failOutput(path, "the folder " + quoteInput(folder.string(), 200) + " does not exist");
}

/// A unique temporary beside the target (same file system, so the rename is atomic on POSIX), keeping the target's
/// extension for libraries that choose a format by it.
std::string temporaryFor(const std::string& path) {
  static std::random_device entropy;
  const fs::path target(path);
  return (target.parent_path() / (target.stem().string() + ".tmp-" + std::to_string(entropy()) +
                                  target.extension().string()))
      .string();
}

/// Flushes the file's data to the device, so that a crash after the rename cannot publish an empty file.
void syncFile(const std::string& temporary, const std::string& path) {
  const int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) failOutput(path, std::strerror(errno));
  const int result = ::fsync(fd);
  const int savedErrno = errno;
  ::close(fd);
  // EINVAL: the file system does not support fsync (e.g. some pseudo file systems); the data went through write().
  if (result != 0 && savedErrno != EINVAL) failOutput(path, std::string("fsync: ") + std::strerror(savedErrno));
}

void removeQuietly(const std::string& file) {
  std::error_code ignored;
  fs::remove(file, ignored);
}

/// Writes `temporary` through `writer`, checking every stage; removes it and throws on failure.
void writeTemporary(const std::string& temporary, const std::string& path,
                    const std::function<void(std::ostream&)>& writer) {
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out) failOutput(path, "cannot create a file in that folder (" + std::string(std::strerror(errno)) + ")");
  try {
    writer(out);
    out.flush();
    if (!out) failOutput(path, "a write failed (disk full or file size limit?)");
    out.close();
    if (!out) failOutput(path, "closing the file failed (disk full?)");
    syncFile(temporary, path);
  } catch (...) {
    out.close();
    removeQuietly(temporary);
    throw;
  }
}

void writeTemporaryByPath(const std::string& temporary, const std::string& path,
                          const std::function<void(const std::string&)>& writer) {
  try {
    writer(temporary);
    std::error_code error;
    if (!fs::is_regular_file(temporary, error)) failOutput(path, "the writer produced no file");
    syncFile(temporary, path);
  } catch (...) {
    removeQuietly(temporary);
    throw;
  }
}

void renameOver(const std::string& temporary, const std::string& path) {
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) {
    removeQuietly(temporary);
    failOutput(path, error.message());
  }
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  checkTargetPath(path);
  const std::string temporary = temporaryFor(path);
  writeTemporary(temporary, path, writer);
  renameOver(temporary, path);
}

void writeFileAtomicallyByPath(const std::string& path, const std::function<void(const std::string&)>& writer) {
  checkTargetPath(path);
  const std::string temporary = temporaryFor(path);
  writeTemporaryByPath(temporary, path, writer);
  renameOver(temporary, path);
}

StagedFiles::~StagedFiles() {
  for (const std::string& temporary : temporaries_) removeQuietly(temporary);
}

void StagedFiles::checkNotStaged(const std::string& path) const {
  checkTargetPath(path);
  std::error_code error;
  const fs::path canonical = fs::weakly_canonical(path, error);
  for (const std::string& target : targets_)
    if (target == path || (!error && fs::weakly_canonical(target, error) == canonical))
      failOutput(path, "two outputs of this command have the same name");
}

void StagedFiles::stage(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  checkNotStaged(path);
  const std::string temporary = temporaryFor(path);
  writeTemporary(temporary, path, writer);
  targets_.push_back(path);
  temporaries_.push_back(temporary);
}

void StagedFiles::stageByPath(const std::string& path, const std::function<void(const std::string&)>& writer) {
  checkNotStaged(path);
  const std::string temporary = temporaryFor(path);
  writeTemporaryByPath(temporary, path, writer);
  targets_.push_back(path);
  temporaries_.push_back(temporary);
}

void StagedFiles::commit() {
  // Every file is already complete on disk; what remains are renames within the same folders.
  std::vector<std::string> pending;
  pending.swap(temporaries_);
  for (std::size_t i = 0; i < pending.size(); ++i) {
    try {
      renameOver(pending[i], targets_[i]);
    } catch (...) {
      for (std::size_t k = i + 1; k < pending.size(); ++k) removeQuietly(pending[k]);
      throw;
    }
  }
}

void checkOutputTarget(const std::string& path) { checkTargetPath(path); }

void writeStandardOutput(std::string_view text) {
  std::fflush(stdout);  // whatever the iostreams or stdio already hold goes first, in order
  if (!text.empty() && std::fwrite(text.data(), 1, text.size(), stdout) != text.size())
    throw OutputError(std::string("cannot write to standard output: ") + std::strerror(errno));
  if (std::fflush(stdout) != 0 || std::ferror(stdout))
    throw OutputError(std::string("cannot write to standard output: ") + std::strerror(errno));
}

}  // namespace armlab
