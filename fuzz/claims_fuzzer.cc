// libFuzzer harness: the claims loader (verify/claims_file.h) through its real path. A
// malformed file must end in DataFileError; a crash, a sanitizer report or any other
// exception is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_input.h"
#include "studies/spec/toml_reader.h"
#include "verify/claims_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    obsverify::LoadClaims(obsverify::fuzz::WriteInput(data, size, "claims.toml"));
  } catch (const obsverify::DataFileError&) {
  }
  return 0;
}
