#pragma once
#include <stdexcept>
#include <string>

namespace armlab {

/// Thrown for invalid user input (scenario, gains, options). The message names the offending key or value.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws InputError(message) unless `condition` holds.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw InputError(message);
}
/// The same for a literal message: no std::string is built unless it throws. Checks in the integrator's inner loop
/// (controllers evaluated four times per RK4 step) took a malloc and a free per call through the overload above.
inline void require(bool condition, const char* message) {
  if (!condition) throw InputError(message);
}

}  // namespace armlab
