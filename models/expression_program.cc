#include "models/expression_program.h"

#include <cmath>
#include <optional>

#include "models/expression_opcode.h"
#include "models/model_enum_names.h"

namespace obsverify {
namespace {

double FreeSign(double x) { return x > 0 ? 1.0 : x < 0 ? -1.0 : x == 0 ? 0.0 : x; }

// The side of `in`'s site under `hold` (0: none held, or no hold).
int HeldSide(const Instruction& in, const SwitchHold* hold) {
  return hold == nullptr || in.site < 0 ? 0 : hold->side[in.site];
}

bool Overridden(const Instruction& in, const SwitchHold* hold) {
  if (hold == nullptr) return false;
  for (std::int32_t s : hold->override_sites)
    if (s == in.site) return true;
  return false;
}

// The value of a comparison held on side +1 (as where a > b) or -1 (as where a < b).
double HeldCompare(Opcode op, int side) {
  const bool greater = op == Opcode::kGreater || op == Opcode::kGreaterEqual;
  return (side > 0) == greater ? 1.0 : 0.0;
}

// Whether min or max takes its operand a: a max takes a where a > b, a min where a < b.
bool TakesA(const Instruction& in, double a, double b, const SwitchHold* hold) {
  const int side = HeldSide(in, hold);
  const bool a_greater = side != 0 ? side > 0 : a > b;
  return a_greater == (in.op == Opcode::kMax);
}

// One instruction's value. A held side of 0 leaves a sign, abs, min, max or comparison free;
// for sat it is the linear region.
inline double Value(const Instruction& in, const double* s, const SwitchHold* hold) {
  // Every operand slot is valid (an unused one is 0, the time): no branch before the switch.
  const double a = s[in.a], b = s[in.b];
  switch (in.op) {
    case Opcode::kConst:
      return in.value;
    case Opcode::kAdd:
      return a + b;
    case Opcode::kSub:
      return a - b;
    case Opcode::kMul:
      return a * b;
    case Opcode::kDiv:
      return a / b;
    case Opcode::kPow:
      return std::pow(a, b);
    case Opcode::kNeg:
      return -a;
    case Opcode::kSin:
      return std::sin(a);
    case Opcode::kCos:
      return std::cos(a);
    case Opcode::kTan:
      return std::tan(a);
    case Opcode::kExp:
      return std::exp(a);
    case Opcode::kLog:
      return std::log(a);
    case Opcode::kTanh:
      return std::tanh(a);
    case Opcode::kSqrt:
      return std::sqrt(a);
    case Opcode::kAbs: {
      const int side = HeldSide(in, hold);
      return side != 0 ? side * a : std::fabs(a);
    }
    case Opcode::kSign: {
      if (Overridden(in, hold)) return hold->override_value;
      const int side = HeldSide(in, hold);
      return side != 0 ? side : FreeSign(a);
    }
    case Opcode::kSat: {
      if (hold != nullptr) return HeldSide(in, hold) != 0 ? HeldSide(in, hold) : a;
      return a > 1 ? 1.0 : a < -1 ? -1.0 : a;
    }
    case Opcode::kMin:
    case Opcode::kMax:
      return TakesA(in, a, b, hold) ? a : b;
    case Opcode::kLess:
    case Opcode::kLessEqual:
    case Opcode::kGreater:
    case Opcode::kGreaterEqual: {
      const int side = HeldSide(in, hold);
      if (side != 0) return HeldCompare(in.op, side);
      if (in.op == Opcode::kLess) return a < b ? 1.0 : 0.0;
      if (in.op == Opcode::kLessEqual) return a <= b ? 1.0 : 0.0;
      if (in.op == Opcode::kGreater) return a > b ? 1.0 : 0.0;
      return a >= b ? 1.0 : 0.0;
    }
    case Opcode::kIf:
      return a != 0 ? b : s[in.c];
    case Opcode::kFma:
      return std::fma(a, b, s[in.c]);
    case Opcode::kFms:
      return std::fma(a, b, -s[in.c]);
    case Opcode::kFnma:
      return std::fma(-a, b, s[in.c]);
  }
  return 0;
}

// f'(a) of an instruction of one operand (of its held piece), or false for another one.
bool Slope(const Instruction& in, double a, double v, const SwitchHold* hold, double* slope) {
  switch (in.op) {
    case Opcode::kNeg:
      *slope = -1.0;
      return true;
    case Opcode::kSin:
      *slope = std::cos(a);
      return true;
    case Opcode::kCos:
      *slope = -std::sin(a);
      return true;
    case Opcode::kTan:
      *slope = 1.0 + v * v;
      return true;
    case Opcode::kExp:
      *slope = v;
      return true;
    case Opcode::kLog:
      *slope = 1.0 / a;
      return true;
    case Opcode::kTanh:
      *slope = 1.0 - v * v;
      return true;
    case Opcode::kSqrt:
      *slope = 0.5 / v;
      return true;
    case Opcode::kAbs: {
      const int side = HeldSide(in, hold);
      *slope = side != 0 ? side : FreeSign(a);
      return true;
    }
    case Opcode::kSat: {
      const bool linear = hold != nullptr ? HeldSide(in, hold) == 0 : !(a > 1 || a < -1);
      *slope = linear ? 1.0 : 0.0;
      return true;
    }
    default:
      return false;
  }
}

// The derivative row of one instruction, g[dst] from the rows of its operands; its value is
// already in s[in.dst].
void Derivative(const Instruction& in, const double* s, const SwitchHold* hold, double* g, int w) {
  double* d = g + static_cast<std::ptrdiff_t>(in.dst) * w;
  const double* da = g + static_cast<std::ptrdiff_t>(in.a) * w;
  const double* db = g + static_cast<std::ptrdiff_t>(in.b) * w;
  const double* dc = g + static_cast<std::ptrdiff_t>(in.c) * w;
  const double a = s[in.a], b = s[in.b], v = s[in.dst];
  double slope = 0;
  if (Slope(in, a, v, hold, &slope)) {
    for (int k = 0; k < w; ++k) d[k] = slope * da[k];
    return;
  }
  const double* pick = nullptr;  // min, max and if: the derivative of the operand taken
  switch (in.op) {
    case Opcode::kAdd:
      for (int k = 0; k < w; ++k) d[k] = da[k] + db[k];
      return;
    case Opcode::kSub:
      for (int k = 0; k < w; ++k) d[k] = da[k] - db[k];
      return;
    case Opcode::kMul:
      for (int k = 0; k < w; ++k) d[k] = da[k] * b + a * db[k];
      return;
    case Opcode::kDiv:
      for (int k = 0; k < w; ++k) d[k] = (da[k] - v * db[k]) / b;
      return;
    case Opcode::kPow:
      // A constant exponent (in these directions) keeps (-2)^2 differentiable: b a^(b-1) da.
      for (int k = 0; k < w; ++k)
        d[k] = db[k] != 0   ? v * (db[k] * std::log(a) + b * da[k] / a)
               : da[k] == 0 ? 0.0
                            : b * std::pow(a, b - 1) * da[k];
      return;
    case Opcode::kFma:
      for (int k = 0; k < w; ++k) d[k] = da[k] * b + a * db[k] + dc[k];
      return;
    case Opcode::kFms:
      for (int k = 0; k < w; ++k) d[k] = da[k] * b + a * db[k] - dc[k];
      return;
    case Opcode::kFnma:
      for (int k = 0; k < w; ++k) d[k] = dc[k] - da[k] * b - a * db[k];
      return;
    case Opcode::kMin:
    case Opcode::kMax:
      pick = TakesA(in, a, b, hold) ? da : db;
      break;
    case Opcode::kIf:
      pick = a != 0 ? db : dc;
      break;
    default:
      break;  // constants, sign, comparisons: 0
  }
  for (int k = 0; k < w; ++k) d[k] = pick != nullptr ? pick[k] : 0.0;
}

}  // namespace

std::string_view RealisationName(ExpressionRealisation r) { return NameOf(kRealisationNames, r); }

bool ParseRealisation(std::string_view word, ExpressionRealisation* r) {
  if (r == nullptr) return false;
  const std::optional<ExpressionRealisation> parsed = FromName(kRealisationNames, word);
  if (parsed) *r = *parsed;
  return parsed.has_value();
}

int ExpressionProgram::instruction_count(ExpressionRealisation r) const {
  return static_cast<int>(r == ExpressionRealisation::kFma ? fused_.size() : plain_.size());
}

void ExpressionProgram::Evaluate(ExpressionRealisation r, const SwitchHold* hold,
                                 double* slots) const {
  const std::vector<Instruction>& program = r == ExpressionRealisation::kFma ? fused_ : plain_;
  const Instruction* in = program.data();
  const Instruction* end = in + program.size();
  for (; in != end; ++in) slots[in->dst] = Value(*in, slots, hold);
}

void ExpressionProgram::EvaluateDual(ExpressionRealisation r, const SwitchHold* hold, double* slots,
                                     double* grads, int width) const {
  const std::vector<Instruction>& program = r == ExpressionRealisation::kFma ? fused_ : plain_;
  for (const Instruction& in : program) {
    slots[in.dst] = Value(in, slots, hold);
    Derivative(in, slots, hold, grads, width);
  }
}

std::int8_t ExpressionProgram::FreeSide(int site, const double* slots) const {
  const SwitchSite& s = sites_[static_cast<std::size_t>(site)];
  const double x = slots[s.witness_slot];
  if (s.kind == SwitchKind::kSat) return x > 1 ? 1 : x < -1 ? -1 : 0;
  return x > 0 ? 1 : x < 0 ? -1 : 0;
}

}  // namespace obsverify
