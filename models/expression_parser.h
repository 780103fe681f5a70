// The syntax of one model-file expression (docs/model_files.md, "Expressions"), parsed into a
// small tree that the compiler (models/expression_compiler.h) turns into instructions:
//
//   compare := sum (('<' | '<=' | '>' | '>=') sum)?     (comparisons do not chain)
//   sum     := term (('+' | '-') term)*
//   term    := unary (('*' | '/') unary)*
//   unary   := '-' unary | power                      (-x^2 is -(x^2))
//   power   := primary ('^' unary)?                   (right-associative: 2^3^2 is 2^9)
//   primary := number | name | name '(' compare (',' compare)* ')' | '(' compare ')'
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace obsverify {

enum class ExprKind : std::uint8_t {
  kNumber,
  kSymbol,
  kNeg,
  kAdd,
  kSub,
  kMul,
  kDiv,
  kPow,
  kLess,
  kLessEqual,
  kGreater,
  kGreaterEqual,
  kCall,
};

struct ExprNode {
  ExprKind kind = ExprKind::kNumber;
  std::int32_t arg[3] = {-1, -1, -1};  // operand nodes (a call's arguments)
  std::int32_t arg_count = 0;
  double value = 0;  // kNumber
  // kSymbol, kCall: where the name is in the text (offsets, so that the tree stays valid
  // when the string holding the text moves).
  std::uint32_t name_begin = 0, name_length = 0;
  std::uint32_t begin = 0, end = 0;  // the node's characters in the text, with parentheses
};

// The name of a kSymbol or kCall node of a tree parsed from `text`.
inline std::string_view ExprName(const ExprNode& n, std::string_view text) {
  return text.substr(n.name_begin, n.name_length);
}

// A parsed expression: nodes[root] is the whole; every operand precedes its parent.
struct ExprTree {
  std::vector<ExprNode> nodes;
  std::int32_t root = -1;
};

// Parses `text` (at most kMaxExpressionChars, nested at most kMaxExpressionDepth). On failure
// false and *error without the expression: "unexpected ')' at column 7".
bool ParseExpression(std::string_view text, ExprTree* tree, std::string* error);

// The number of arguments function `name` takes, or 0 for a name that is not a function.
int FunctionArity(std::string_view name);

}  // namespace obsverify
