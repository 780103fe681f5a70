// libFuzzer harness: the rig-log reader (replay/rig_log.h) on arbitrary bytes. A malformed
// log must end in RigLogError; anything else (a crash, a sanitizer report, another exception,
// a log that breaks the reader's own promises) is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "replay/rig_log.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const obsverify::RigLog log = obsverify::ParseRigLog(text, "fuzz.csv");
    // What the reader promises of a log it returns (rig_log.h).
    if (log.size() < 2 || log.counts.size() != log.size() || log.duty.size() != log.size() ||
        !(log.meta.sample_period > 0) || !(log.meta.counts_per_rev > 0))
      __builtin_trap();
    for (std::size_t k = 1; k < log.size(); ++k)
      if (!(log.t[k] > log.t[k - 1])) __builtin_trap();
    // The writer's text reads back to the same log.
    const obsverify::RigLog again =
        obsverify::ParseRigLog(obsverify::FormatRigLog(log), "fuzz-again.csv");
    if (again.t != log.t || again.counts != log.counts || again.duty != log.duty) __builtin_trap();
  } catch (const obsverify::RigLogError&) {
  }
  return 0;
}
