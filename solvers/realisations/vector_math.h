// The transcendental functions of the `vector` arithmetic realisation (docs/model.md §4):
// glibc's libmvec AVX2 routines (_ZGVdN4v_sin, _ZGVdN4v_tanh), four doubles per call. They are
// accurate to a few ulps but not the scalar libm's bits, so they are a realisation of their own,
// never the default run. Compiled in solvers/realisations/vector_math.cc, the only translation unit
// built with -mavx2; nothing of the project crosses this boundary but doubles.
#pragma once

namespace obsverify::vector_abi {

// Whether this build has the libmvec routines (glibc on x86-64, found at configure time) and
// this CPU runs them: AVX2 and FMA (libmvec's AVX2 variants use both), and the operating
// system's support of the AVX register state.
bool Available();

// y[i] = sin(x[i]), y[i] = tanh(x[i]) for i < n; n a multiple of 4. Precondition: Available().
void Sin(const double* x, double* y, int n);
void Tanh(const double* x, double* y, int n);

}  // namespace obsverify::vector_abi
