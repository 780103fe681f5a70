// A small arithmetic language for derived quantities and claims, so that a figure such as
// "J/b = 0.26 s" or "(mlg sin 0.3)^2 * 58 s" is measured by a formula written next to the claim
// rather than by code that knows about it.
//
//   expr    := term (('+' | '-') term)*
//   term    := power (('*' | '/') power)*
//   power   := unary ('^' power)?              (right-associative)
//   unary   := '-' unary | primary
//   primary := number | name | name '(' expr (',' expr)* ')' | '(' expr ')'
//            | '[' reference ']'               a measured value, e.g. [table2/kv1100_ii.ise]
//            | '{' reference '}'               a published value, e.g. {table2.ii.kv1100}
// Functions: sqrt exp log log10 sin cos tan tanh atanh abs min max pow.
// Names: pi, and the model constants pendulum.{J,th1,th2,mlg,vt,u_max} and
// rig.{J,b,c,vt} taken from the code (PlantParams), not retyped.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace obsverify {

// Deepest nesting of parentheses, unary minus signs, powers and function calls together
// (docs/study_format.md): the parser recurses once per level, and an expression nested deeper
// (25,000 '(' overflowed the stack) is an error rather than a crash.
inline constexpr int kMaxFormulaDepth = 256;

struct ExpressionReference {
  enum class Kind { kMeasured, kPublished };
  Kind kind;
  std::string name;
};

// Returns the value of a reference, or nullopt with *why set.
using ReferenceResolver =
    std::function<std::optional<double>(const ExpressionReference&, std::string* why)>;

// Syntax check only (used when a file is loaded); lists the references it contains.
bool CheckExpression(std::string_view expr, std::vector<ExpressionReference>* refs,
                     std::string* error);

// Evaluates; nullopt with *error on a syntax error, an unresolved reference or a non-finite
// result.
std::optional<double> EvaluateExpression(std::string_view expr, const ReferenceResolver& resolve,
                                         std::string* error);

}  // namespace obsverify
