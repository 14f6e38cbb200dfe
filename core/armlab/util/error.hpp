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

}  // namespace armlab
