// libFuzzer harness: the model-file loader (models/model_file.h) through its real path (file
// checks, the TOML pre-check, toml++, the schema, every expression parsed and compiled), then
// the compiled program run plainly, fused, held and with derivatives; and the expression
// parser and compiler alone on the same bytes. A malformed file must end in a one-line error;
// a crash, a sanitizer report, an exception or an evaluation that breaks the program's
// promises (EvaluateDual's values are Evaluate's, bit for bit) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz/fuzz_input.h"
#include "models/expression_compiler.h"
#include "models/expression_parser.h"
#include "models/expression_program.h"
#include "models/model_file.h"

namespace {

using obsverify::ExpressionProgram;
using obsverify::ExpressionRealisation;

// Runs every mode of `p` on inputs derived from `seed`; traps on a broken promise.
void Exercise(const ExpressionProgram& p, std::uint64_t seed) {
  const auto n = static_cast<std::size_t>(p.slot_count());
  std::vector<double> slots(n, 0.0), dual(n, 0.0);
  const int width = 2;
  std::vector<double> grads(n * width, 0.0);
  for (int i = 0; i < p.input_count(); ++i) {
    const double v =
        static_cast<double>(static_cast<std::int64_t>((seed >> (i % 48)) & 0xff) - 128) / 16;
    slots[static_cast<std::size_t>(i)] = dual[static_cast<std::size_t>(i)] = v;
    grads[static_cast<std::size_t>(i) * width + static_cast<std::size_t>(i % width)] = 1;
  }
  std::vector<std::int8_t> side(p.sites().size());
  for (std::size_t i = 0; i < side.size(); ++i) side[i] = static_cast<std::int8_t>(i % 3) - 1;
  const std::int32_t overrides[] = {0};
  const obsverify::SwitchHold hold{side,
                                   p.sites().empty() ? std::span<const std::int32_t>{}
                                                     : std::span<const std::int32_t>(overrides),
                                   0.5};
  for (auto r : {ExpressionRealisation::kPlain, ExpressionRealisation::kFma}) {
    for (const obsverify::SwitchHold* h :
         {static_cast<const obsverify::SwitchHold*>(nullptr), &hold}) {
      p.Evaluate(r, h, slots.data());
      p.EvaluateDual(r, h, dual.data(), grads.data(), width);
      // Both arrays start equal (a slot a fused product no longer writes keeps the same
      // earlier value in both), so they stay equal bit for bit.
      if (std::memcmp(slots.data(), dual.data(), n * sizeof(double)) != 0) __builtin_trap();
    }
  }
  for (std::size_t i = 0; i < p.sites().size(); ++i) {
    const int s = p.FreeSide(static_cast<int>(i), slots.data());
    if (s < -1 || s > 1) __builtin_trap();
  }
}

// The bytes as one expression over the symbols t, a, b, c (slots 0..3).
void ExpressionAlone(std::string_view text) {
  obsverify::ExprTree tree;
  std::string error;
  if (!obsverify::ParseExpression(text, &tree, &error)) {
    if (error.empty()) __builtin_trap();
    return;
  }
  obsverify::ExpressionCompiler compiler(4);
  const auto lookup = [](std::string_view name) -> int {
    if (name == "t") return 0;
    return name.size() == 1 && name[0] >= 'a' && name[0] <= 'c' ? 1 + (name[0] - 'a') : -1;
  };
  if (compiler.Compile(tree, text, "output e", true, lookup, &error) < 0) return;
  Exercise(compiler.Finish(), text.size());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string error;
  const auto file =
      obsverify::LoadModelFile(obsverify::fuzz::WriteInput(data, size, "model.toml"), &error);
  if (file == nullptr) {
    if (error.empty() || error.find('\n') != std::string::npos) __builtin_trap();
  } else {
    Exercise(file->program, size);
  }
  ExpressionAlone(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
