#include "solvers/arithmetic.h"

#include <array>
#include <utility>

namespace obsverify {
namespace {
constexpr std::array<std::pair<Arithmetic, std::string_view>, 4> kNames{{
    {Arithmetic::kPlain, "plain"},
    {Arithmetic::kFused, "fused"},
    {Arithmetic::kObserverOrderB, "order-b"},
    {Arithmetic::kObserverOrderC, "order-c"},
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

}  // namespace obsverify
