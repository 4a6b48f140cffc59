#include "math/expression.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <utility>

#include <muParser.h>

namespace flexmbd {

struct Expression::Impl {
  double t = 0.0;
  mu::Parser parser;

  explicit Impl(const std::string& text) {
    parser.DefineConst("pi", M_PI);
    parser.DefineVar("t", &t);
    parser.SetExpr(text);
    parser.Eval();  // throws on syntax errors and unknown names
  }
  double eval(double at) {
    t = at;
    return parser.Eval();
  }
};

namespace {
bool parsePlainNumber(const std::string& text, double& value) {
  const char* begin = text.c_str();
  char* end = nullptr;
  value = std::strtod(begin, &end);
  if (end == begin) return false;
  while (*end == ' ') ++end;
  return *end == '\0';
}
}  // namespace

Expression::Expression(const std::string& text) : text_(text) {
  if (parsePlainNumber(text, constant_value_)) {
    constant_ = true;
    return;
  }
  try {
    impl_ = std::make_unique<Impl>(text);
  } catch (const mu::Parser::exception_type& e) {
    throw std::invalid_argument(e.GetMsg());
  }
}

Expression::Expression(const Expression& other) : Expression(other.text_) {}

// (There is no move assignment: `*this = Expression(...)` would call this one again.)
Expression& Expression::operator=(const Expression& other) {
  if (this == &other) return *this;
  Expression copy(other.text_);
  text_ = std::move(copy.text_);
  constant_ = copy.constant_;
  constant_value_ = copy.constant_value_;
  impl_ = std::move(copy.impl_);
  return *this;
}

Expression::~Expression() = default;

double Expression::operator()(double t) {
  if (constant_) return constant_value_;
  return impl_->eval(t);
}

// Step for the difference stencils: balances truncation (h^4) against round-off.
static double stencilStep(double t) { return 1e-3 * std::max(1.0, std::abs(t)); }

double Expression::dt(double t) {
  if (constant_) return 0.0;
  const double h = stencilStep(t);
  auto& f = *this;
  return (f(t - 2 * h) - 8 * f(t - h) + 8 * f(t + h) - f(t + 2 * h)) / (12 * h);
}

double Expression::dt2(double t) {
  if (constant_) return 0.0;
  const double h = stencilStep(t);
  auto& f = *this;
  return (-f(t - 2 * h) + 16 * f(t - h) - 30 * f(t) + 16 * f(t + h) - f(t + 2 * h)) / (12 * h * h);
}

std::string Expression::check(const std::string& text) {
  try {
    Expression e(text);
    const double v = e(0.0);
    if (!std::isfinite(v)) return "is not finite at t = 0";
    return "";
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
}

}  // namespace flexmbd
