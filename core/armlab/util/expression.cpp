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
  require(text.size() <= 4096, what + ": the expression is longer than 4096 characters");
  // muparser 2.3.3 (Debian 12) folds constant operands of && and || through a cast to int: undefined behaviour for
  // large or NaN operands (1&&acos(2)), and 0.5&&1 gives 0 while t&&1 at t = 0.5 gives 1. Rather than evaluate
  // inconsistently, the logical operators are refused; comparisons multiply as logic: (t>1)*(t<2), (a!=0)+(b!=0)>0.
  require(text.find("&&") == std::string::npos && text.find("||") == std::string::npos,
          what + ": " + quoteInput(text) + " uses && or ||, which ArmLab refuses (muparser 2.3.3 evaluates them "
                 "inconsistently); write (a)*(b) for 'and' and (a)+(b)>0 for 'or' of comparisons");
  try {
    impl_->parser.DefineVar("t", &impl_->t);
    impl_->parser.DefineConst("pi", 3.14159265358979323846);
    impl_->parser.SetExpr(text);
    impl_->t = 0.0;
    const double value = impl_->parser.Eval();
    require(std::isfinite(value), what + ": " + quoteInput(text) + " is not finite at t = 0");
  } catch (const mu::Parser::exception_type& error) {
    throw InputError(what + ": cannot parse " + quoteInput(text) + ": " + boundedMessage(error.GetMsg(), 200));
  }
}

TimeExpression::TimeExpression(const TimeExpression& other) : TimeExpression(other.text_, other.what_) {}

TimeExpression::~TimeExpression() = default;

double TimeExpression::operator()(double t) const {
  impl_->t = t;
  return impl_->parser.Eval();
}

}  // namespace armlab
