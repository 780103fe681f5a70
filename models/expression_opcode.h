// The instruction set of ExpressionProgram (models/expression_program.h), shared by the
// compiler that emits it and the evaluator that runs it. dst = op(a, b, c).
#pragma once

#include <cstdint>

namespace obsverify {

enum class Opcode : std::uint8_t {
  kConst,  // value
  kAdd,
  kSub,
  kMul,
  kDiv,
  kPow,
  kNeg,
  kSin,
  kCos,
  kTan,
  kExp,
  kLog,
  kTanh,
  kSqrt,
  kAbs,   // site kAbs
  kSign,  // site kSign
  kSat,   // site kSat
  kMin,   // site kMinMax
  kMax,   // site kMinMax
  kLess,  // the comparisons: site kCompare
  kLessEqual,
  kGreater,
  kGreaterEqual,
  kIf,    // a != 0 ? b : c; site kCondition, or -1 when a is a comparison (its own site)
  kFma,   // the fused realisation only: fma(a, b, c)
  kFms,   // fma(a, b, -c): a*b - c
  kFnma,  // fma(-a, b, c): c - a*b
};

}  // namespace obsverify
