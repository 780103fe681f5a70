// The expressions of a model file (docs/model_files.md) compiled once, when the file is loaded,
// into one flat instruction sequence over numbered slots. An evaluation runs the instructions in
// order on a caller-owned slot array: no allocation, no tree walk, no virtual call per node.
//
// Slots [0, input_count()) are the inputs the caller writes before an evaluation (the time t,
// the states, the parameters; their order is the model file's, models/model_file.h). Every
// other slot is written by exactly one instruction, before any instruction reads it.
//
// Discontinuities are switch sites (SwitchSite): every sign, sat, abs, min, max, comparison
// and `if` condition. Each gives CVODE a witness (the value whose zero is the switching), and
// can be held on one side (SwitchHold) so that an event-locating solver integrates one smooth
// piece at a time (models/switching_mode.h).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace obsverify {

// Limits of the model-file language (docs/model_files.md, "Limits"). A file beyond one is
// refused at load time with the limit named.
inline constexpr std::size_t kMaxExpressionChars = 4096;  // one expression's text
inline constexpr int kMaxExpressionDepth = 64;            // nesting of operators and calls
inline constexpr int kMaxProgramInstructions = 65536;     // one model's whole program
inline constexpr int kMaxSwitchSites = 32;                // sites reachable from the equations

// The arithmetic realisations of the evaluator: two ways of rounding the same expressions
// (docs/model_files.md, "Realisations").
enum class ExpressionRealisation : std::uint8_t {
  kPlain,  // every operation rounded once, in the written order: a + b + c is (a + b) + c
  kFma,    // additionally a*b + c, c + a*b, a*b - c and c - a*b rounded once (std::fma) where
           // the product has no other use
};
std::string_view RealisationName(ExpressionRealisation r);  // "plain", "fma"
// nullptr-safe parse of "plain" / "fma"; false for any other word.
bool ParseRealisation(std::string_view word, ExpressionRealisation* r);

enum class SwitchKind : std::uint8_t {
  kSign,       // sign(a): witness a. Held side s (+1/-1) gives s; free: sign(0) = 0
  kAbs,        // abs(a): witness a. Held side s gives s*a
  kSat,        // sat(a) = clamp(a, -1, 1): witnesses a - 1 and a + 1. Held region -1, 0, +1
               // gives -1, a, +1
  kMinMax,     // min(a, b), max(a, b): witness a - b. Held side +1 takes the operand that wins
               // where a > b, -1 the other
  kCompare,    // a < b, a <= b, a > b, a >= b (0 or 1; also an if condition): witness a - b.
               // Held side +1 gives the value for a > b, -1 the value for a < b
  kCondition,  // if(c, x, y) with c not a comparison: witness c; not held (c != 0 selects x)
};

struct SwitchSite {
  SwitchKind kind = SwitchKind::kSign;
  std::int32_t witness_slot = -1;  // the slot holding the witness value (a, or a - b)
  bool dynamics = false;  // reachable from a state equation (only these are CVODE witnesses)
  std::string text;       // the witness as written: "xh1 - x1"
  std::string where;      // what it sits in: "equation xh1", "output u", "metric itae"
  int witness_count() const { return kind == SwitchKind::kSat ? 2 : 1; }
};

// A held mode: side[i] for site i (see SwitchKind; 0 for a kSat site is its linear region).
// The sites in `override_sites` (all kSign) take `override_value` instead: Filippov's
// equivalent value on a sliding surface.
struct SwitchHold {
  std::span<const std::int8_t> side;
  std::span<const std::int32_t> override_sites;
  double override_value = 0;
};

enum class Opcode : std::uint8_t;  // the instruction set: models/expression_opcode.h

struct Instruction {
  Opcode op{};
  std::int32_t dst = -1;
  std::int32_t a = -1, b = -1, c = -1;  // operand slots
  std::int32_t site = -1;               // the switch site of a discontinuous instruction
  double value = 0;                     // a constant
};

class ExpressionProgram {
 public:
  int input_count() const { return input_count_; }
  int slot_count() const { return slot_count_; }
  int instruction_count(ExpressionRealisation r) const;
  std::span<const SwitchSite> sites() const { return sites_; }

  // Runs every instruction on `slots` (slot_count() entries; the inputs set by the caller).
  // hold == nullptr: free evaluation, every site on its own value's side, sign(0) = 0.
  void Evaluate(ExpressionRealisation r, const SwitchHold* hold, double* slots) const;

  // Forward mode (dual numbers) over `width` directions: also grads[s * width + k] =
  // d slot s / d direction k. The caller seeds the input rows of `grads` (for the Jacobian:
  // e_j for state j, e_N for t, 0 for the parameters); every other row is written. The
  // derivative of a held site is that of its held piece (sign and comparisons: 0). Values are
  // those of Evaluate(r, hold, slots), bit for bit.
  void EvaluateDual(ExpressionRealisation r, const SwitchHold* hold, double* slots, double* grads,
                    int width) const;

  // The side site i's witness is on after an evaluation: +1, -1, or 0 on the switching itself
  // (kSat: the region -1, 0, +1).
  std::int8_t FreeSide(int site, const double* slots) const;

 private:
  friend class ExpressionCompiler;  // models/expression_program.cc builds programs
  int input_count_ = 0;
  int slot_count_ = 0;
  std::vector<Instruction> plain_, fused_;
  std::vector<SwitchSite> sites_;
};

}  // namespace obsverify
