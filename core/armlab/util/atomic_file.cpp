#include "armlab/util/atomic_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <system_error>

namespace armlab {

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  // A unique temporary beside the target so the final rename stays on one file system (atomic on POSIX).
  std::random_device entropy;
  const fs::path temporary = target.string() + ".tmp-" + std::to_string(entropy());
  auto fail = [&](const std::string& why) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw std::runtime_error("cannot write " + path + ": " + why);
  };
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) fail("cannot create a file in that folder");
    try {
      writer(out);
    } catch (const std::exception& error) {
      out.close();
      fail(error.what());
    }
    out.flush();
    if (!out) fail("write failed (disk full?)");
  }
  std::error_code error;
  fs::rename(temporary, target, error);
  if (error) fail(error.message());
}

}  // namespace armlab
