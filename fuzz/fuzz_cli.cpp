// Fuzz target: the IK and LMI command-line parsers. The first byte picks the command, the rest is split at NUL or
// newline into arguments; a bad command line must end in InputError naming the option.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "armlab/util/error.hpp"
#include "cli_options.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::vector<std::string> args(1);
  for (std::size_t i = 1; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\0' || c == '\n') args.emplace_back();
    else args.back() += c;
  }
  try {
    if (data[0] & 1) armlab::cli::checkIkArguments(args);
    else armlab::cli::checkLmiArguments(args);
  } catch (const armlab::InputError&) {
  }
  return 0;
}
