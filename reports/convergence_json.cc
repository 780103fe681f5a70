#include "reports/convergence_json.h"

#include <fmt/format.h>

#include "reports/result_json.h"
#include "reports/study_json.h"
#include "solvers/loop/simulate.h"

namespace obsverify::reports {
namespace {

nlohmann::json Opt(const std::optional<double>& x) {
  return x ? NumberOrNull(*x) : nlohmann::json();
}

template <class F>
nlohmann::json PerMetric(F f) {
  nlohmann::json j;
  for (int m = 0; m < 3; ++m) j[kMetricNames[m]] = f(m);
  return j;
}

}  // namespace

nlohmann::json ConvergenceJson(const ConvergenceReport& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (const ConvergenceRow& row : r.rows) {
    nlohmann::json j = {{"h", row.h},
                        {"status", std::string(StatusName(row.result.status))},
                        {"steps", row.result.stats.steps}};
    for (int m = 0; m < 3; ++m)
      j[kMetricNames[m]] =
          row.result.ok() ? NumberOrNull(MetricValue(row.result.metrics, m)) : nlohmann::json();
    j["change"] = PerMetric([&](int m) { return Opt(row.change[m]); });
    j["order"] = PerMetric([&](int m) { return Opt(row.order[m]); });
    j["reference_distance"] = PerMetric([&](int m) { return Opt(row.reference_distance[m]); });
    if (!row.result.ok()) j["message"] = row.result.message;
    rows.push_back(j);
  }
  nlohmann::json order = PerMetric([&](int m) {
    const OrderEstimate& o = r.metrics[m].order;
    return nlohmann::json{{"p", Opt(o.p)}, {"oscillatory", o.oscillatory}, {"note", o.note}};
  });
  nlohmann::json reference = {{"solver", r.reference.solver},
                              {"available", r.reference.available},
                              {"note", r.reference.note}};
  if (r.reference.available) {
    for (int m = 0; m < 3; ++m)
      reference[kMetricNames[m]] = NumberOrNull(MetricValue(r.reference.result.metrics, m));
  }
  SimulationOptions o = r.options;
  if (!r.rows.empty()) o.dt = r.rows.back().h;
  nlohmann::json config = ConfigJson(ResolveConfig(r.config, o), o);
  config.erase("dt");
  config.erase("layer_width");
  return {{"config", config},
          {"rows", rows},
          {"observed_order", order},
          {"richardson", PerMetric([&](int m) { return Opt(r.metrics[m].richardson); })},
          {"gci", PerMetric([&](int m) { return Opt(r.metrics[m].gci); })},
          {"gci_safety_factor", 1.25},
          {"reference", reference}};
}

std::string ConvergenceText(const ConvergenceReport& r) {
  const bool ref = r.reference.available;
  std::string s = fmt::format("{:>10} {:>14} {:>11} {:>14} {:>11} {:>14} {:>11}{}\n", "h", "ISE",
                              "dISE", "ITAE", "dITAE", "ISC", "dISC",
                              ref ? fmt::format(" {:>11} {:>11}", "ISE-ref", "ISC-ref") : "");
  for (const ConvergenceRow& row : r.rows) {
    s += fmt::format("{:>10.4g}", row.h);
    for (int m = 0; m < 3; ++m) {
      s += row.result.ok() ? fmt::format(" {:>14.8g}", MetricValue(row.result.metrics, m))
                           : fmt::format(" {:>14}", StatusName(row.result.status));
      s += row.change[m] ? fmt::format(" {:>11.3e}", *row.change[m]) : fmt::format(" {:>11}", "");
    }
    if (ref) {
      for (int m : {0, 2}) {
        s += row.reference_distance[m] ? fmt::format(" {:>+11.2e}", *row.reference_distance[m])
                                       : fmt::format(" {:>11}", "");
      }
    }
    s += "\n";
  }
  for (int m = 0; m < 3; ++m) {
    const MetricConvergence& mc = r.metrics[m];
    s += fmt::format("{:<5} observed order p = {}", kMetricNames[m],
                     mc.order.p ? fmt::format("{:.3f}", *mc.order.p) : "-");
    if (mc.richardson) s += fmt::format("  Richardson {:.8g}", *mc.richardson);
    if (mc.gci) s += fmt::format("  GCI {:.3e} (Fs 1.25)", *mc.gci);
    if (!mc.order.note.empty()) s += "  (" + mc.order.note + ")";
    s += "\n";
  }
  if (ref) s += "(ISE-ref, ISC-ref: relative distance (f(h) - f_ref) / |f_ref|)\n";
  s += "reference " + r.reference.solver + ": ";
  if (r.reference.available) {
    s += fmt::format("ISE {:.8g} ITAE {:.8g} ISC {:.8g}\n", r.reference.result.metrics.ise,
                     r.reference.result.metrics.itae, r.reference.result.metrics.isc);
  } else {
    s += r.reference.note + "\n";
  }
  return s;
}

}  // namespace obsverify::reports
