// Fuzz target: any bytes as a user-typed expression of t (trajectories and disturbances, muparser). Parsing must
// end in InputError or an expression that evaluates without undefined behaviour at any t.
#include <cstddef>
#include <cstdint>
#include <string>

#include "armlab/util/error.hpp"
#include "armlab/util/expression.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const armlab::TimeExpression expression(text, "fuzz");
    for (double t : {0.0, 0.5, 1.0, -3.0, 1e6, 1e-300}) (void)expression(t);
  } catch (const armlab::InputError&) {
  }
  return 0;
}
