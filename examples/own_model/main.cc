// The cart of cart_loop.h through obsverify's solvers and studies, with its figures checked
// against the closed form and the reference solver. Exit status 1 if a check fails.
// docs/extending.md walks through it.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "cart_loop.h"
#include "solvers/integrators/simulate_system.h"  // SimulateSystem: any system, any integrand
#include "studies/convergence.h"                  // ThreeGridConvergence: order, Richardson, GCI

namespace {

using obsverify::IntegrationResult;
using obsverify::SimulationOptions;
using own_model::CartLoop;

constexpr double kT = 10;
constexpr std::array<const char*, 4> kNames{"ISE", "ITAE", "ISC", "ISE(e2)"};

struct Run {
  std::string label;
  IntegrationResult<4> result;
  double e2_end = std::nan("");  // e2(T) and x2(T), for the closed-form check
  double x2_end = std::nan("");
};

Run RunCart(const CartLoop& cart, const std::string& solver, double dt, double rtol) {
  SimulationOptions o;
  o.solver = solver;
  o.T = kT;
  o.dt = dt;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  o.max_steps = 200'000;
  Run run;
  run.label = std::isnan(dt) ? fmt::format("{} rtol {:g}", solver, rtol)
                             : fmt::format("{} h {:g}", solver, dt);
  obsverify::BasicRecording<own_model::CartOutputs> rec;
  rec.every = kT;  // t = 0 and t = T
  rec.sink = [&](const obsverify::BasicTrajectorySample<own_model::CartOutputs>& s) {
    run.e2_end = s.out.e2;
    run.x2_end = s.x[1];
  };
  run.result = obsverify::SimulateSystem(cart, o, own_model::CartMetrics{}, &rec);
  return run;
}

int failures = 0;
void Check(bool ok, const std::string& what) {
  fmt::print("  [{}] {}\n", ok ? "pass" : "FAIL", what);
  if (!ok) ++failures;
}

double Rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

void PrintRuns(const std::vector<Run>& runs, const Run& ref) {
  fmt::print("cart with viscous + Coulomb friction, first-order SMO, PD tracking; T = {:g} s\n",
             kT);
  fmt::print("{:<22} {:<8} {:>7} {:>8} {:>6} {:>5} {:>13} {:>13} {:>13} {:>11} {:>10}\n", "run",
             "status", "steps", "rhs", "roots", "slide", "ISE", "ITAE", "ISC", "ISE(e2)",
             "ISE vs ref");
  for (const Run& r : runs) {
    const auto& q = r.result.integrals;
    const auto& s = r.result.stats;
    fmt::print(
        "{:<22} {:<8} {:>7} {:>8} {:>6} {:>5} {:>13.7g} {:>13.7g} {:>13.7g} {:>11.5g} {:>10.2e}\n",
        r.label, obsverify::StatusName(r.result.status), s.steps, s.rhs_evals, s.roots,
        s.sliding_intervals, q[0], q[1], q[2], q[3],
        r.result.ok() ? Rel(q[0], ref.result.integrals[0]) : std::nan(""));
    if (!r.result.ok()) fmt::print("    {}\n", r.result.message);
  }
}

// Step convergence of Euler from the three finest steps (docs/model.md §3's arithmetic): the
// finest three of `euler`, coarsest first, each step half the one before.
std::array<obsverify::MetricConvergence, 4> EulerConvergence(std::span<const Run> euler,
                                                             const Run& ref) {
  fmt::print("\neuler, three finest steps: observed order, Richardson extrapolate, GCI\n");
  const std::size_t n = euler.size();
  std::array<obsverify::MetricConvergence, 4> conv;
  for (int m = 0; m < 4; ++m) {
    const double f1 = euler[n - 1].result.integrals[m], f2 = euler[n - 2].result.integrals[m],
                 f3 = euler[n - 3].result.integrals[m];
    conv[m] = obsverify::ThreeGridConvergence(f1, f2, f3, 2.0, 2.0);
    const double rich = conv[m].richardson.value_or(std::nan(""));
    fmt::print("  {:<8} p = {:6.3f}  Richardson {:13.9g} (vs ref {:9.2e})  GCI {:9.2e}  {}\n",
               kNames[m], conv[m].order.p.value_or(std::nan("")), rich,
               Rel(rich, ref.result.integrals[m]), conv[m].gci.value_or(std::nan("")),
               conv[m].order.note);
  }
  return conv;
}

struct Ensemble {
  double spread = 0;  // the largest relative change of the ISE
  int failed = 0;
};

// Round-off ensemble: the initial velocity estimate kicked by 1 ulp up to 1e-12 (relative),
// Euler at 1 ms: a figure that moves by more than the kick is one of the arithmetic.
Ensemble RoundoffEnsemble(const CartLoop& cart, const Run& base) {
  fmt::print("\nround-off ensemble, euler h 1e-3: xh2(0) * (1 + d)\n");
  Ensemble e;
  for (double d : {std::numeric_limits<double>::epsilon(), 1e-15, 1e-14, 1e-12}) {
    for (double sign : {1.0, -1.0}) {
      CartLoop::State x0 = cart.initial_state();
      x0[3] *= 1 + sign * d;
      const Run member = RunCart(cart.WithInitialState(x0), "euler", 1e-3, 0);
      if (!member.result.ok()) {
        ++e.failed;
        continue;
      }
      const double rel = Rel(member.result.integrals[0], base.result.integrals[0]);
      e.spread = std::max(e.spread, rel);
      fmt::print("  d = {:+8.1e}  ISE {:.15g}  relative change {:9.2e}\n", sign * d,
                 member.result.integrals[0], rel);
    }
  }
  return e;
}

}  // namespace

int main() {
  const own_model::CartParams p;
  const CartLoop cart(p);

  // The reference: CVODE BDF at a tight tolerance, every switching located as a root and the
  // observer's sliding integrated as Filippov dynamics.
  const Run ref = RunCart(cart, "cvode-bdf", std::nan(""), 1e-10);
  std::vector<Run> runs;
  const std::vector<double> hs{2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4};
  for (double h : hs) runs.push_back(RunCart(cart, "euler", h, 0));
  runs.push_back(RunCart(cart, "rk4", 1e-3, 0));
  runs.push_back(RunCart(cart, "rk4", 2.5e-4, 0));
  runs.push_back(RunCart(cart, "dopri5", std::nan(""), 1e-8));
  runs.push_back(RunCart(cart, "cvode-bdf", std::nan(""), 1e-8));
  runs.push_back(ref);
  const std::span<const Run> euler(runs.data(), hs.size());
  const Run& cvode8 = runs[runs.size() - 2];
  PrintRuns(runs, ref);
  const std::array<obsverify::MetricConvergence, 4> conv = EulerConvergence(euler, ref);
  const Ensemble ensemble = RoundoffEnsemble(cart, euler[1]);

  fmt::print("\nchecks\n");
  const double e2_closed = p.Fc / p.m / (p.b / p.m + p.k2 / p.k1);
  const auto& rq = ref.result.integrals;
  const Run& finest = euler.back();
  Check(ref.result.ok() && ref.result.stats.roots > 0 && ref.result.stats.sliding_intervals > 0,
        fmt::format("reference finished, {} roots, {} sliding intervals", ref.result.stats.roots,
                    ref.result.stats.sliding_intervals));
  Check(Rel(ref.e2_end, std::copysign(e2_closed, ref.x2_end)) < 1e-4,
        fmt::format("sliding velocity error e2(T) = {:.9g}, closed form sign(x2) Fc/(m(b/m + "
                    "k2/k1)) = {:.9g}",
                    ref.e2_end, std::copysign(e2_closed, ref.x2_end)));
  Check(cvode8.result.ok() && Rel(cvode8.result.integrals[0], rq[0]) < 1e-5,
        "cvode-bdf at rtol 1e-8 within 1e-5 of the reference (ISE)");
  Check(conv[0].order.p && std::abs(*conv[0].order.p - 1) < 0.2,
        "euler converges at order 1 (ISE)");
  bool all_close = true;
  for (int m = 0; m < 4; ++m) all_close &= Rel(finest.result.integrals[m], rq[m]) < 1e-2;
  Check(all_close, "euler at the finest step within 1% of the reference, every figure");
  Check(conv[0].richardson &&
            std::abs(*conv[0].richardson - rq[0]) < std::abs(finest.result.integrals[0] - rq[0]),
        "the Richardson extrapolate is closer to the reference than the finest euler (ISE)");
  Check(ensemble.failed == 0 && ensemble.spread < 1e-6,
        fmt::format("round-off ensemble: all members finished, ISE moves by {:.2e} at most",
                    ensemble.spread));
  fmt::print("{}\n",
             failures == 0 ? "all checks passed" : fmt::format("{} checks failed", failures));
  return failures == 0 ? 0 : 1;
}
