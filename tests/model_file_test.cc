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
// The nothrow form too (std::stable_sort's temporary buffer), so that every allocation the
// deletes below free came from malloc (AddressSanitizer checks the pairing).
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
// GCC sees the library's operator new beside this free() when it inlines; the pair is ours.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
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

// a^2 is one product, a*a, rounded once; another exponent, and a computed 2, stay pow.
TEST(ExpressionProgram, ASquareIsOneProduct) {
  const auto plain = ExpressionRealisation::kPlain;
  const double x = 0.1 + std::ldexp(1.0, -40);
  const std::vector<double> in = {0, x, 3, 2, 0};
  EXPECT_EQ(Eval("x^2", in), x * x);
  EXPECT_EQ(Eval("(x + y)^2", in), (x + 3) * (x + 3));
  EXPECT_EQ(CompileAll({"x^2"}).program.instruction_count(plain), 1);
  EXPECT_EQ(CompileAll({"x^3"}).program.instruction_count(plain), 2);  // the constant, pow
  EXPECT_EQ(CompileAll({"x^z"}).program.instruction_count(plain), 1);
  EXPECT_EQ(Eval("x^z", in), std::pow(x, 2.0));
  EXPECT_EQ(Eval("2^2", in), 4.0);
  EXPECT_EQ(Eval("x^2^1", in), std::pow(x, 2.0));  // the exponent is 2^1, not the literal 2
  // Under fma a square is a product like any other.
  EXPECT_EQ(Eval("x^2 - w", {0, x, 3, 2, 1}, ExpressionRealisation::kFma), std::fma(x, x, -1.0));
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

// ---- the loader ----

std::string ReadSource(const std::string& relative) {
  std::string path = std::string(OBSVERIFY_SOURCE_DIR) + "/" + relative;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  EXPECT_NE(f, nullptr) << path;
  std::string text;
  if (f == nullptr) return text;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  std::fclose(f);
  return text;
}

std::string Cart() { return ReadSource("examples/own_model/cart.toml"); }

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The load error of `text`, or "(loaded)".
std::string LoadError(const std::string& text, const std::string& name = "cart.toml") {
  std::string error;
  if (ParseModelFile(text, name, &error) != nullptr) return "(loaded)";
  return error;
}

// A one-state model with `extra` appended.
std::string Small(const std::string& equations = "x = \"-x\"", const std::string& extra = "") {
  return "[model]\nname = \"small\"\n[states]\nx = 1.0\n[equations]\n" + equations +
         "\n[metrics]\nise = \"x^2\"\n" + extra;
}

TEST(ModelFile, LoadsCart) {
  std::string error;
  const auto f =
      LoadModelFile(std::string(OBSVERIFY_SOURCE_DIR) + "/examples/own_model/cart.toml", &error);
  ASSERT_NE(f, nullptr) << error;
  EXPECT_EQ(f->name, "cart");
  EXPECT_TRUE(f->path.ends_with("examples/own_model/cart.toml"));
  EXPECT_EQ(f->t_slot, 0);
  ASSERT_EQ(f->states.size(), 4u);
  ASSERT_EQ(f->parameters.size(), 9u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(f->states[static_cast<std::size_t>(i)].slot, 1 + i);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(f->parameters[static_cast<std::size_t>(i)].slot, 5 + i);
  EXPECT_EQ(f->program.input_count(), 14);
  EXPECT_EQ(f->parameters[0].name, "m");
  EXPECT_EQ(f->parameters[0].unit, "kg");
  EXPECT_TRUE(f->parameters[0].positive);
  EXPECT_EQ(f->parameters[1].min, 0.0);
  EXPECT_EQ(f->states[2].initial, 0.05);
  EXPECT_EQ(f->states[3].help, "observer's velocity estimate");
  EXPECT_TRUE(f->states[0].kickable);
  EXPECT_EQ(f->states[0].derivative_slot, f->states[1].slot);  // x1' = x2
  ASSERT_EQ(f->outputs.size(), 6u);
  ASSERT_EQ(f->metrics.size(), 4u);
  EXPECT_EQ(f->metrics[1].name, "itae");
  const auto sites = f->program.sites();
  ASSERT_EQ(sites.size(), 4u);
  EXPECT_EQ(sites[0].kind, SwitchKind::kSign);
  EXPECT_EQ(sites[0].text, "x2");
  EXPECT_EQ(sites[0].where, "equation x2");
  EXPECT_EQ(sites[0].witness_slot, f->states[1].slot);
  EXPECT_EQ(sites[1].text, "eo");
  EXPECT_EQ(sites[1].where, "equation xh1");
  EXPECT_EQ(sites[2].where, "equation xh2");
  EXPECT_EQ(sites[1].witness_slot, f->outputs[2].slot);
  EXPECT_EQ(sites[3].kind, SwitchKind::kAbs);
  EXPECT_EQ(sites[3].where, "metric itae");
  EXPECT_TRUE(sites[0].dynamics && sites[1].dynamics && sites[2].dynamics);
  EXPECT_FALSE(sites[3].dynamics);
  ASSERT_TRUE(f->sliding.has_value());
  EXPECT_EQ(f->sliding->surface, "eo");
  EXPECT_EQ(f->sliding->surface_slot, f->outputs[2].slot);
  EXPECT_EQ(f->sliding->sites, (std::vector<std::int32_t>{1, 2}));
  EXPECT_EQ(f->sliding->project_state, 2);
  EXPECT_FALSE(f->invariant.has_value());

  // Without `project` the default is the last state the surface reads: xh1 (eo = xh1 - x1).
  const auto g = ParseModelFile(Replace(Cart(), "project = \"xh1\"", ""), "cart.toml", &error);
  ASSERT_NE(g, nullptr) << error;
  EXPECT_EQ(g->sliding->project_state, 2);
}

TEST(ModelFile, CartValues) {
  std::string error;
  const auto f = ParseModelFile(Cart(), "cart.toml", &error);
  ASSERT_NE(f, nullptr) << error;
  std::vector<double> s(static_cast<std::size_t>(f->program.slot_count()), 0.0);
  const double t = 0.3, x1 = 0.1, x2 = -0.2, xh1 = 0.15, xh2 = 0.4;
  s[0] = t;
  s[1] = x1, s[2] = x2, s[3] = xh1, s[4] = xh2;
  for (const ModelFileParameter& p : f->parameters) s[static_cast<std::size_t>(p.slot)] = p.value;
  f->program.Evaluate(ExpressionRealisation::kPlain, nullptr, s.data());
  const double m = 1.0, b = 0.5, Fc = 0.3, k1 = 2.0, k2 = 20.0, kp = 25.0, kd = 10.0, A = 1.0,
               w = 2.0;
  const double r = A * std::sin(w * t), rdot = A * w * std::cos(w * t);
  const double u = kp * (r - x1) + kd * (rdot - xh2);
  auto at = [&](int slot) { return s[static_cast<std::size_t>(slot)]; };
  EXPECT_EQ(at(f->outputs[3].slot), u);
  EXPECT_EQ(at(f->states[1].derivative_slot), (u - b * x2 - Fc * -1.0) / m);
  EXPECT_EQ(at(f->states[2].derivative_slot), xh2 - k1 * 1.0);
  EXPECT_EQ(at(f->states[3].derivative_slot), (u - b * xh2) / m - k2 * 1.0);
  EXPECT_EQ(at(f->metrics[1].integrand_slot), t * std::fabs(x1 - r));
}

// The Jacobian of the cart's equations (directions: the 4 states, then t) against central
// differences, on the smooth piece held at each point's own sides.
TEST(ModelFile, CartDualMatchesFiniteDifferences) {
  std::string error;
  const auto f = ParseModelFile(Cart(), "cart.toml", &error);
  ASSERT_NE(f, nullptr) << error;
  const ExpressionProgram& p = f->program;
  const int w = 5;
  const double points[][5] = {
      {0.3, 0.1, -0.2, 0.15, 0.4}, {1.7, -0.5, 0.8, -0.45, 0.2}, {4.2, 0.9, 0.05, 1.2, -0.7}};
  for (const auto& point : points) {
    auto fill = [&](std::vector<double>* s) {
      s->assign(static_cast<std::size_t>(p.slot_count()), 0.0);
      for (int i = 0; i < 5; ++i) (*s)[static_cast<std::size_t>(i)] = point[i];
      for (const ModelFileParameter& q : f->parameters)
        (*s)[static_cast<std::size_t>(q.slot)] = q.value;
    };
    std::vector<double> s;
    fill(&s);
    p.Evaluate(ExpressionRealisation::kPlain, nullptr, s.data());
    std::vector<std::int8_t> side(p.sites().size());
    for (std::size_t i = 0; i < side.size(); ++i)
      side[i] = p.FreeSide(static_cast<int>(i), s.data());
    const SwitchHold hold{side, {}, 0};
    std::vector<double> g(static_cast<std::size_t>(p.slot_count() * w), 0.0);
    for (int j = 0; j < 4; ++j) g[static_cast<std::size_t>((1 + j) * w + j)] = 1;
    g[4] = 1;  // t
    p.EvaluateDual(ExpressionRealisation::kPlain, &hold, s.data(), g.data(), w);
    for (int dir = 0; dir < w; ++dir) {
      const int slot = dir < 4 ? 1 + dir : 0;
      const double h = 1e-6;
      std::vector<double> up, down;
      fill(&up);
      fill(&down);
      up[static_cast<std::size_t>(slot)] += h;
      down[static_cast<std::size_t>(slot)] -= h;
      p.Evaluate(ExpressionRealisation::kPlain, &hold, up.data());
      p.Evaluate(ExpressionRealisation::kPlain, &hold, down.data());
      for (const ModelFileState& st : f->states) {
        const auto d = static_cast<std::size_t>(st.derivative_slot);
        const double fd = (up[d] - down[d]) / (2 * h);
        EXPECT_NEAR(g[d * w + static_cast<std::size_t>(dir)], fd,
                    1e-6 * std::max(1.0, std::fabs(fd)))
            << st.name << "' along direction " << dir;
      }
    }
  }
}

TEST(ModelFile, LoadsRelay) {
  std::string error;
  const auto f =
      LoadModelFile(std::string(OBSVERIFY_SOURCE_DIR) + "/tests/data/models/relay.toml", &error);
  ASSERT_NE(f, nullptr) << error;
  EXPECT_EQ(f->name, "relay_file");
  ASSERT_EQ(f->states.size(), 1u);
  EXPECT_EQ(f->states[0].slot, 1);
  EXPECT_EQ(f->parameters[2].slot, 4);
  ASSERT_EQ(f->program.sites().size(), 1u);
  EXPECT_EQ(f->program.sites()[0].where, "output u");
  EXPECT_TRUE(f->program.sites()[0].dynamics);
  ASSERT_TRUE(f->invariant.has_value());
  EXPECT_EQ(f->invariant->text, "x = 0");
  EXPECT_EQ(f->invariant->lhs_slot, 1);
  ASSERT_TRUE(f->sliding.has_value());
  EXPECT_EQ(f->sliding->surface_slot, 1);
  EXPECT_EQ(f->sliding->sites, (std::vector<std::int32_t>{0}));
  EXPECT_EQ(f->sliding->project_state, 0);
  std::vector<double> s(static_cast<std::size_t>(f->program.slot_count()), 0.0);
  s[1] = 0.5;
  s[2] = 1.0;
  f->program.Evaluate(ExpressionRealisation::kPlain, nullptr, s.data());
  EXPECT_EQ(s[static_cast<std::size_t>(f->states[0].derivative_slot)], -1.0);
  EXPECT_EQ(s[static_cast<std::size_t>(f->invariant->rhs_slot)], 0.0);
}

TEST(ModelFile, SchemaVariants) {
  std::string error;
  // "x'" as the key, a bare initial value, kick = false, outputs in any order.
  const auto f = ParseModelFile(
      "[model]\nname = \"v\"\n[parameters]\nk = 2\n[states]\nx = { initial = 1, kick = false }\n"
      "y = 3\n[equations]\n\"x'\" = \"-k*a\"\n\"y'\" = \"b\"\n[outputs]\na = \"b + 1\"\n"
      "b = { value = \"2*x\", unit = \"m\" }\n[metrics]\nj = { integrand = \"a\" }\n",
      "v.toml", &error);
  ASSERT_NE(f, nullptr) << error;
  EXPECT_FALSE(f->states[0].kickable);
  // An integer past 2^53 is the nearest double.
  const auto big = ParseModelFile(Small("x = \"-k*x\"", "[parameters]\nk = 9007199254740993\n"),
                                  "big.toml", &error);
  ASSERT_NE(big, nullptr) << error;
  EXPECT_EQ(big->parameters[0].value, 9007199254740992.0);
  EXPECT_TRUE(f->states[1].kickable);
  EXPECT_EQ(f->parameters[0].value, 2.0);
  EXPECT_EQ(f->outputs[1].unit, "m");
  std::vector<double> s(static_cast<std::size_t>(f->program.slot_count()), 0.0);
  s[1] = 1, s[2] = 3, s[3] = 2;
  f->program.Evaluate(ExpressionRealisation::kPlain, nullptr, s.data());
  EXPECT_EQ(s[static_cast<std::size_t>(f->states[0].derivative_slot)], -6.0);
  EXPECT_EQ(s[static_cast<std::size_t>(f->metrics[0].integrand_slot)], 3.0);
}

TEST(ModelFile, ExpressionErrorsNameFileLineAndExpression) {
  EXPECT_EQ(LoadError(Replace(Cart(), "Fc*sign(x2)", "Fcc*sign(x2)")),
            "cart.toml:32: equation x2: unknown symbol 'Fcc' in '(u - b*x2 - Fcc*sign(x2)) / m'");
  EXPECT_EQ(LoadError(Replace(Cart(), "Fc*sign(x2)", "Fc*sign(x2, 1)")),
            "cart.toml:32: equation x2: sign takes 1 argument, given 2 in "
            "'(u - b*x2 - Fc*sign(x2, 1)) / m'");
  EXPECT_EQ(LoadError(Replace(Cart(), "\"xh1 - x1\"", "\"xh1 - * x1\"")),
            "cart.toml:39: output eo: unexpected '*' at column 7 in 'xh1 - * x1'");
  EXPECT_EQ(
      LoadError(Replace(Cart(), "\"t*abs(e1)\"", "\"t*abs(e1\"")),
      "cart.toml:46: metric itae: unexpected end, expected ',' or ')' at column 9 in 't*abs(e1'");
  EXPECT_EQ(LoadError(Replace(Cart(), "\"e1^2\"", "\"ise_e2\"")),
            "cart.toml:45: metric ise: unknown symbol 'ise_e2' in 'ise_e2'");
  const std::string long_text(150, 'q');
  EXPECT_EQ(LoadError(Replace(Cart(), "\"e1^2\"", "\"" + long_text + "\"")),
            "cart.toml:45: metric ise: unknown symbol '" + long_text + "' in '" +
                std::string(100, 'q') + "...'");
}

TEST(ModelFile, OutputCycles) {
  // An output may read one declared after it.
  EXPECT_EQ(LoadError(Replace(Cart(), "\"x1 - r\"", "\"x1 - e2\"")), "(loaded)");
  const std::string cycle = Replace(Replace(Cart(), "\"xh1 - x1\"", "\"xh1 - u\""),
                                    "kd*(rdot - xh2)", "kd*(rdot - xh2) + eo");
  EXPECT_EQ(LoadError(cycle), "cart.toml:39: output cycle eo -> u -> eo");
  EXPECT_EQ(LoadError(Small("x = \"a\"", "[outputs]\na = \"b\"\nb = \"c\"\nc = \"a\"\n")),
            "cart.toml:10: output cycle a -> b -> c -> a");
  EXPECT_EQ(LoadError(Small("x = \"a\"", "[outputs]\na = \"a + 1\"\n")),
            "cart.toml:10: output cycle a -> a");
}

TEST(ModelFile, SchemaErrors) {
  EXPECT_EQ(LoadError(Replace(Cart(), "xh2 = \"(u - b*xh2) / m - k2*sign(eo)\"", "")),
            "cart.toml:28: state xh2 has no equation");
  EXPECT_EQ(LoadError(Replace(Cart(), "value = 1.0, unit = \"kg\"", "value = inf, unit = \"kg\"")),
            "cart.toml:14: parameter m: 'value' must be finite, not inf");
  EXPECT_EQ(LoadError(Replace(Cart(), "value = 1.0, unit = \"kg\"", "value = nan, unit = \"kg\"")),
            "cart.toml:14: parameter m: 'value' must be finite, not nan");
  EXPECT_EQ(LoadError(Small("x = \"-k*x\"", "[parameters]\nk = -inf\n")),
            "cart.toml:10: parameter k must be finite, not inf");
  EXPECT_EQ(LoadError(Replace(Cart(), "value = 0.5, unit", "value = -0.5, unit")),
            "cart.toml:15: parameter b: value -0.5 is below its min 0");
  EXPECT_EQ(LoadError(Replace(Cart(), "value = 1.0, unit = \"kg\"", "value = 0, unit = \"kg\"")),
            "cart.toml:14: parameter m: value 0 is not positive");
  EXPECT_EQ(LoadError(Small("x = \"-k*x\"", "[parameters]\nk = { value = 3, max = 2.5 }\n")),
            "cart.toml:10: parameter k: value 3 is above its max 2.5");
  EXPECT_EQ(LoadError(Small("x = \"-k*x\"", "[parameters]\nk = \"3\"\n")),
            "cart.toml:10: parameter k must be a number");
  EXPECT_EQ(LoadError(Small("x = \"-x\"\ny = \"1\"")),
            "cart.toml:7: equation 'y': 'y' is not a state");
  EXPECT_EQ(LoadError(Small("x = \"-x\"\n\"x'\" = \"1\"")),
            "cart.toml:7: equation 'x'': state x already has an equation (line 6)");
  EXPECT_EQ(LoadError(Small("x = 1")), "cart.toml:6: equation x must be a string");
  EXPECT_EQ(
      LoadError(Replace(Cart(), "[sliding]", "[slidings]")),
      "cart.toml:52: unknown table 'slidings' (allowed: model, parameters, states, equations, "
      "outputs, metrics, sliding)");
  EXPECT_EQ(LoadError(Replace(Cart(), "unit = \"kg\"", "units = \"kg\"")),
            "cart.toml:14: parameter m: unknown key 'units' (allowed: value, unit, help, min, max, "
            "positive)");
  EXPECT_EQ(LoadError(Replace(Cart(), "initial = 0.05", "init = 0.05")),
            "cart.toml:27: state xh1: unknown key 'init' (allowed: initial, unit, help, kick)");
  EXPECT_EQ(LoadError(Replace(Cart(), "name = \"cart\"", "name = \"cart\"\nversion = 2")),
            "cart.toml:11: [model]: unknown key 'version' (allowed: name, description, invariant)");
  EXPECT_EQ(LoadError(Replace(Cart(), "name = \"cart\"", "name = \"my cart\"")),
            "cart.toml:10: [model]: name 'my cart' must be letters, digits and '_', not starting "
            "with a digit");
  EXPECT_EQ(LoadError(Replace(Cart(), "[model]\nname = \"cart\"\n", "[model]\n")),
            "cart.toml:9: [model]: missing key 'name'");
  EXPECT_EQ(LoadError(Small("x = \"-x\"", "[outputs]\nx = \"1\"\n")),
            "cart.toml:10: output 'x': the name is already a state");
  EXPECT_EQ(LoadError(Small("x = \"-x\"", "[parameters]\npi = 3\n")),
            "cart.toml:10: parameter 'pi': the name is reserved (t, pi and the functions)");
  EXPECT_EQ(LoadError(Small("x = \"-x\"", "[outputs]\nsin = \"1\"\n")),
            "cart.toml:10: output 'sin': the name is reserved (t, pi and the functions)");
  EXPECT_EQ(LoadError(Small("x = \"-x\"", "[outputs]\n\"2a\" = \"1\"\n")),
            "cart.toml:10: output '2a': a name is letters, digits and '_', not starting with a "
            "digit");
  EXPECT_EQ(LoadError("[model]\nname = \"e\"\n[states]\n[equations]\n[metrics]\nj = \"1\"\n"),
            "cart.toml:3: [states]: a model needs at least one state");
  EXPECT_EQ(
      LoadError("[model]\nname = \"e\"\n[states]\nx = 1\n[equations]\nx = \"1\"\n[metrics]\n"),
      "cart.toml:7: [metrics]: a model needs at least one metric");
  EXPECT_EQ(LoadError("[model]\nname = \"e\"\n"), "cart.toml: missing table [states]");
  EXPECT_EQ(LoadError("model = 3\n"), "cart.toml:1: 'model' must be a table [model]");
  EXPECT_EQ(LoadError("[model]\nname = \"e\"\n[states\n"),
            "cart.toml:3: Error while parsing table header: expected ']', saw '\\n'");
  EXPECT_EQ(
      LoadError("a = 1\na = 2\n"),
      "cart.toml:2: Error while parsing key-value pair: cannot redefine existing integer 'a'");
  // Refused before toml++ sees it (io/toml_text.h), and escaped on the way out.
  EXPECT_EQ(LoadError("x = \xcb\x95\n"),
            "cart.toml:1: a non-ASCII character outside a string or comment");
  EXPECT_EQ(LoadError("a = \"\\u0001\"\x01"),
            "cart.toml:1: Error while parsing key-value pair: expected a comment or whitespace, "
            "saw '\\u0001'");
  EXPECT_EQ(LoadError(Small("x = \"q\""), "bad\x1bname.toml"),
            "bad\\x1bname.toml:6: equation x: unknown symbol 'q' in 'q'");
}

TEST(ModelFile, SlidingAndInvariantErrors) {
  EXPECT_EQ(LoadError(Replace(Cart(), "surface = \"eo\"", "surface = \"e1\"")),
            "cart.toml:53: sliding surface e1: no sign(e1) in the equations");
  EXPECT_EQ(LoadError(Replace(Cart(), "surface = \"eo\"", "surface = \"k1\"")),
            "cart.toml:53: [sliding]: surface 'k1' is not an output or a state");
  EXPECT_EQ(LoadError(Replace(Cart(), "project = \"xh1\"", "project = \"m\"")),
            "cart.toml:54: [sliding]: project 'm' is not a state");
  EXPECT_EQ(LoadError(Replace(Cart(), "project = \"xh1\"", "project = \"x2\"")),
            "cart.toml:54: [sliding]: surface eo does not depend on the state x2");
  EXPECT_EQ(LoadError(Replace(Cart(), "project = \"xh1\"", "projected = \"xh1\"")),
            "cart.toml:54: [sliding]: unknown key 'projected' (allowed: surface, project)");
  EXPECT_EQ(
      LoadError(Replace(Cart(), "name = \"cart\"", "name = \"cart\"\ninvariant = \"eo <= 0\"")),
      "cart.toml:11: invariant: expected one '=' between two expressions, lhs = rhs in "
      "'eo <= 0'");
  EXPECT_EQ(
      LoadError(Replace(Cart(), "name = \"cart\"", "name = \"cart\"\ninvariant = \"eo = 0 + \"")),
      "cart.toml:11: invariant: unexpected end at column 10 in 'eo = 0 + '");
  EXPECT_EQ(
      LoadError(Replace(Cart(), "name = \"cart\"", "name = \"cart\"\ninvariant = \"eo = q\"")),
      "cart.toml:11: invariant: unknown symbol 'q' in 'eo = q'");
  std::string error;
  const auto f = ParseModelFile(
      Replace(Cart(), "name = \"cart\"", "name = \"cart\"\ninvariant = \"e1 >= 0 = u\""),
      "cart.toml", &error);
  ASSERT_NE(f, nullptr) << error;
  EXPECT_EQ(f->invariant->rhs_slot, f->outputs[3].slot);
}

std::string Many(const char* table, int n, const std::string& value) {
  std::string out = std::string("[") + table + "]\n";
  for (int i = 0; i < n; ++i)
    out.append("n").append(std::to_string(i)).append(" = ").append(value).append("\n");
  return out;
}

TEST(ModelFile, Limits) {
  EXPECT_EQ(LoadError(Small("x = \"-x\"", Many("parameters", 128, "1"))), "(loaded)");
  EXPECT_EQ(LoadError(Small("x = \"-x\"", Many("parameters", 129, "1"))),
            "cart.toml:138: more parameters than the limit of 128 (kMaxModelParameters)");
  EXPECT_EQ(LoadError(Small("x = \"-x\"", Many("outputs", 256, "\"x\""))), "(loaded)");
  EXPECT_EQ(LoadError(Small("x = \"-x\"", Many("outputs", 257, "\"x\""))),
            "cart.toml:266: more outputs than the limit of 256 (kMaxModelOutputs)");
  std::string states = "[model]\nname = \"s\"\n" + Many("states", 9, "1") + "[equations]\n";
  for (int i = 0; i < 9; ++i) states.append("n").append(std::to_string(i)).append(" = \"1\"\n");
  states += "[metrics]\nj = \"1\"\n";
  EXPECT_EQ(LoadError(states), "cart.toml:12: more states than the limit of 8 (kMaxModelStates)");
  EXPECT_EQ(LoadError("[model]\nname = \"s\"\n[states]\nx = 1\n[equations]\nx = \"1\"\n" +
                      Many("metrics", 8, "\"x\"")),
            "(loaded)");
  EXPECT_EQ(LoadError("[model]\nname = \"s\"\n[states]\nx = 1\n[equations]\nx = \"1\"\n" +
                      Many("metrics", 9, "\"x\"")),
            "cart.toml:16: more metrics than the limit of 8 (kMaxModelMetrics)");
  // 32 sites reachable from the equations load; 33 do not; sites in metrics do not count.
  std::string signs = "0";
  for (int i = 0; i < 32; ++i) signs += " + sign(x)";
  EXPECT_EQ(LoadError(Small("x = \"" + signs + "\"")), "(loaded)");
  EXPECT_EQ(LoadError(Small("x = \"" + signs + " + abs(x)\"")),
            "cart.toml:5: [equations]: 33 switch sites are reachable from the equations, more "
            "than the limit of 32 (kMaxSwitchSites)");
  EXPECT_EQ(LoadError(Small("x = \"" + signs + "\"", "[outputs]\nq = \"" + signs + "\"\n")),
            "(loaded)");
  EXPECT_EQ(LoadError(Small("x = \"q\"", "[outputs]\nq = \"" + signs + " + sat(x)\"\n")),
            "cart.toml:5: [equations]: 33 switch sites are reachable from the equations, more "
            "than the limit of 32 (kMaxSwitchSites)");
  EXPECT_EQ(LoadError(Small("x = \"" + std::string(65, '(') + "x" + std::string(65, ')') + "\"")),
            "cart.toml:6: equation x: nested deeper than the limit of 64 levels "
            "(kMaxExpressionDepth) at column 66 in '" +
                std::string(65, '(') + "x" + std::string(34, ')') + "...'");
  std::string sum = "x";
  while (sum.size() + 2 <= kMaxExpressionChars) sum += "+x";
  EXPECT_EQ(LoadError(Small("x = \"" + sum + "\"")), "(loaded)");
  EXPECT_EQ(LoadError(Small("x = \"" + sum + "+x\"")),
            "cart.toml:6: equation x: expression longer than the limit of 4096 characters "
            "(kMaxExpressionChars) in '" +
                sum.substr(0, 100) + "...'");
  // 17 outputs of 2048 constants and 2047 additions pass 65536 instructions.
  std::string ones = "1";
  while (ones.size() + 2 <= kMaxExpressionChars) ones += "+1";
  EXPECT_EQ(LoadError(Small("x = \"-x\"", Many("outputs", 16, "\"" + ones + "\""))), "(loaded)");
  EXPECT_EQ(LoadError(Small("x = \"-x\"", Many("outputs", 17, "\"" + ones + "\""))),
            "cart.toml:26: output n16: the model's program is longer than the limit of 65536 "
            "instructions (kMaxProgramInstructions) in '" +
                ones.substr(0, 100) + "...'");
  const std::string big = Small() + "# " + std::string(kMaxModelFileBytes, 'c') + "\n";
  EXPECT_EQ(LoadError(big),
            "cart.toml: the file is larger than the limit of 1048576 bytes (kMaxModelFileBytes)");
}

TEST(ModelFile, LoadErrorsNameThePath) {
  std::string error;
  EXPECT_EQ(LoadModelFile("/nonexistent/cart.toml", &error), nullptr);
  EXPECT_EQ(error, "/nonexistent/cart.toml: cannot open: No such file or directory");
  EXPECT_EQ(LoadModelFile("/dev/null/x.toml", &error), nullptr);
  EXPECT_EQ(error, "/dev/null/x.toml: cannot open: Not a directory");
  // A file past kMaxModelFileBytes is refused before it is read.
  const std::string big = testing::TempDir() + "model_file_test_big.toml";
  std::FILE* f = std::fopen(big.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  const std::string text = Small() + "# " + std::string(kMaxModelFileBytes, 'c') + "\n";
  ASSERT_EQ(std::fwrite(text.data(), 1, text.size(), f), text.size());
  std::fclose(f);
  EXPECT_EQ(LoadModelFile(big, &error), nullptr);
  EXPECT_EQ(error, big + ": the file has " + std::to_string(text.size()) +
                       " bytes, more than the limit of 1 MiB (kMaxModelFileBytes)");
  std::remove(big.c_str());
  EXPECT_EQ(LoadModelFile(OBSVERIFY_SOURCE_DIR, &error), nullptr);
  EXPECT_EQ(error,
            std::string(OBSVERIFY_SOURCE_DIR) + ": cannot read: a directory, not a regular file");
}

}  // namespace
}  // namespace obsverify
