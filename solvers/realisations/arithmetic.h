// Arithmetic realisations of one closed loop (docs/model.md §4): the same equations evaluated
// with other, equally valid floating-point roundings. The default is the pinned build
// (no FMA contraction, the plant's operation order in the observer); the others are chosen at
// run time and serve as round-off ensemble members, never as the default run.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace obsverify {

enum class Arithmetic {
  kPlain,           // "plain": the pinned build, as compiled by default
  kFused,           // "fused": the same source compiled with FMA contraction (CPU with FMA)
  kObserverOrderB,  // "order-b": the observer's model acceleration in a second operation order
  kObserverOrderC,  // "order-c": ... and in a third
  kVector,          // "vector": sin and tanh of the STA loop from glibc's libmvec (AVX2)
};

std::optional<Arithmetic> ParseArithmetic(std::string_view name);
std::string_view ArithmeticName(Arithmetic a);
// "plain, fused, order-b, order-c, vector", for messages and help texts.
std::string ArithmeticNames();

// Whether this CPU executes the fused realisation's instructions: FMA (and the AVX state it
// needs) on x86-64, always on aarch64, never on an architecture without a fused build.
bool CpuHasFma();

// The realisations are defined for the paper's scheme, one explicit Euler step of the loop
// (docs/model.md §2, §4): any other solver with a realisation other than plain, and fused on a
// CPU without FMA, and vector without libmvec and AVX2 (solvers/realisations/vector_math.h), are
// refused with a message naming --arith. Never a silent fallback to plain.
bool ArithmeticIsValid(Arithmetic a, std::string_view solver, std::string* error);

}  // namespace obsverify
