#include "models/expression_program.h"

namespace obsverify {

enum class Opcode : std::uint8_t { kConst };

std::string_view RealisationName(ExpressionRealisation r) {
  return r == ExpressionRealisation::kFma ? "fma" : "plain";
}

bool ParseRealisation(std::string_view word, ExpressionRealisation* r) {
  if (word == "plain") {
    *r = ExpressionRealisation::kPlain;
  } else if (word == "fma") {
    *r = ExpressionRealisation::kFma;
  } else {
    return false;
  }
  return true;
}

int ExpressionProgram::instruction_count(ExpressionRealisation r) const {
  return static_cast<int>(r == ExpressionRealisation::kFma ? fused_.size() : plain_.size());
}

void ExpressionProgram::Evaluate(ExpressionRealisation, const SwitchHold*, double*) const {}
void ExpressionProgram::EvaluateDual(ExpressionRealisation, const SwitchHold*, double*, double*,
                                     int) const {}
std::int8_t ExpressionProgram::FreeSide(int, const double*) const { return 0; }

}  // namespace obsverify
