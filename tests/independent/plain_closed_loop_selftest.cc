// Standalone self-test of the independent plain closed loop (no GoogleTest).
// Build and run:
//   g++ -std=c++20 -O2 -Wall -Wextra -Wpedantic -Wshadow -Werror -I/work/main
//       tests/independent/plain_closed_loop_selftest.cc -o /tmp/plain_selftest
//   /tmp/plain_selftest
// Prints ise, itae, isc for a few configurations; exits 1 if any run diverges.

#include <cstdio>

#include "tests/independent/plain_closed_loop.h"

namespace {

using obsverify::independent::PlainConfig;
using obsverify::independent::PlainResult;
using obsverify::independent::PlainScheme;
using obsverify::independent::RunPlain;

bool Report(const char* name, const PlainConfig& c) {
  const PlainResult r = RunPlain(c);
  std::printf("%-32s ise=%.10g itae=%.10g isc=%.10g steps=%ld%s\n", name, r.ise, r.itae, r.isc,
              r.steps, r.diverged ? " DIVERGED" : "");
  return !r.diverged;
}

}  // namespace

int main() {
  bool ok = true;

  PlainConfig sta_sign;  // defaults: STA sign, L=15, (1600,1100), h=1e-3, T=60
  ok &= Report("sta-sign L=15 (1600,1100) 1ms", sta_sign);

  PlainConfig sta_bl;
  sta_bl.scheme = PlainScheme::kStaBoundaryLayer;
  ok &= Report("sta-bl   L=15 (1600,1100) 1ms", sta_bl);

  PlainConfig ii;
  ii.scheme = PlainScheme::kIi;
  ok &= Report("ii            (1600,1100) 1ms", ii);

  PlainConfig sta_sign_2500;
  sta_sign_2500.kp = 2500;
  sta_sign_2500.kv = 100;
  sta_sign_2500.L = 20;
  ok &= Report("sta-sign L=20 (2500,100)  1ms", sta_sign_2500);

  return ok ? 0 : 1;
}
