// Arithmetic realisations of one closed loop (docs/model.md §4): the same equations evaluated
// with other, equally valid floating-point roundings. The default is the pinned build
// (no FMA contraction, the plant's operation order in the observer); the others are chosen at
// run time and serve as round-off ensemble members, never as the default run.
#pragma once

#include <optional>
#include <string_view>

namespace obsverify {

enum class Arithmetic {
  kPlain,           // "plain": the pinned build, as compiled by default
  kFused,           // "fused": the same source compiled with FMA contraction (CPU with FMA)
  kObserverOrderB,  // "order-b": the observer's model acceleration in a second operation order
  kObserverOrderC,  // "order-c": ... and in a third
};

std::optional<Arithmetic> ParseArithmetic(std::string_view name);
std::string_view ArithmeticName(Arithmetic a);

}  // namespace obsverify
