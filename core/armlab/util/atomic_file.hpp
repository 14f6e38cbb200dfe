#pragma once
// The one output discipline of ArmLab (issue 17): every file is written to a temporary beside its target, every
// write is checked, the data is flushed, closed and fsynced, and only then renamed over the target. On any failure
// the temporary is removed and the target is left exactly as it was.
#include <functional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace armlab {

/// Writes a file through `writer` into "path.tmp-XXXX" in the same folder, flushes, fsyncs, then renames over
/// `path`. On any failure the temporary is removed, `path` is untouched, and OutputError names the path and cause.
/// An exception thrown by `writer` is rethrown as it is (an InputError stays an InputError) after the clean-up.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer);

/// The same for a file written by a library that takes a path (matio, an image writer): `writer` receives the
/// temporary's path, which keeps the target's extension ("out.tmp-1234.mat") for writers that look at it.
void writeFileAtomicallyByPath(const std::string& path, const std::function<void(const std::string&)>& writer);

/// Several files that are published together or not at all: stage() writes each to its temporary (any failure
/// throws and, on destruction, removes every temporary staged so far); commit() renames them all. A command that
/// writes several outputs stages them all before it publishes any.
class StagedFiles {
 public:
  StagedFiles() = default;
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  ~StagedFiles();
  void stage(const std::string& path, const std::function<void(std::ostream&)>& writer);
  void stageByPath(const std::string& path, const std::function<void(const std::string&)>& writer);
  /// Renames every staged temporary over its target (stage() has already refused two outputs with one name).
  /// Throws OutputError if a rename fails: the ones renamed before it stay, the rest are removed.
  void commit();
  const std::vector<std::string>& targets() const { return targets_; }

 private:
  void checkNotStaged(const std::string& path) const;
  std::vector<std::string> targets_, temporaries_;
};

/// Throws OutputError unless `path` can be a file: not empty, not a folder, in a folder that exists. Commands call it
/// for every output path before any work, so a typo fails at once rather than after a long run.
void checkOutputTarget(const std::string& path);

/// Writes `text` to standard output and flushes it; throws OutputError if any of it could not be written (a closed
/// pipe, /dev/full), so that a command never exits 0 with its output cut.
void writeStandardOutput(std::string_view text);

}  // namespace armlab
