#include "models/expression_compiler.h"

#include <algorithm>
#include <numbers>
#include <utility>

#include "models/expression_opcode.h"

namespace obsverify {
namespace {

std::string_view NodeText(const ExprTree& tree, int node, std::string_view text) {
  const ExprNode& n = tree.nodes[node];
  return text.substr(n.begin, n.end - n.begin);
}

Opcode BinaryOpcode(ExprKind kind) {
  switch (kind) {
    case ExprKind::kAdd:
      return Opcode::kAdd;
    case ExprKind::kSub:
      return Opcode::kSub;
    case ExprKind::kMul:
      return Opcode::kMul;
    case ExprKind::kDiv:
      return Opcode::kDiv;
    case ExprKind::kPow:
      return Opcode::kPow;
    case ExprKind::kLess:
      return Opcode::kLess;
    case ExprKind::kLessEqual:
      return Opcode::kLessEqual;
    case ExprKind::kGreater:
      return Opcode::kGreater;
    default:
      return Opcode::kGreaterEqual;
  }
}

bool IsComparison(ExprKind kind) {
  return kind == ExprKind::kLess || kind == ExprKind::kLessEqual || kind == ExprKind::kGreater ||
         kind == ExprKind::kGreaterEqual;
}

struct UnaryFunction {
  std::string_view name;
  Opcode op;
};
constexpr UnaryFunction kSmooth[] = {
    {"sin", Opcode::kSin}, {"cos", Opcode::kCos},   {"tan", Opcode::kTan},   {"exp", Opcode::kExp},
    {"log", Opcode::kLog}, {"tanh", Opcode::kTanh}, {"sqrt", Opcode::kSqrt},
};

}  // namespace

bool IsSquareExponent(const ExprTree& tree, int exponent) {
  const ExprNode& e = tree.nodes[exponent];
  return e.kind == ExprKind::kNumber && e.value == 2.0;
}

ExpressionCompiler::ExpressionCompiler(int input_count)
    : input_count_(input_count), slot_count_(input_count) {}

int ExpressionCompiler::Emit(Opcode op, int a, int b, int c, int site, double value) {
  if (plain_.size() >= static_cast<std::size_t>(kMaxProgramInstructions)) {
    overflow_ = true;
    return 0;  // a valid slot, so that the caller can finish the expression before failing
  }
  Instruction in;
  in.op = op;
  in.dst = slot_count_++;
  // An unused operand reads slot 0, so that the evaluator loads operands without a test.
  in.a = std::max(a, 0);
  in.b = std::max(b, 0);
  in.c = std::max(c, 0);
  in.site = site;
  in.value = value;
  plain_.push_back(in);
  return in.dst;
}

int ExpressionCompiler::Site(SwitchKind kind, int witness, std::string text, std::string_view where,
                             bool dynamics) {
  SwitchSite s;
  s.kind = kind;
  s.witness_slot = witness;
  s.dynamics = dynamics;
  s.text = std::move(text);
  s.where = std::string(where);
  sites_.push_back(std::move(s));
  return static_cast<int>(sites_.size()) - 1;
}

int ExpressionCompiler::EmitCall(const ExprNode& n, const std::vector<int>& slot,
                                 const ExprTree& tree, std::string_view text,
                                 std::string_view where, bool dynamics) {
  const int a = slot[n.arg[0]];
  const std::string_view name = ExprName(n, text);
  for (const UnaryFunction& f : kSmooth)
    if (name == f.name) return Emit(f.op, a);
  const std::string arg_text(NodeText(tree, n.arg[0], text));
  if (name == "abs")
    return Emit(Opcode::kAbs, a, -1, -1, Site(SwitchKind::kAbs, a, arg_text, where, dynamics));
  if (name == "sign")
    return Emit(Opcode::kSign, a, -1, -1, Site(SwitchKind::kSign, a, arg_text, where, dynamics));
  if (name == "sat")
    return Emit(Opcode::kSat, a, -1, -1, Site(SwitchKind::kSat, a, arg_text, where, dynamics));
  const int b = slot[n.arg[1]];
  if (name == "min" || name == "max") {
    const int w = Emit(Opcode::kSub, a, b);
    const int site =
        Site(SwitchKind::kMinMax, w, arg_text + " - " + std::string(NodeText(tree, n.arg[1], text)),
             where, dynamics);
    return Emit(name == "min" ? Opcode::kMin : Opcode::kMax, a, b, -1, site);
  }
  // if(c, x, y): a comparison as condition is already its own site.
  const int site = IsComparison(tree.nodes[n.arg[0]].kind)
                       ? -1
                       : Site(SwitchKind::kCondition, a, arg_text, where, dynamics);
  return Emit(Opcode::kIf, a, b, slot[n.arg[2]], site);
}

// The nodes come operands first, so one pass in order emits every operand before its use.
int ExpressionCompiler::Compile(const ExprTree& tree, std::string_view text, std::string_view where,
                                bool dynamics, const SymbolLookup& lookup, std::string* error) {
  std::vector<int> slot(tree.nodes.size(), -1);
  for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
    const ExprNode& n = tree.nodes[i];
    switch (n.kind) {
      case ExprKind::kNumber:
        slot[i] = Emit(Opcode::kConst, -1, -1, -1, -1, n.value);
        break;
      case ExprKind::kSymbol:
        if (ExprName(n, text) == "pi") {
          slot[i] = Emit(Opcode::kConst, -1, -1, -1, -1, std::numbers::pi);
          break;
        }
        slot[i] = lookup(ExprName(n, text));
        if (slot[i] < 0) {
          *error = "unknown symbol '" + std::string(ExprName(n, text)) + "'";
          return -1;
        }
        break;
      case ExprKind::kNeg:
        slot[i] = Emit(Opcode::kNeg, slot[n.arg[0]]);
        break;
      case ExprKind::kCall:
        slot[i] = EmitCall(n, slot, tree, text, where, dynamics);
        break;
      default: {
        const int a = slot[n.arg[0]], b = slot[n.arg[1]];
        if (n.kind == ExprKind::kPow && IsSquare(tree, n.arg[1], b)) {
          // a^2 is the product a*a, rounded once (docs/model_files.md, "Expressions"): the
          // exponent's constant, emitted just before, is dropped.
          plain_.pop_back();
          --slot_count_;
          slot[i] = Emit(Opcode::kMul, a, a);
          break;
        }
        if (!IsComparison(n.kind)) {
          slot[i] = Emit(BinaryOpcode(n.kind), a, b);
          break;
        }
        const int w = Emit(Opcode::kSub, a, b);
        const int site = Site(SwitchKind::kCompare, w,
                              std::string(NodeText(tree, n.arg[0], text)) + " - " +
                                  std::string(NodeText(tree, n.arg[1], text)),
                              where, dynamics);
        slot[i] = Emit(BinaryOpcode(n.kind), a, b, -1, site);
      }
    }
    if (overflow_) {
      *error = "the model's program is longer than the limit of " +
               std::to_string(kMaxProgramInstructions) + " instructions (kMaxProgramInstructions)";
      return -1;
    }
  }
  const int result = slot[tree.root];
  results_.push_back(result);
  return result;
}

// a*b + c, c + a*b -> fma(a, b, c); a*b - c -> fma(a, b, -c); c - a*b -> fma(-a, b, c), when
// the product is read by that Add or Sub only (no other instruction, site or result). With two
// such products the left one is fused. The product's instruction is then dropped.
void ExpressionCompiler::Fuse() {
  std::vector<int> uses(slot_count_, 0), producer(slot_count_, -1);
  for (std::size_t i = 0; i < plain_.size(); ++i) {
    const Instruction& in = plain_[i];
    producer[in.dst] = static_cast<int>(i);
    for (int s : {in.a, in.b, in.c})
      if (s >= 0) ++uses[s];
  }
  for (int s : results_) uses[s] += 2;
  for (const SwitchSite& s : sites_) uses[s.witness_slot] += 2;
  auto single_product = [&](int s) {
    const int p = producer[s];
    return p >= 0 && plain_[p].op == Opcode::kMul && uses[s] == 1 ? p : -1;
  };
  std::vector<bool> dropped(plain_.size(), false);
  std::vector<Instruction> fused = plain_;
  for (Instruction& in : fused) {
    if (in.op != Opcode::kAdd && in.op != Opcode::kSub) continue;
    const bool add = in.op == Opcode::kAdd;
    int p = single_product(in.a);
    int other = in.b;
    Opcode op = add ? Opcode::kFma : Opcode::kFms;
    if (p < 0) {
      p = single_product(in.b);
      other = in.a;
      op = add ? Opcode::kFma : Opcode::kFnma;
    }
    if (p < 0) continue;
    in.op = op;
    in.a = plain_[p].a;
    in.b = plain_[p].b;
    in.c = other;
    dropped[p] = true;
  }
  fused_.clear();
  for (std::size_t i = 0; i < fused.size(); ++i)
    if (!dropped[i]) fused_.push_back(fused[i]);
}

ExpressionProgram ExpressionCompiler::Finish() {
  Fuse();
  ExpressionProgram p;
  p.input_count_ = input_count_;
  p.slot_count_ = slot_count_;
  p.plain_ = std::move(plain_);
  p.fused_ = std::move(fused_);
  p.sites_ = std::move(sites_);
  return p;
}

}  // namespace obsverify
