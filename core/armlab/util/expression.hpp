#pragma once
// A user-typed scalar expression of time t, parsed by muparser (pi and e are predefined as _pi, _e; sin, cos, exp,
// sqrt, abs, min, max, sign, the ternary ?: … are muparser built-ins).
#include <memory>
#include <string>

namespace armlab {

class TimeExpression {
 public:
  /// Throws InputError("<what>: <muparser message>") if the expression does not parse or is not finite at t = 0.
  TimeExpression(const std::string& text, const std::string& what);
  TimeExpression(const TimeExpression& other);
  TimeExpression& operator=(const TimeExpression&) = delete;
  ~TimeExpression();

  /// f(t). Not re-entrant (one parser per instance).
  double operator()(double t) const;
  const std::string& text() const { return text_; }

 private:
  struct Impl;
  std::string text_;
  std::string what_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace armlab
