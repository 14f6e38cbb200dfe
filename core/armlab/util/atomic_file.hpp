#pragma once
#include <functional>
#include <ostream>
#include <string>

namespace armlab {

/// Writes a file through `writer` into "path.tmp-XXXX" in the same folder, flushes, then renames over `path`.
/// On any failure the temporary is removed, `path` is untouched, and std::runtime_error names the path and cause.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer);

}  // namespace armlab
