#include "solvers/realisations/arithmetic.h"

#include <array>
#include <string>
#include <utility>

#include "solvers/realisations/vector_math.h"

namespace obsverify {
namespace {
constexpr std::array<std::pair<Arithmetic, std::string_view>, 5> kNames{{
    {Arithmetic::kPlain, "plain"},
    {Arithmetic::kFused, "fused"},
    {Arithmetic::kObserverOrderB, "order-b"},
    {Arithmetic::kObserverOrderC, "order-c"},
    {Arithmetic::kVector, "vector"},
}};
}  // namespace

std::optional<Arithmetic> ParseArithmetic(std::string_view name) {
  for (const auto& [a, n] : kNames)
    if (n == name) return a;
  return std::nullopt;
}

std::string_view ArithmeticName(Arithmetic a) {
  for (const auto& [value, n] : kNames)
    if (value == a) return n;
  return "?";
}

std::string ArithmeticNames() {
  std::string names;
  for (const auto& [a, n] : kNames) names += (names.empty() ? "" : ", ") + std::string(n);
  return names;
}

bool CpuHasFma() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  // The fused translation unit is built with -mfma, which also allows AVX encodings; GCC's
  // "avx" check includes the operating system's support of the AVX register state.
  return __builtin_cpu_supports("fma") && __builtin_cpu_supports("avx");
#elif defined(__aarch64__)
  return true;  // FMA is part of the base AArch64 instruction set
#else
  return false;  // no fused build for this architecture (solvers/CMakeLists.txt)
#endif
}

bool ArithmeticIsValid(Arithmetic a, std::string_view solver, std::string* error) {
  auto fail = [&](std::string m) {
    if (error != nullptr) *error = std::move(m);
    return false;
  };
  if (a == Arithmetic::kPlain) return true;
  if (solver != "euler") {
    return fail("--arith " + std::string(ArithmeticName(a)) +
                " is defined for --solver euler only (got '" + std::string(solver) + "')");
  }
  if (a == Arithmetic::kFused && !CpuHasFma())
    return fail("--arith fused needs a CPU with FMA instructions; this one has none");
  if (a == Arithmetic::kVector && !vector_abi::Available())
    return fail(
        "--arith vector needs glibc's libmvec (x86-64) and a CPU with AVX2 and FMA; this build "
        "or CPU has none");
  return true;
}

}  // namespace obsverify
