#include "api/parameter_args.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <vector>

#include "api/number_syntax.h"
#include "models/field_message.h"
#include "models/parameter_docs.h"
#include "solvers/systems/table_model_config.h"

namespace obsverify::api {
namespace {

// The row's range check in the flag's words ("--nu = -1: must be > 0").
void CheckRange(const ParameterRow& row, double value) {
  const std::string error = CheckRowValue(row, value);
  if (error.empty()) return;
  const std::string flag = DashedFlag(row.flag);
  const FieldName names[] = {{row.name, flag}};
  throw UsageError(RenameFields(error, names));
}

double ParseInteger(const ParameterRow& row, const std::string& text) {
  const std::string flag = DashedFlag(row.flag);
  const std::string why = IntegerSyntaxError(text, row.min < 0);
  if (!why.empty()) throw UsageError(flag + ": " + why);
  std::int64_t v = 0;
  const char* first = text.data() + (text.starts_with('+') ? 1 : 0);
  const auto [ptr, ec] = std::from_chars(first, text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size())
    throw UsageError(flag + ": '" + text + "' is out of range");
  return static_cast<double>(v);
}

double ParseBool(const ParameterRow& row, const std::string& text) {
  if (text == "true" || text == "1") return 1;
  if (text == "false" || text == "0") return 0;
  throw UsageError(DashedFlag(row.flag) + ": '" + text + "' is not true or false");
}

// Parses `text` by the row's type and, with `set`, stores it in row `index` of `config`.
void ApplyValue(const ParameterRow& row, int index, const std::string& text, bool set,
                ModelConfig* config) {
  const std::string flag = DashedFlag(row.flag);
  switch (row.type) {
    case ParameterType::kReal:
    case ParameterType::kInteger:
    case ParameterType::kBool: {
      const double v = row.type == ParameterType::kReal      ? ParseNumber(flag, text)
                       : row.type == ParameterType::kInteger ? ParseInteger(row, text)
                                                             : ParseBool(row, text);
      if (!set) return;
      if (row.type != ParameterType::kBool) CheckRange(row, v);
      config->SetReal(index, v);
      return;
    }
    case ParameterType::kPair: {
      const std::array<double, 2> v = ParseList<2>(flag, text);
      if (!set) return;
      CheckRange(row, v[0]);
      CheckRange(row, v[1]);
      config->SetPair(index, v);
      return;
    }
    case ParameterType::kChoice:
      if (set ? !config->SetText(index, text) : !AppliesTo({.schemes = row.choices}, text))
        throw UsageError(flag + ": unknown " + std::string(row.name) + " '" + text + "' (" +
                         ListedWords(row.choices) + ")");
      return;
  }
}

// Applies the rows of one config; the scheme row first, so that the others' notes know it.
void ApplyOne(const ParameterArgs& args, ModelConfig* config, Notes* notes) {
  const std::vector<ParameterRow>& rows = config->model().parameters;
  std::vector<int> order;
  for (int i = 0; i < static_cast<int>(rows.size()); ++i)
    if (rows[i].name == "scheme")
      order.insert(order.begin(), i);
    else
      order.push_back(i);
  for (const int i : order) {
    const ParameterRow& row = rows[i];
    const auto it = args.by_flag.find(row.flag);
    const bool given = it != args.by_flag.end() && it->second.has_value();
    if (!given) {
      if (row.required) throw UsageError(DashedFlag(row.flag) + " is required");
      continue;
    }
    const std::string scheme = config->scheme();
    const bool applies = AppliesTo(row, scheme);
    if (!applies)
      notes->push_back(DashedFlag(row.flag) + " is used by --scheme " + ListedWords(row.schemes) +
                       " only");
    ApplyValue(row, i, *it->second, applies, config);
  }
}

}  // namespace

bool ParameterArgs::Given(std::string_view flag) const {
  const auto it = by_flag.find(flag);
  return it != by_flag.end() && it->second.has_value();
}

void ApplyParameterArgs(const ParameterArgs& args, ModelConfig* config, Notes* notes) {
  ModelConfig* const configs[] = {config};
  ApplyParameterArgs(args, configs, notes);
}

void ApplyParameterArgs(const ParameterArgs& args, std::span<ModelConfig* const> configs,
                        Notes* notes) {
  for (const auto& [flag, value] : args.by_flag) {
    if (!value.has_value()) continue;
    bool known = false;
    for (const ModelConfig* c : configs)
      for (const ParameterRow& row : c->model().parameters) known = known || row.flag == flag;
    if (!known)
      throw UsageError(DashedFlag(flag) + " is not a parameter of model '" +
                       std::string(configs.front()->model().name) + "' (see `obsverify models`)");
  }
  for (ModelConfig* c : configs) ApplyOne(args, c, notes);
}

}  // namespace obsverify::api
