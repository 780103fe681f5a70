#include "models/expression_parser.h"

#include <charconv>
#include <cmath>
#include <string>

#include "models/expression_program.h"

namespace obsverify {
namespace {

struct FunctionInfo {
  std::string_view name;
  int arity;
};
constexpr FunctionInfo kFunctions[] = {
    {"sin", 1}, {"cos", 1},  {"tan", 1}, {"exp", 1}, {"log", 1}, {"tanh", 1}, {"sqrt", 1},
    {"abs", 1}, {"sign", 1}, {"sat", 1}, {"min", 2}, {"max", 2}, {"if", 3},
};

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsNameStart(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool IsNameChar(char c) { return IsNameStart(c) || IsDigit(c); }

// A recursive-descent parser; each nested call passes depth + 1, so a text nested deeper
// than kMaxExpressionDepth fails before the stack can overflow.
class Parser {
 public:
  Parser(std::string_view text, ExprTree* tree) : text_(text), tree_(tree) {}

  bool Run(std::string* error) {
    tree_->nodes.clear();
    tree_->root = Compare(0);
    SkipSpace();
    if (ok_ && pos_ < text_.size()) Fail(pos_, Unexpected());
    if (ok_ && tree_->root < 0) Fail(pos_, "empty expression");
    if (!ok_) *error = error_;
    return ok_;
  }

 private:
  void SkipSpace() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  }
  bool At(std::string_view s) {
    SkipSpace();
    return text_.substr(pos_, s.size()) == s;
  }
  std::string Unexpected() const {
    if (pos_ >= text_.size()) return "unexpected end";
    const auto c = static_cast<unsigned char>(text_[pos_]);
    if (c < 0x20 || c >= 0x7F) return "unexpected character";
    return std::string("unexpected '") + text_[pos_] + "'";
  }
  // `at` is a column for a syntax error; npos for an error of meaning (an arity).
  int Fail(std::size_t at, const std::string& what) {
    if (ok_)
      error_ = at == std::string_view::npos ? what : what + " at column " + std::to_string(at + 1);
    ok_ = false;
    return -1;
  }
  bool Deep(int depth) {
    if (depth <= kMaxExpressionDepth) return false;
    Fail(pos_, "nested deeper than the limit of " + std::to_string(kMaxExpressionDepth) +
                   " levels (kMaxExpressionDepth)");
    return true;
  }
  int Add(ExprKind kind, std::size_t begin, int a = -1, int b = -1) {
    ExprNode n;
    n.kind = kind;
    n.arg[0] = a;
    n.arg[1] = b;
    n.arg_count = (a >= 0) + (b >= 0);
    n.begin = static_cast<std::uint32_t>(begin);
    // pos_ may be past the spaces a look-ahead skipped; they are not the node's.
    std::size_t end = pos_;
    while (end > begin && (text_[end - 1] == ' ' || text_[end - 1] == '\t')) --end;
    n.end = static_cast<std::uint32_t>(end);
    tree_->nodes.push_back(n);
    return static_cast<int>(tree_->nodes.size()) - 1;
  }
  std::size_t Begin(int node) const { return tree_->nodes[node].begin; }

  int Compare(int depth) {
    if (Deep(depth)) return -1;
    const int a = Sum(depth);
    if (!ok_) return -1;
    ExprKind kind{};
    if (!CompareOp(&kind)) return a;
    const int b = Sum(depth);
    if (!ok_) return -1;
    const std::size_t here = pos_;
    ExprKind again{};
    if (CompareOp(&again)) return Fail(here, "comparisons do not chain; use parentheses");
    return Add(kind, Begin(a), a, b);
  }
  bool CompareOp(ExprKind* kind) {
    SkipSpace();
    if (At("<="))
      *kind = ExprKind::kLessEqual;
    else if (At(">="))
      *kind = ExprKind::kGreaterEqual;
    else if (At("<"))
      *kind = ExprKind::kLess;
    else if (At(">"))
      *kind = ExprKind::kGreater;
    else
      return false;
    pos_ += (*kind == ExprKind::kLessEqual || *kind == ExprKind::kGreaterEqual) ? 2 : 1;
    return true;
  }
  int Sum(int depth) {
    int a = Term(depth);
    while (ok_ && (At("+") || At("-"))) {
      const ExprKind kind = text_[pos_++] == '+' ? ExprKind::kAdd : ExprKind::kSub;
      const int b = Term(depth);
      if (!ok_) return -1;
      a = Add(kind, Begin(a), a, b);
    }
    return ok_ ? a : -1;
  }
  int Term(int depth) {
    int a = Unary(depth);
    while (ok_ && (At("*") || At("/"))) {
      const ExprKind kind = text_[pos_++] == '*' ? ExprKind::kMul : ExprKind::kDiv;
      const int b = Unary(depth);
      if (!ok_) return -1;
      a = Add(kind, Begin(a), a, b);
    }
    return ok_ ? a : -1;
  }
  int Unary(int depth) {
    if (At("-")) {
      if (Deep(depth + 1)) return -1;
      const std::size_t begin = pos_++;
      const int a = Unary(depth + 1);
      return ok_ ? Add(ExprKind::kNeg, begin, a) : -1;
    }
    return Power(depth);
  }
  int Power(int depth) {
    const int a = Primary(depth);
    if (!ok_ || !At("^")) return ok_ ? a : -1;
    ++pos_;
    if (Deep(depth + 1)) return -1;
    const int b = Unary(depth + 1);
    return ok_ ? Add(ExprKind::kPow, Begin(a), a, b) : -1;
  }
  int Primary(int depth) {
    SkipSpace();
    if (pos_ >= text_.size()) return Fail(pos_, "unexpected end");
    const std::size_t begin = pos_;
    const char c = text_[pos_];
    if (c == '(') {
      ++pos_;
      const int a = Compare(depth + 1);
      if (!ok_) return -1;
      if (!At(")")) return Fail(pos_, Unexpected() + ", expected ')'");
      ++pos_;
      // The parenthesised node keeps its operands; its text now includes the parentheses.
      tree_->nodes[a].begin = static_cast<std::uint32_t>(begin);
      tree_->nodes[a].end = static_cast<std::uint32_t>(pos_);
      return a;
    }
    if (IsDigit(c) || c == '.') return Number();
    if (IsNameStart(c)) return NameOrCall(depth);
    return Fail(pos_, Unexpected());
  }
  int Number();
  int NameOrCall(int depth);

  std::string_view text_;
  ExprTree* tree_;
  std::size_t pos_ = 0;
  bool ok_ = true;
  std::string error_;
};

// digits ['.' digits] [('e' | 'E') ['+' | '-'] digits], as a TOML float without underscores.
int Parser::Number() {
  const std::size_t begin = pos_;
  auto digits = [&] {
    const std::size_t from = pos_;
    while (pos_ < text_.size() && IsDigit(text_[pos_])) ++pos_;
    return pos_ > from;
  };
  if (!digits()) return Fail(begin, "a number starts with a digit");
  if (pos_ < text_.size() && text_[pos_] == '.') {
    ++pos_;
    if (!digits()) return Fail(pos_, "expected a digit after '.'");
  }
  if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
    ++pos_;
    if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
    if (!digits()) return Fail(pos_, "expected a digit in the exponent");
  }
  if (pos_ < text_.size() && (IsNameChar(text_[pos_]) || text_[pos_] == '.'))
    return Fail(pos_, Unexpected());
  double v = 0;
  const auto [end, ec] = std::from_chars(text_.data() + begin, text_.data() + pos_, v);
  if (ec != std::errc() || end != text_.data() + pos_ || !std::isfinite(v))
    return Fail(begin, "number out of range");
  const int n = Add(ExprKind::kNumber, begin);
  tree_->nodes[n].value = v;
  return n;
}

int Parser::NameOrCall(int depth) {
  const std::size_t begin = pos_;
  while (pos_ < text_.size() && IsNameChar(text_[pos_])) ++pos_;
  const std::string_view name = text_.substr(begin, pos_ - begin);
  const int arity = FunctionArity(name);
  if (!At("(")) {
    if (arity > 0) return Fail(begin, "function '" + std::string(name) + "' needs its arguments");
    const int n = Add(ExprKind::kSymbol, begin);
    tree_->nodes[n].name_begin = static_cast<std::uint32_t>(begin);
    tree_->nodes[n].name_length = static_cast<std::uint32_t>(name.size());
    return n;
  }
  if (arity == 0)
    return Fail(std::string_view::npos, "unknown function '" + std::string(name) + "'");
  ++pos_;
  int args[3] = {-1, -1, -1};
  int count = 0;
  for (;;) {
    const int a = Compare(depth + 1);
    if (!ok_) return -1;
    if (count < 3) args[count] = a;
    ++count;
    if (At(",")) {
      ++pos_;
      continue;
    }
    if (At(")")) break;
    return Fail(pos_, Unexpected() + ", expected ',' or ')'");
  }
  ++pos_;
  if (count != arity)
    return Fail(std::string_view::npos, std::string(name) + " takes " + std::to_string(arity) +
                                            (arity == 1 ? " argument" : " arguments") + ", given " +
                                            std::to_string(count));
  const int n = Add(ExprKind::kCall, begin, args[0], args[1]);
  ExprNode& node = tree_->nodes[n];
  node.arg[2] = args[2];
  node.arg_count = count;
  node.name_begin = static_cast<std::uint32_t>(begin);
  node.name_length = static_cast<std::uint32_t>(name.size());
  return n;
}

}  // namespace

int FunctionArity(std::string_view name) {
  for (const FunctionInfo& f : kFunctions)
    if (f.name == name) return f.arity;
  return 0;
}

bool ParseExpression(std::string_view text, ExprTree* tree, std::string* error) {
  if (text.size() > kMaxExpressionChars) {
    *error = "expression longer than the limit of " + std::to_string(kMaxExpressionChars) +
             " characters (kMaxExpressionChars)";
    return false;
  }
  return Parser(text, tree).Run(error);
}

}  // namespace obsverify
