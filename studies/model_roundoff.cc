#include "studies/model_roundoff.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace obsverify {
namespace {

// The row that sets a state's initial value: "<state>0" or "<state>_0"; -1 if none.
int InitialValueRow(const Model& model, std::string_view state) {
  for (const std::string& name : {std::string(state) + "0", std::string(state) + "_0"}) {
    const int row = model.ParameterIndex(name);
    if (row >= 0 && model.parameters[row].type == ParameterType::kReal) return row;
  }
  return -1;
}

// The "realisation" choice row of a model with realisations, or -1.
int RealisationRow(const Model& model) {
  if (!model.capabilities.realisations) return -1;
  const int row = model.ParameterIndex("realisation");
  return row >= 0 && model.parameters[row].type == ParameterType::kChoice ? row : -1;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

bool ModelRoundoffOptions::IsValid(std::string* error) const {
  if (!(std::isfinite(scale) && scale > 0)) {
    *error = "roundoff_scale must be > 0";
    return false;
  }
  for (double m : magnitudes)
    if (!(std::isfinite(m) && m >= 0 && m <= 1e-3)) {
      *error = "every round-off magnitude must be 0 (one ulp) or in (0, 1e-3]";
      return false;
    }
  return true;
}

std::string ModelRoundoffMember::Label(const Model& model) const {
  if (!realisation.empty()) return realisation;
  const std::string size_text = size == 0 ? "1ulp" : fmt::format("{:g}", size);
  return fmt::format("{}{}{}", model.states[state].name, sign > 0 ? "+" : "-", size_text);
}

std::unique_ptr<ModelConfig> ModelRoundoffMember::Apply(const ModelConfig& base,
                                                        double scale) const {
  std::unique_ptr<ModelConfig> c = base.Clone();
  if (!realisation.empty()) {
    const int row = RealisationRow(base.model());
    if (row >= 0) c->SetText(row, realisation);
    return c;
  }
  TimedKick kick = KickAt(0, state, size, sign);
  kick.scale = scale;
  const int row = InitialValueRow(base.model(), base.model().states[state].name);
  if (row >= 0) {
    c->SetReal(row, Kicked(kick, c->GetReal(row)));
  } else {
    c->SetKick(kick);
  }
  return c;
}

std::vector<ModelRoundoffMember> ModelRoundoffMembers(const Model& model,
                                                      const ModelRoundoffOptions& o,
                                                      std::string* note) {
  std::vector<ModelRoundoffMember> out;
  for (std::size_t s = 0; s < model.states.size(); ++s) {
    if (!model.states[s].kickable) continue;
    for (double m : o.magnitudes)
      for (double sign : {1.0, -1.0}) out.push_back({static_cast<int>(s), m, sign, {}});
  }
  if (const int row = RealisationRow(model); row >= 0) {
    const ParameterRow& r = model.parameters[row];
    std::string_view rest = r.choices;
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      const std::string_view word = rest.substr(0, comma);
      if (word != r.default_text) out.push_back({0, 0, 1, std::string(word)});
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  if (note != nullptr)
    *note = model.capabilities.realisations
                ? ""
                : fmt::format("model '{}' has no arithmetic realisations: plain members only",
                              model.name);
  return out;
}

ModelEnsembleSummary SummariseModelEnsemble(const Model& model, const ModelRunResult& exact,
                                            const std::vector<ModelRunResult>& members) {
  ModelEnsembleSummary e;
  e.members = static_cast<int>(members.size());
  std::vector<char> on_invariant;
  for (const ModelRunResult& m : members) {
    e.failed += !m.ok();
    on_invariant.push_back(m.ok() && model.invariant && m.on_invariant);
  }
  e.sensitive = e.failed > 0;
  e.metrics.resize(model.metrics.size());
  for (std::size_t k = 0; k < model.metrics.size(); ++k) {
    if (!exact.ok() || k >= exact.metrics.size() || std::isnan(exact.metrics[k])) continue;
    std::vector<double> values, finite;
    for (const ModelRunResult& m : members) {
      const double v = m.ok() && k < m.metrics.size() ? m.metrics[k] : NAN;
      values.push_back(v);
      if (!std::isnan(v)) finite.push_back(v);
    }
    if (finite.empty()) continue;
    ModelMetricSpread s;
    s.exact = exact.metrics[k];
    s.min = *std::min_element(finite.begin(), finite.end());
    s.max = *std::max_element(finite.begin(), finite.end());
    s.median = Median(finite);
    s.spread = s.max == s.min ? 0 : (s.max - s.min) / std::abs(s.median);
    s.analysis = AnalyseFigure(s.exact, values, on_invariant);
    e.sensitive |= s.analysis.cls != RoundoffClass::kRobust;
    e.metrics[k] = s;
  }
  return e;
}

std::optional<double> SpreadStat(const ModelMetricSpread& s, std::string_view stat) {
  if (stat == "min") return s.min;
  if (stat == "median") return s.median;
  if (stat == "max") return s.max;
  if (stat == "spread") return s.spread;
  return std::nullopt;
}

}  // namespace obsverify
