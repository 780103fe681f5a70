#include "studies/spec/expression.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>

#include "models/plant.h"
#include "studies/spec/user_text.h"

namespace obsverify {
namespace {

std::optional<double> NamedConstant(std::string_view name) {
  constexpr PlantParams p = PlantParams::Pendulum();
  constexpr PlantParams r = PlantParams::Rig();
  if (name == "pi") return std::numbers::pi;
  if (name == "pendulum.J") return p.J;
  if (name == "pendulum.th1") return p.th1;
  if (name == "pendulum.th2") return p.th2;
  if (name == "pendulum.mlg") return p.mlg;
  if (name == "pendulum.vt") return p.vt;
  if (name == "pendulum.u_max") return p.u_max;
  if (name == "rig.J") return r.J;
  if (name == "rig.b") return r.th1;
  if (name == "rig.c") return r.th2;
  if (name == "rig.vt") return r.vt;
  return std::nullopt;
}

// Recursive-descent parser that evaluates as it parses. With evaluate_ = false it only checks
// the syntax and collects references.
class Parser {
 public:
  Parser(std::string_view s, const ReferenceResolver* resolve,
         std::vector<ExpressionReference>* refs)
      : s_(s), resolve_(resolve), refs_(refs) {}

  std::optional<double> Parse(std::string* error) {
    const double v = Expr();
    Skip();
    if (error_.empty() && pos_ != s_.size()) Fail("unexpected '" + std::string(1, s_[pos_]) + "'");
    if (!error_.empty()) {
      if (error != nullptr) *error = error_;
      return std::nullopt;
    }
    if (resolve_ != nullptr && !std::isfinite(v)) {
      if (error != nullptr) *error = "expression '" + Shown() + "' is not finite";
      return std::nullopt;
    }
    return v;
  }

 private:
  void Fail(const std::string& why) {
    if (error_.empty())
      error_ = "expression '" + Shown() + "' at " + std::to_string(pos_ + 1) + ": " + why;
  }
  // The expression as quoted in an error: a long one is cut, so the error stays one short line.
  std::string Shown() const {
    constexpr std::size_t kShown = 60;
    if (s_.size() <= kShown) return std::string(s_);
    return std::string(s_.substr(0, kShown)) + "...";
  }
  // One more level of nesting (a parenthesis, a unary minus, a power or a function call):
  // false, with the error set, past kMaxFormulaDepth, so that no input can exhaust the stack.
  bool Enter() {
    if (depth_ < kMaxFormulaDepth) {
      ++depth_;
      return true;
    }
    Fail("nested deeper than " + std::to_string(kMaxFormulaDepth) +
         " levels (parentheses, unary minus signs, powers and function calls)");
    return false;
  }
  void Leave() { --depth_; }
  void Skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool Eat(char c) {
    Skip();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }

  double Expr() {
    double v = Term();
    while (error_.empty()) {
      if (Eat('+')) {
        v += Term();
      } else if (Eat('-')) {
        v -= Term();
      } else {
        break;
      }
    }
    return v;
  }
  double Term() {
    double v = Power();
    while (error_.empty()) {
      if (Eat('*')) {
        v *= Power();
      } else if (Eat('/')) {
        v /= Power();
      } else {
        break;
      }
    }
    return v;
  }
  double Power() {
    const double base = Unary();
    if (!Eat('^') || !Enter()) return base;
    const double v = std::pow(base, Power());
    Leave();
    return v;
  }
  double Unary() {
    if (!Eat('-')) return Primary();
    if (!Enter()) return 0;
    const double v = -Unary();
    Leave();
    return v;
  }
  double Primary() {
    Skip();
    if (pos_ >= s_.size()) {
      Fail("unexpected end");
      return 0;
    }
    const char c = s_[pos_];
    if (c == '(') {
      ++pos_;
      if (!Enter()) return 0;
      const double v = Expr();
      Leave();
      if (!Eat(')')) Fail("missing ')'");
      return v;
    }
    if (c == '[' || c == '{') return Reference(c == '[' ? ']' : '}');
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return Number();
    if (std::isalpha(static_cast<unsigned char>(c))) return Name();
    Fail("unexpected '" + std::string(1, c) + "'");
    return 0;
  }
  double Number() {
    double v = 0;
    const auto [ptr, ec] = std::from_chars(s_.data() + pos_, s_.data() + s_.size(), v);
    if (ec != std::errc()) {
      Fail("bad number");
      return 0;
    }
    pos_ = static_cast<std::size_t>(ptr - s_.data());
    return v;
  }
  double Reference(char close) {
    const std::size_t start = ++pos_;
    const std::size_t end = s_.find(close, start);
    if (end == std::string_view::npos) {
      Fail(std::string("missing '") + close + "'");
      return 0;
    }
    ExpressionReference ref{
        close == ']' ? ExpressionReference::Kind::kMeasured : ExpressionReference::Kind::kPublished,
        std::string(s_.substr(start, end - start))};
    pos_ = end + 1;
    if (ref.name.empty()) {
      Fail("empty reference");
      return 0;
    }
    if (refs_ != nullptr) refs_->push_back(ref);
    if (resolve_ == nullptr) return 1;
    std::string why;
    const auto v = (*resolve_)(ref, &why);
    if (!v) {
      Fail(why.empty() ? "cannot resolve '" + EchoText(ref.name) + "'" : why);
      return 0;
    }
    return *v;
  }
  double Name() {
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) ||
                                s_[pos_] == '_' || s_[pos_] == '.'))
      ++pos_;
    const std::string name(s_.substr(start, pos_ - start));
    if (!Eat('(')) {
      const auto v = NamedConstant(name);
      if (!v) Fail("unknown name '" + EchoText(name) + "'");
      return v.value_or(0);
    }
    if (!Enter()) return 0;
    std::vector<double> args{Expr()};
    while (error_.empty() && Eat(',')) args.push_back(Expr());
    Leave();
    if (!Eat(')')) Fail("missing ')' after the arguments of " + name);
    return Call(name, args);
  }
  double Call(const std::string& f, const std::vector<double>& a) {
    auto arity = [&](std::size_t n) {
      if (a.size() == n) return true;
      Fail(f + "() takes " + std::to_string(n) + " argument(s)");
      return false;
    };
    if (f == "min" || f == "max" || f == "pow") {
      if (!arity(2)) return 0;
      return f == "min"   ? std::min(a[0], a[1])
             : f == "max" ? std::max(a[0], a[1])
                          : std::pow(a[0], a[1]);
    }
    using Fn = double (*)(double);
    static constexpr std::pair<const char*, Fn> kUnary[] = {
        {"sqrt", [](double x) { return std::sqrt(x); }},
        {"exp", [](double x) { return std::exp(x); }},
        {"log", [](double x) { return std::log(x); }},
        {"log10", [](double x) { return std::log10(x); }},
        {"sin", [](double x) { return std::sin(x); }},
        {"cos", [](double x) { return std::cos(x); }},
        {"tan", [](double x) { return std::tan(x); }},
        {"tanh", [](double x) { return std::tanh(x); }},
        {"atanh", [](double x) { return std::atanh(x); }},
        {"abs", [](double x) { return std::abs(x); }},
    };
    for (const auto& [name, fn] : kUnary) {
      if (f == name) return arity(1) ? fn(a[0]) : 0;
    }
    Fail("unknown function '" + EchoText(f) + "'");
    return 0;
  }

  std::string_view s_;
  const ReferenceResolver* resolve_;
  std::vector<ExpressionReference>* refs_;
  std::size_t pos_ = 0;
  int depth_ = 0;
  std::string error_;
};

}  // namespace

bool CheckExpression(std::string_view expr, std::vector<ExpressionReference>* refs,
                     std::string* error) {
  return Parser(expr, nullptr, refs).Parse(error).has_value();
}

std::optional<double> EvaluateExpression(std::string_view expr, const ReferenceResolver& resolve,
                                         std::string* error) {
  return Parser(expr, &resolve, nullptr).Parse(error);
}

}  // namespace obsverify
