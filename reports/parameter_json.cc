#include "reports/parameter_json.h"

#include <cmath>
#include <cstdint>
#include <string>

namespace obsverify::reports {
namespace {

nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json RowJson(const ModelConfig& config, const ParameterRow& row, int index) {
  switch (row.type) {
    case ParameterType::kReal:
      return Number(config.GetReal(index));
    case ParameterType::kInteger: {
      const double v = config.GetReal(index);
      return std::isfinite(v) ? nlohmann::json(static_cast<std::int64_t>(v)) : nlohmann::json();
    }
    case ParameterType::kBool:
      return config.GetReal(index) != 0;
    case ParameterType::kChoice:
      return config.GetText(index);
    case ParameterType::kPair: {
      const auto p = config.GetPair(index);
      return nlohmann::json::array({Number(p[0]), Number(p[1])});
    }
  }
  return nullptr;
}

}  // namespace

nlohmann::json ParametersJson(const ModelConfig& config) {
  nlohmann::json j = nlohmann::json::object();
  const std::vector<ParameterRow>& rows = config.model().parameters;
  const std::string scheme = config.scheme();
  for (int i = 0; i < static_cast<int>(rows.size()); ++i)
    if (AppliesTo(rows[i], scheme)) j[std::string(rows[i].name)] = RowJson(config, rows[i], i);
  return j;
}

}  // namespace obsverify::reports
