// The model-file language (docs/model_files.md): the expression parser, the compiled program
// (values, realisations, derivatives, held sides, sites) and the loader with its errors.
#include "models/model_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <numbers>
#include <string>
#include <vector>

#include "models/expression_compiler.h"
#include "models/expression_parser.h"
#include "models/expression_program.h"

// Counts the allocations of the whole test binary, so that a test can show that a stretch of
// code allocates nothing.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
// GCC sees the library's operator new beside this free() when it inlines; the pair is ours.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace obsverify {
namespace {

// Inputs of the programs compiled here: t, x, y, z, w in slots 0..4.
constexpr const char* kInputs[] = {"t", "x", "y", "z", "w"};
constexpr int kInputCount = 5;

int Lookup(std::string_view name) {
  for (int i = 0; i < kInputCount; ++i)
    if (name == kInputs[i]) return i;
  return -1;
}

struct Compiled {
  ExpressionProgram program;
  std::vector<int> results;
  std::string error;
};

// Compiles each expression as its own result; `dynamics` for all of them.
Compiled CompileAll(const std::vector<std::string>& texts) {
  Compiled c;
  ExpressionCompiler compiler(kInputCount);
  for (const std::string& text : texts) {
    ExprTree tree;
    if (!ParseExpression(text, &tree, &c.error)) return c;
    const int slot = compiler.Compile(tree, text, "output e", true, Lookup, &c.error);
    if (slot < 0) return c;
    c.results.push_back(slot);
  }
  c.program = compiler.Finish();
  return c;
}

std::vector<double> Slots(const ExpressionProgram& p, std::vector<double> inputs) {
  inputs.resize(static_cast<std::size_t>(p.slot_count()), std::nan(""));
  return inputs;
}

double Eval(const std::string& text, std::vector<double> inputs = {0, 0, 0, 0, 0},
            ExpressionRealisation r = ExpressionRealisation::kPlain,
            const SwitchHold* hold = nullptr) {
  Compiled c = CompileAll({text});
  EXPECT_EQ(c.error, "") << text;
  if (!c.error.empty()) return std::nan("");
  std::vector<double> s = Slots(c.program, inputs);
  c.program.Evaluate(r, hold, s.data());
  return s[static_cast<std::size_t>(c.results[0])];
}

std::string ParseError(const std::string& text) {
  ExprTree tree;
  std::string error;
  if (ParseExpression(text, &tree, &error)) return "(parsed)";
  return error;
}

TEST(ExpressionProgram, PrecedenceAndAssociativity) {
  struct Case {
    const char* text;
    double value;
  };
  const Case cases[] = {
      {"2^3^2", 512},         {"-2^2", -4},       {"1-2-3", -4},          {"8/4/2", 1},
      {"2*3+4", 10},          {"2+3*4", 14},      {"-2*3", -6},           {"2^-1", 0.5},
      {"-x^2", -9},           {"(1+2)*3", 9},     {"2*-3", -6},           {"--x", 3},
      {"2^3*2", 16},          {"12/2*3", 18},     {"1.5e3", 1500},        {"25E-1", 2.5},
      {"1 < 2", 1},           {"2 <= 2", 1},      {"3 > 4", 0},           {"3 >= 3", 1},
      {"1 + 1 < 3", 1},       {"(1 < 2) + 1", 2}, {"if(1 < 2, 3, 4)", 3}, {"if(0, 3, 4)", 4},
      {"if(x - 3, 5, 6)", 6}, {"if(x, 5, 6)", 5}, {"min(2, x)", 2},       {"max(2, x)", 3},
      {"t + x", 3},
  };
  for (const Case& c : cases) EXPECT_EQ(Eval(c.text, {0, 3, 0, 0, 0}), c.value) << c.text;
  EXPECT_EQ(Eval("pi"), std::numbers::pi);
  EXPECT_EQ(Eval("2*pi"), 2 * std::numbers::pi);
}

TEST(ExpressionProgram, FunctionsMatchCmath) {
  for (double x : {-2.5, -1.0, -0.3, 0.0, 0.7, 1.0, 3.25}) {
    const std::vector<double> in = {0, x, 0, 0, 0};
    EXPECT_EQ(Eval("sin(x)", in), std::sin(x));
    EXPECT_EQ(Eval("cos(x)", in), std::cos(x));
    EXPECT_EQ(Eval("tan(x)", in), std::tan(x));
    EXPECT_EQ(Eval("exp(x)", in), std::exp(x));
    EXPECT_EQ(Eval("tanh(x)", in), std::tanh(x));
    EXPECT_EQ(Eval("abs(x)", in), std::fabs(x));
    EXPECT_EQ(Eval("sign(x)", in), x > 0 ? 1.0 : x < 0 ? -1.0 : 0.0);
    EXPECT_EQ(Eval("sat(x)", in), std::clamp(x, -1.0, 1.0));
    EXPECT_EQ(Eval("min(x, 0.5)", in), std::min(x, 0.5));
    EXPECT_EQ(Eval("max(x, 0.5)", in), std::max(x, 0.5));
    EXPECT_EQ(Eval("x^3", in), std::pow(x, 3.0));
    EXPECT_EQ(Eval("x / 3", in), x / 3);
    if (x > 0) {
      EXPECT_EQ(Eval("log(x)", in), std::log(x));
      EXPECT_EQ(Eval("sqrt(x)", in), std::sqrt(x));
      EXPECT_EQ(Eval("x^0.3", in), std::pow(x, 0.3));
    }
  }
  EXPECT_TRUE(std::isnan(Eval("sqrt(x)", {0, -1, 0, 0, 0})));
}

// a*b = 1 - 2^-54 rounds to 1 in double, so a*b - 1 is 0 plainly and -2^-54 fused.
TEST(ExpressionProgram, FmaRealisationFusesSingleUseProducts) {
  const double a = 1 + std::ldexp(1.0, -27), b = 1 - std::ldexp(1.0, -27);
  const std::vector<double> in = {0, a, b, -1, 1};
  const auto plain = ExpressionRealisation::kPlain, fma = ExpressionRealisation::kFma;
  EXPECT_EQ(Eval("x*y + z", in, plain), 0.0);
  EXPECT_EQ(Eval("x*y + z", in, fma), std::fma(a, b, -1.0));
  EXPECT_NE(std::fma(a, b, -1.0), 0.0);
  EXPECT_EQ(Eval("z + x*y", in, fma), std::fma(a, b, -1.0));
  EXPECT_EQ(Eval("x*y - w", in, fma), std::fma(a, b, -1.0));
  EXPECT_EQ(Eval("w - x*y", in, fma), std::fma(-a, b, 1.0));
  EXPECT_EQ(Eval("w - x*y", in, plain), 0.0);
  // Not a product: plain and fused agree.
  EXPECT_EQ(Eval("x/y + z", in, fma), a / b - 1);

  // A product with another use stays rounded: p is an output, read again by q.
  Compiled c = CompileAll({"x*y", "x*y + z"});
  ASSERT_EQ(c.error, "");
  EXPECT_EQ(c.program.instruction_count(fma), c.program.instruction_count(plain) - 1);
  Compiled shared = CompileAll({"sign(x*y) + 1"});
  ASSERT_EQ(shared.error, "");
  EXPECT_EQ(shared.program.instruction_count(fma), shared.program.instruction_count(plain));
}

// Central differences of the free evaluation, against EvaluateDual.
void ExpectDerivatives(const std::string& text, std::vector<double> at) {
  Compiled c = CompileAll({text});
  ASSERT_EQ(c.error, "") << text;
  const ExpressionProgram& p = c.program;
  const int w = kInputCount;
  std::vector<double> s = Slots(p, at);
  std::vector<double> g(static_cast<std::size_t>(p.slot_count() * w), std::nan(""));
  for (int i = 0; i < kInputCount; ++i)
    for (int k = 0; k < w; ++k) g[static_cast<std::size_t>(i * w + k)] = i == k ? 1 : 0;
  p.EvaluateDual(ExpressionRealisation::kPlain, nullptr, s.data(), g.data(), w);
  const int r = c.results[0];
  for (int k = 0; k < w; ++k) {
    const double h = 1e-6 * std::max(1.0, std::fabs(at[static_cast<std::size_t>(k)]));
    std::vector<double> up = Slots(p, at), down = Slots(p, at);
    up[static_cast<std::size_t>(k)] += h;
    down[static_cast<std::size_t>(k)] -= h;
    p.Evaluate(ExpressionRealisation::kPlain, nullptr, up.data());
    p.Evaluate(ExpressionRealisation::kPlain, nullptr, down.data());
    const double fd =
        (up[static_cast<std::size_t>(r)] - down[static_cast<std::size_t>(r)]) / (2 * h);
    EXPECT_NEAR(g[static_cast<std::size_t>(r * w + k)], fd, 1e-6 * std::max(1.0, std::fabs(fd)))
        << text << " d/d" << kInputs[k];
  }
}

TEST(ExpressionProgram, DualMatchesFiniteDifferences) {
  const std::vector<double> at = {0.4, 0.7, -1.3, 2.1, 0.25};
  for (const char* text :
       {"x*y + z/w", "x - y - z", "sin(x)*cos(y) + tan(z/5)", "exp(x)*log(z) - sqrt(z)",
        "tanh(x*y)", "z^w", "x^3", "abs(y)*x", "sat(x)", "sat(y)*z", "min(x, y) + max(z, w)",
        "if(x > y, x*x, y*y*y)", "-x^2 / (1 + z^2)", "pi*t*x"})
    ExpectDerivatives(text, at);
}

TEST(ExpressionProgram, DualValuesAreEvaluateBitForBit) {
  Compiled c = CompileAll({"x*y + z/w - sin(t)^2", "x*y - z"});
  ASSERT_EQ(c.error, "");
  for (auto r : {ExpressionRealisation::kPlain, ExpressionRealisation::kFma}) {
    std::vector<double> s = Slots(c.program, {0.3, 1.1, 0.9, 0.2, 3.0}), d = s;
    std::vector<double> g(static_cast<std::size_t>(c.program.slot_count()), 0.0);
    c.program.Evaluate(r, nullptr, s.data());
    c.program.EvaluateDual(r, nullptr, d.data(), g.data(), 1);
    for (int slot : c.results)
      EXPECT_EQ(s[static_cast<std::size_t>(slot)], d[static_cast<std::size_t>(slot)]);
  }
}

// A constant integer exponent of a negative base: b a^(b-1) da, not through log(a).
TEST(ExpressionProgram, DualOfPowerWithNegativeBase) {
  Compiled c = CompileAll({"x^2"});
  ASSERT_EQ(c.error, "");
  std::vector<double> s = Slots(c.program, {0, -3, 0, 0, 0});
  std::vector<double> g(static_cast<std::size_t>(c.program.slot_count()), 0.0);
  g[1] = 1;
  c.program.EvaluateDual(ExpressionRealisation::kPlain, nullptr, s.data(), g.data(), 1);
  EXPECT_EQ(g[static_cast<std::size_t>(c.results[0])], -6.0);
}

// Derivatives of held pieces: a held sign is constant, a held abs is side*da, sat's linear
// region passes da and its saturated ones 0.
TEST(ExpressionProgram, DualOfHeldSites) {
  auto derivative = [](const std::string& text, double x, std::int8_t side) {
    Compiled c = CompileAll({text});
    EXPECT_EQ(c.error, "");
    std::vector<double> s = Slots(c.program, {0, x, 0, 0, 0});
    std::vector<double> g(static_cast<std::size_t>(c.program.slot_count()), 0.0);
    g[1] = 1;
    std::vector<std::int8_t> sides(c.program.sites().size(), side);
    SwitchHold hold{sides, {}, 0};
    c.program.EvaluateDual(ExpressionRealisation::kPlain, &hold, s.data(), g.data(), 1);
    return g[static_cast<std::size_t>(c.results[0])];
  };
  EXPECT_EQ(derivative("sign(x)*3", 0.5, 1), 0.0);
  EXPECT_EQ(derivative("abs(2*x)", 0.5, -1), -2.0);
  EXPECT_EQ(derivative("abs(2*x)", 0.5, 1), 2.0);
  EXPECT_EQ(derivative("sat(3*x)", 5.0, 0), 3.0);
  EXPECT_EQ(derivative("sat(3*x)", 0.1, 1), 0.0);
  EXPECT_EQ(derivative("max(x, 2*x)", 1.0, -1), 2.0);  // as where x < 2x: takes 2x
  EXPECT_EQ(derivative("max(x, 2*x)", 1.0, 1), 1.0);
  EXPECT_EQ(derivative("min(3*x, 2*x)", 1.0, 1), 2.0);
  EXPECT_EQ(derivative("if(x > 0, 3*x, 5*x)", 1.0, -1), 5.0);
}

double Held(const std::string& text, double x, std::int8_t side,
            std::vector<std::int32_t> overrides = {}, double override_value = 0) {
  Compiled c = CompileAll({text});
  EXPECT_EQ(c.error, "");
  std::vector<std::int8_t> sides(c.program.sites().size(), side);
  SwitchHold hold{sides, overrides, override_value};
  return Eval(text, {0, x, 0, 0, 0}, ExpressionRealisation::kPlain, &hold);
}

TEST(ExpressionProgram, HeldSidesChangeValues) {
  EXPECT_EQ(Held("sign(x)", 2.0, -1), -1.0);
  EXPECT_EQ(Held("sign(x)", -2.0, 1), 1.0);
  EXPECT_EQ(Held("sign(x)", -2.0, 0), -1.0);  // side 0: free
  EXPECT_EQ(Held("abs(x)", 2.0, -1), -2.0);
  EXPECT_EQ(Held("sat(x)", 0.5, 1), 1.0);
  EXPECT_EQ(Held("sat(x)", 0.5, -1), -1.0);
  EXPECT_EQ(Held("sat(x)", 5.0, 0), 5.0);
  EXPECT_EQ(Held("min(x, 1)", 3.0, -1), 3.0);  // as where x < 1
  EXPECT_EQ(Held("max(x, 1)", 3.0, -1), 1.0);
  EXPECT_EQ(Held("min(x, 1)", 0.0, 1), 1.0);  // as where x > 1
  EXPECT_EQ(Held("x < 1", 0.0, 1), 0.0);
  EXPECT_EQ(Held("x >= 1", 0.0, 1), 1.0);
  EXPECT_EQ(Held("x <= 1", 5.0, -1), 1.0);
  EXPECT_EQ(Held("if(x > 1, 10, 20)", 5.0, -1), 20.0);
  EXPECT_EQ(Held("if(x, 10, 20)", 0.0, 1), 20.0);  // a condition is never held
  // Filippov's equivalent value replaces a held sign.
  EXPECT_EQ(Held("3*sign(x)", 2.0, 1, {0}, 0.25), 0.75);
  EXPECT_EQ(Held("sign(x) + sign(2*x)", 2.0, 1, {1}, 0.25), 1.25);
}

TEST(ExpressionProgram, FreeSideOfEachKind) {
  Compiled c = CompileAll({"sign(x) + abs(y) + sat(z) + min(x, y) + (z < w) + if(w, 1, 2)"});
  ASSERT_EQ(c.error, "");
  const ExpressionProgram& p = c.program;
  ASSERT_EQ(p.sites().size(), 6u);
  const SwitchKind kinds[] = {SwitchKind::kSign,   SwitchKind::kAbs,     SwitchKind::kSat,
                              SwitchKind::kMinMax, SwitchKind::kCompare, SwitchKind::kCondition};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(p.sites()[static_cast<std::size_t>(i)].kind, kinds[i]);
  EXPECT_EQ(p.sites()[3].text, "x - y");
  EXPECT_EQ(p.sites()[4].text, "z - w");
  EXPECT_EQ(p.sites()[2].witness_count(), 2);
  auto sides = [&](std::vector<double> in) {
    std::vector<double> s = Slots(p, in);
    p.Evaluate(ExpressionRealisation::kPlain, nullptr, s.data());
    std::vector<int> out;
    for (int i = 0; i < 6; ++i) out.push_back(p.FreeSide(i, s.data()));
    return out;
  };
  EXPECT_EQ(sides({0, 1, -2, 3, 0.5}), (std::vector<int>{1, -1, 1, 1, 1, 1}));
  EXPECT_EQ(sides({0, -1, 2, -3, -0.5}), (std::vector<int>{-1, 1, -1, -1, -1, -1}));
  EXPECT_EQ(sides({0, 0, 0, 0.5, 0.5}), (std::vector<int>{0, 0, 0, 0, 0, 1}));
  EXPECT_EQ(sides({0, 2, 2, 1, 0}), (std::vector<int>{1, 1, 0, 0, 1, 0}));
}

TEST(ExpressionProgram, EvaluateDoesNotAllocate) {
  Compiled c = CompileAll({"sin(x)*y + if(z > 0, sat(w), abs(x)) - max(x, y)^2"});
  ASSERT_EQ(c.error, "");
  std::vector<double> s = Slots(c.program, {0.1, 0.2, 0.3, 0.4, 0.5});
  std::vector<double> g(static_cast<std::size_t>(c.program.slot_count() * 2), 0.0);
  std::vector<std::int8_t> sides(c.program.sites().size(), 1);
  const SwitchHold hold{sides, {}, 0};
  const long before = g_allocations.load();
  for (auto r : {ExpressionRealisation::kPlain, ExpressionRealisation::kFma}) {
    c.program.Evaluate(r, nullptr, s.data());
    c.program.Evaluate(r, &hold, s.data());
    c.program.EvaluateDual(r, &hold, s.data(), g.data(), 2);
  }
  EXPECT_EQ(g_allocations.load(), before);
  std::vector<int> probe(3);  // the counter counts
  EXPECT_GT(g_allocations.load(), before);
}

TEST(ExpressionProgram, SyntaxErrors) {
  EXPECT_EQ(ParseError("(x + 1"), "unexpected end, expected ')' at column 7");
  EXPECT_EQ(ParseError("x + )"), "unexpected ')' at column 5");
  EXPECT_EQ(ParseError("x y"), "unexpected 'y' at column 3");
  EXPECT_EQ(ParseError(""), "unexpected end at column 1");
  EXPECT_EQ(ParseError("1.e5"), "expected a digit after '.' at column 3");
  EXPECT_EQ(ParseError("1e"), "expected a digit in the exponent at column 3");
  EXPECT_EQ(ParseError("2x"), "unexpected 'x' at column 2");
  EXPECT_EQ(ParseError("1e999"), "number out of range at column 1");
  EXPECT_EQ(ParseError("a < b < c"), "comparisons do not chain; use parentheses at column 7");
  EXPECT_EQ(ParseError("sign(x, y)"), "sign takes 1 argument, given 2");
  EXPECT_EQ(ParseError("min(x)"), "min takes 2 arguments, given 1");
  EXPECT_EQ(ParseError("if(x, 1, 2, 3, 4)"), "if takes 3 arguments, given 5");
  EXPECT_EQ(ParseError("foo(x)"), "unknown function 'foo'");
  EXPECT_EQ(ParseError("sin + 1"), "function 'sin' needs its arguments at column 1");
  EXPECT_EQ(ParseError("x $ 1"), "unexpected '$' at column 3");
  Compiled c = CompileAll({"x + Fcc"});
  EXPECT_EQ(c.error, "unknown symbol 'Fcc'");
}

TEST(ExpressionProgram, Limits) {
  const std::string deep_ok = std::string(64, '(') + "x" + std::string(64, ')');
  EXPECT_EQ(ParseError(deep_ok), "(parsed)");
  const std::string deep = std::string(65, '(') + "x" + std::string(65, ')');
  EXPECT_EQ(ParseError(deep),
            "nested deeper than the limit of 64 levels (kMaxExpressionDepth) at column 66");
  // Deep enough to overflow the stack of an unbounded recursive parser.
  EXPECT_EQ(ParseError(std::string(4000, '(')).substr(0, 31), "nested deeper than the limit of");
  EXPECT_EQ(ParseError(std::string(4000, '-') + "x").substr(0, 31),
            "nested deeper than the limit of");
  std::string tower = "2";
  for (int i = 0; i < 64; ++i) tower += "^2";
  EXPECT_EQ(ParseError(tower), "(parsed)");
  EXPECT_EQ(ParseError(tower + "^2").substr(0, 31), "nested deeper than the limit of");
  EXPECT_EQ(ParseError(std::string(64, '-') + "x"), "(parsed)");
  EXPECT_EQ(ParseError("sin(" + deep_ok + ")").substr(0, 31), "nested deeper than the limit of");
  std::string long_text = "x";
  while (long_text.size() + 2 <= kMaxExpressionChars) long_text += "+x";
  EXPECT_EQ(ParseError(long_text), "(parsed)");
  EXPECT_EQ(ParseError(long_text + "+x"),
            "expression longer than the limit of 4096 characters (kMaxExpressionChars)");
  // 33 expressions of 2047 additions (and 2048 constants) pass 65536 instructions.
  std::string sum = "1";
  while (sum.size() + 2 <= kMaxExpressionChars) sum += "+1";
  std::vector<std::string> many(static_cast<std::size_t>(kMaxProgramInstructions / 4000), sum);
  EXPECT_EQ(CompileAll(many).error, "");
  many.resize(many.size() + 20, sum);
  EXPECT_EQ(CompileAll(many).error,
            "the model's program is longer than the limit of 65536 instructions "
            "(kMaxProgramInstructions)");
}

}  // namespace
}  // namespace obsverify
