#include "armlab/util/expression.hpp"

#include <cmath>

#include <muParser.h>

#include "armlab/util/error.hpp"

namespace armlab {

struct TimeExpression::Impl {
  mu::Parser parser;
  double t = 0.0;
};

TimeExpression::TimeExpression(const std::string& text, const std::string& what)
    : text_(text), what_(what), impl_(std::make_unique<Impl>()) {
  require(!text.empty(), what + ": empty expression");
  try {
    impl_->parser.DefineVar("t", &impl_->t);
    impl_->parser.DefineConst("pi", 3.14159265358979323846);
    impl_->parser.SetExpr(text);
    impl_->t = 0.0;
    const double value = impl_->parser.Eval();
    require(std::isfinite(value), what + ": \"" + text + "\" is not finite at t = 0");
  } catch (const mu::Parser::exception_type& error) {
    throw InputError(what + ": cannot parse \"" + text + "\": " + error.GetMsg());
  }
}

TimeExpression::TimeExpression(const TimeExpression& other) : TimeExpression(other.text_, other.what_) {}

TimeExpression::~TimeExpression() = default;

double TimeExpression::operator()(double t) const {
  impl_->t = t;
  return impl_->parser.Eval();
}

}  // namespace armlab
