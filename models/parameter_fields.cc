#include "models/parameter_fields.h"

namespace obsverify {

FieldWords::FieldWords(std::span<const FieldRow> fields, std::span<const ParameterRow> rows,
                       bool by_flag, std::string_view prefix) {
  std::vector<std::string_view> field_of;
  for (const FieldRow& f : fields) {
    for (const ParameterRow& row : rows) {
      const std::string_view word = by_flag ? row.flag : row.key;
      if (row.name != f.row || word.empty()) continue;
      words_.push_back(std::string(prefix).append(word));
      field_of.push_back(f.field);
    }
  }
  // The views are taken once the strings no longer move.
  for (std::size_t i = 0; i < words_.size(); ++i) names_.push_back({field_of[i], words_[i]});
}

}  // namespace obsverify
