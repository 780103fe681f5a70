// Builds an ExpressionProgram (models/expression_program.h) from parsed expressions
// (models/expression_parser.h): the plain instruction sequence in the written order, then the
// fused one by a peephole over it (docs/model_files.md, "Realisations").
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "models/expression_parser.h"
#include "models/expression_program.h"

namespace obsverify {

// The slot a symbol names, or -1 for a name that is none.
using SymbolLookup = std::function<int(std::string_view name)>;

// Whether node `exponent` of `tree` is the literal 2 (a^2 compiles to the product a*a).
bool IsSquareExponent(const ExprTree& tree, int exponent);

class ExpressionCompiler {
 public:
  explicit ExpressionCompiler(int input_count);

  // Emits `tree` (parsed from `text`); its sites are "in" `where` ("equation x2") and
  // reachable from the equations when `dynamics`. Returns the slot of its value (an input's
  // own slot when the expression is a bare symbol), or -1 with *error: "unknown symbol 'Fcc'",
  // or the program grown past kMaxProgramInstructions.
  int Compile(const ExprTree& tree, std::string_view text, std::string_view where, bool dynamics,
              const SymbolLookup& lookup, std::string* error);

  // The number of sites emitted so far, and whether each is `dynamics`.
  const std::vector<SwitchSite>& sites() const { return sites_; }

  // Moves the program out (the compiler is spent).
  ExpressionProgram Finish();

 private:
  int Emit(Opcode op, int a = -1, int b = -1, int c = -1, int site = -1, double value = 0);
  int Site(SwitchKind kind, int witness, std::string text, std::string_view where, bool dynamics);
  int EmitCall(const ExprNode& n, const std::vector<int>& slot, const ExprTree& tree,
               std::string_view text, std::string_view where, bool dynamics);
  void Fuse();

  int input_count_;
  int slot_count_;
  // Whether the exponent node is the literal 2 and its constant the last instruction (slot b).
  bool IsSquare(const ExprTree& tree, int exponent, int b) const {
    return IsSquareExponent(tree, exponent) && !plain_.empty() && plain_.back().dst == b &&
           !overflow_;
  }
  bool overflow_ = false;
  std::vector<Instruction> plain_, fused_;
  std::vector<SwitchSite> sites_;
  std::vector<int> results_;  // slots read from outside the program (kept by the peephole)
};

}  // namespace obsverify
