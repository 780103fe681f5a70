// cvode-bdf with the loop's analytic Jacobian (models/closed_loop_jacobian.h, CVLsJacFn) against
// CVODE's difference-quotient dense Jacobian (SimulationOptions::jacobian = kDifferenceQuotient)
// on the I&I loop and on Panel B's sign-STA loop, over a tolerance ladder. Errors are against a
// cvode-bdf run at rtol 1e-12 (analytic Jacobian), so rows of equal error can be read side by
// side: counters rhs_evals (right-hand side and quadrature calls, the difference quotients'
// included), jac_evals, steps, roots, and ise_err / isc_err (relative).
//
//   build/obsverify-bench --benchmark_filter='CvodeJacobian'
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "bench/keep.h"
#include "models/loop_config.h"
#include "solvers/loop/simulate.h"
#include "tests/solver_test_configs.h"

namespace obsverify {
namespace {

LoopConfig CvodeLoop(const std::string& which) {
  LoopConfig c;
  if (which == "ii") {
    c.scheme = Scheme::kIi;
    return c;
  }
  return testing::PanelBSign();  // Table 6's Panel B: the sign STA off its invariant
}

SimulationOptions CvodeOptions(double rtol, JacobianSource jac) {
  SimulationOptions o;
  o.solver = "cvode-bdf";
  o.T = 60;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  o.jacobian = jac;
  return o;
}

void BM_CvodeJacobian(benchmark::State& state, std::string which, JacobianSource jac, double rtol) {
  const LoopConfig c = CvodeLoop(which);
  const SimulationResult ref = Simulate(c, CvodeOptions(1e-12, JacobianSource::kAnalytic));
  if (!ref.ok()) {
    state.SkipWithError(("reference run: " + ref.message).c_str());
    return;
  }
  const SimulationOptions o = CvodeOptions(rtol, jac);
  SimulationResult r;
  for (auto _ : state) {
    r = Simulate(c, o);
    Keep(r.metrics.ise);
  }
  if (!r.ok()) {
    state.SkipWithError(r.message.c_str());
    return;
  }
  state.counters["rhs_evals"] = static_cast<double>(r.stats.rhs_evals);
  state.counters["jac_evals"] = static_cast<double>(r.stats.jac_evals);
  state.counters["steps"] = static_cast<double>(r.stats.steps);
  state.counters["roots"] = static_cast<double>(r.stats.roots);
  state.counters["sliding"] = static_cast<double>(r.stats.sliding_intervals);
  state.counters["ise_err"] = std::abs(r.metrics.ise - ref.metrics.ise) / ref.metrics.ise;
  state.counters["isc_err"] = std::abs(r.metrics.isc - ref.metrics.isc) / ref.metrics.isc;
}

const bool kRegistered = [] {
  for (const char* which : {"ii", "panelB-sta-sign"}) {
    for (double rtol : {1e-6, 1e-8, 1e-10}) {
      for (JacobianSource jac : {JacobianSource::kAnalytic, JacobianSource::kDifferenceQuotient}) {
        benchmark::RegisterBenchmark(
            fmt::format("CvodeJacobian/{}/{}/rtol={:g}", which, JacobianSourceName(jac), rtol)
                .c_str(),
            BM_CvodeJacobian, std::string(which), jac, rtol)
            ->Unit(benchmark::kMillisecond);
      }
    }
  }
  return true;
}();

}  // namespace
}  // namespace obsverify
