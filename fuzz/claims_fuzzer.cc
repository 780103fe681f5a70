// libFuzzer harness: the claims loader (verify/claims_file.h) through its real path, the claims
// and the header (title, description). A
// malformed file must end in DataFileError; a crash, a sanitizer report or any other
// exception is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_input.h"
#include "studies/spec/toml_reader.h"
#include "verify/claims_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = obsverify::fuzz::WriteInput(data, size, "claims.toml");
  try {
    obsverify::LoadClaims(path);
  } catch (const obsverify::DataFileError&) {
  }
  try {
    obsverify::LoadClaimsHeader(path);
  } catch (const obsverify::DataFileError&) {
  }
  return 0;
}
