// The libmvec calls of the `vector` realisation (solvers/realisations/vector_math.h). This unit is
// compiled with -mavx2 (solvers/CMakeLists.txt) so that __m256d is passed in a register as the
// vector ABI expects; it includes no project header and defines no inline function, so no code
// built with AVX2 can be picked by the linker for the pinned build (tests/arithmetic_symbols.sh).
// Without libmvec (OBSVERIFY_HAVE_LIBMVEC unset) Available() is false and --arith vector is
// refused.
#include "solvers/realisations/vector_math.h"

#if defined(OBSVERIFY_HAVE_LIBMVEC) && defined(__x86_64__) && defined(__AVX2__)
#include <immintrin.h>

extern "C" {
__m256d _ZGVdN4v_sin(__m256d x);   // NOLINT(readability-identifier-naming): the vector ABI name
__m256d _ZGVdN4v_tanh(__m256d x);  // NOLINT(readability-identifier-naming)
}

namespace obsverify::vector_abi {

bool Available() {
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
         __builtin_cpu_supports("avx");
}

void Sin(const double* x, double* y, int n) {
  for (int i = 0; i < n; i += 4) _mm256_storeu_pd(y + i, _ZGVdN4v_sin(_mm256_loadu_pd(x + i)));
}

void Tanh(const double* x, double* y, int n) {
  for (int i = 0; i < n; i += 4) _mm256_storeu_pd(y + i, _ZGVdN4v_tanh(_mm256_loadu_pd(x + i)));
}

}  // namespace obsverify::vector_abi

#else

namespace obsverify::vector_abi {

bool Available() { return false; }
// Never called: Available() is false, and ArithmeticIsValid() refuses --arith vector.
void Sin(const double*, double*, int) {}
void Tanh(const double*, double*, int) {}

}  // namespace obsverify::vector_abi

#endif
