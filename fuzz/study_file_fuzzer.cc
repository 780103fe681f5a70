// libFuzzer harness: the study-file loader (studies/spec/study_file.h) through its real path
// (file checks, the TOML pre-check, toml++, every key's validation, the expressions checked at
// load), and the expression language itself on the same bytes. A malformed file must end in
// DataFileError; a crash, a sanitizer report or any other exception is a finding.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "fuzz/fuzz_input.h"
#include "studies/spec/expression.h"
#include "studies/spec/study_file.h"
#include "studies/spec/toml_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    obsverify::LoadStudy(obsverify::fuzz::WriteInput(data, size, "study.toml"));
  } catch (const obsverify::DataFileError&) {
  }
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<obsverify::ExpressionReference> refs;
  std::string error;
  const bool ok = obsverify::CheckExpression(text, &refs, &error);
  const obsverify::ReferenceResolver resolve = [](const obsverify::ExpressionReference& r,
                                                  std::string* why) -> std::optional<double> {
    if (r.name.size() % 3 == 0) {
      *why = "unresolved";
      return std::nullopt;
    }
    return static_cast<double>(r.name.size());
  };
  const std::optional<double> v = obsverify::EvaluateExpression(text, resolve, &error);
  // Evaluation parses the same grammar: a syntax error in one is one in the other.
  if (v && !ok) __builtin_trap();
  return 0;
}
