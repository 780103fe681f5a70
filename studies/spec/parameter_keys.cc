#include "studies/spec/parameter_keys.h"

#include <cmath>
#include <string>

#include "models/field_message.h"
#include "models/parameter_docs.h"
#include "solvers/systems/table_model_config.h"
#include "studies/spec/user_text.h"

namespace obsverify {
namespace {

// The row's range check in the file's words ("nu = -1: must be > 0" at the key's line).
void CheckRange(const TomlReader& r, const toml::node& n, const ParameterRow& row,
                std::string_view ctx, double value) {
  const std::string error = CheckRowValue(row, value);
  if (error.empty()) return;
  const FieldName names[] = {{row.name, row.key}};
  r.Fail(&n, std::string(ctx) + ": " + RenameFields(error, names));
}

std::string Quoted(const ParameterRow& row) {
  std::string out;
  out.append("'").append(row.key).append("'");
  return out;
}

void ApplyKey(const TomlReader& r, const toml::table& t, std::string_view ctx,
              const ParameterRow& row, int index, ModelConfig* config) {
  const toml::node& n = *t.get(row.key);
  const std::string where = std::string(ctx) + ": " + Quoted(row);
  switch (row.type) {
    case ParameterType::kReal: {
      const double v = *r.Number(t, row.key, ctx);
      CheckRange(r, n, row, ctx, v);
      config->SetReal(index, v);
      return;
    }
    case ParameterType::kInteger: {
      if (!n.is_integer()) r.Fail(&n, where + " must be an integer");
      const double v = static_cast<double>(*n.value<int64_t>());
      CheckRange(r, n, row, ctx, v);
      config->SetReal(index, v);
      return;
    }
    case ParameterType::kBool:
      config->SetReal(index, *r.Bool(t, row.key, ctx) ? 1.0 : 0.0);
      return;
    case ParameterType::kPair: {
      const auto p = *r.Pair(t, row.key, ctx);
      CheckRange(r, n, row, ctx, p.first);
      CheckRange(r, n, row, ctx, p.second);
      config->SetPair(index, {p.first, p.second});
      return;
    }
    case ParameterType::kChoice: {
      const std::string word = *r.String(t, row.key, ctx);
      if (!config->SetText(index, word))
        r.Fail(&n, where + ": unknown " + std::string(row.name) + " '" + EchoText(word) + "' (" +
                       ListedWords(row.choices) + ")");
      return;
    }
  }
}

}  // namespace

void ApplyParameterKeys(const TomlReader& r, const toml::table& t, std::string_view ctx,
                        ModelConfig* config) {
  const std::vector<ParameterRow>& rows = config->model().parameters;
  for (int i = 0; i < static_cast<int>(rows.size()); ++i)
    if (t.contains(rows[i].key)) ApplyKey(r, t, ctx, rows[i], i, config);
}

bool IsParameterKey(const Model& model, std::string_view key) {
  for (const ParameterRow& row : model.parameters)
    if (row.key == key) return true;
  return false;
}

}  // namespace obsverify
