// build/obsverify-plain SCHEME DT: the plain hand-written loop of docs/model.md §1–2 as its own
// process, so that `obsverify simulate` can be compared with it as a whole process
// (scripts/instruction_ratio.sh counts both with callgrind). Prints ISE ITAE ISC.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tests/independent/plain_closed_loop.h"

int main(int argc, char** argv) {
  using obsverify::independent::PlainScheme;
  if (argc != 3) {
    std::fprintf(stderr, "usage: obsverify-plain ii|sta-sign|sta-bl DT\n");
    return 2;
  }
  obsverify::independent::PlainConfig c;
  const std::string scheme = argv[1];
  c.scheme = scheme == "ii"         ? PlainScheme::kIi
             : scheme == "sta-sign" ? PlainScheme::kStaSign
                                    : PlainScheme::kStaBoundaryLayer;
  c.h = std::atof(argv[2]);
  c.L = 15;
  const auto r = obsverify::independent::RunPlain(c);
  std::printf("%.17g %.17g %.17g\n", r.ise, r.itae, r.isc);
  return r.diverged ? 1 : 0;
}
