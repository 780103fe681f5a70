// Keeping a benchmark's result alive without changing it. benchmark::DoNotOptimize() on a
// non-const lvalue is an asm statement with the in-out constraint "+m,r"; with GCC a double
// passed that way can come back as another value (GCC treats the "r" alternative as the output
// register and may not store it back): reading r.metrics.ise after DoNotOptimize(r.metrics.ise)
// gives 0 or a subnormal such as 6.95e-310. The const overload is input-only: the value is read,
// never written.
#pragma once

#include <benchmark/benchmark.h>

namespace obsverify {

template <class T>
inline void Keep(const T& value) {
  benchmark::DoNotOptimize(value);
}

}  // namespace obsverify
