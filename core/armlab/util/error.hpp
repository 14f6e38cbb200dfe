#pragma once
#include <stdexcept>
#include <string>
#include <string_view>

namespace armlab {

/// Thrown for invalid user input (scenario, gains, options). The message names the offending key or value.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Thrown when an output (a file, standard output) could not be written completely. Whatever was there before is
/// left as it was; the message names the path and the cause. The CLI maps it to its own exit code (kExitOutput).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Exit codes shared by every ArmLab command (README "Exit codes", each command's --help).
inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitRunFailed = 3;
inline constexpr int kExitOutput = 4;

/// Throws InputError(message) unless `condition` holds.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw InputError(message);
}
/// The same for a literal message: no std::string is built unless it throws. Checks in the integrator's inner loop
/// (controllers evaluated four times per RK4 step) took a malloc and a free per call through the overload above.
inline void require(bool condition, const char* message) {
  if (!condition) throw InputError(message);
}

/// User input quoted for an error message: "text", cut to at most `limit` bytes (on a UTF-8 boundary) with "…" and
/// the full length appended, and control characters shown as '?', so that a 5 MB name never becomes a 5 MB line.
std::string quoteInput(std::string_view text, std::size_t limit = 80);

/// A whole message cut to `limit` bytes: the last guard before a message reaches the terminal.
std::string boundedMessage(std::string_view message, std::size_t limit = 600);

}  // namespace armlab
