#include "models/parameter_docs.h"

#include <string_view>

#include "models/model_enum_names.h"

namespace obsverify {
namespace {

std::string Cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

// `text` in backquotes, after `prefix` ("--" for a flag); empty for an empty text.
std::string Code(std::string_view text, std::string_view prefix = "") {
  std::string out;
  if (text.empty()) return out;
  out.append("`").append(prefix).append(text).append("`");
  return out;
}

}  // namespace

std::string_view ParameterTypeName(ParameterType type) { return NameOf(kParameterTypeNames, type); }

std::string ParameterTableMarkdown(std::span<const ParameterRow> rows) {
  std::string out =
      "| name | key | flag | type | default | unit | schemes | axis | meaning |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const ParameterRow& row : rows) {
    std::string type(ParameterTypeName(row.type));
    if (row.type == ParameterType::kChoice) type += ": " + ListedWords(row.choices);
    const std::string fallback = row.required ? "required" : "";
    out += "| " + Code(row.name) + " | " + Code(row.key) + " | " + Code(row.flag, "--") + " | " +
           Cell(type) + " | " +
           Cell(row.default_text.empty() ? fallback : std::string(row.default_text)) + " | " +
           Cell(row.unit) + " | " + Cell(row.schemes.empty() ? "all" : ListedWords(row.schemes)) +
           " | " + (row.axis ? "yes" : "") + " | " + Cell(row.help) + " |\n";
  }
  return out;
}

std::string ListedWords(std::string_view words) {
  std::string out;
  for (const char c : words) {
    out += c;
    if (c == ',') out += ' ';
  }
  return out;
}

std::string DashedFlag(std::string_view flag) {
  std::string out;
  out.append("--").append(flag);
  return out;
}

}  // namespace obsverify
