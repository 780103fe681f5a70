// A C++ model outside the registry's built-in list, registered with OBSVERIFY_REGISTER_MODEL
// and linked with obsverify's main (tests/user_model_test.cc): x' = -a x, metric ise = int x^2,
// no Jacobian, so that a solver needing one is refused with the capability's name.
#include <array>
#include <memory>
#include <span>
#include <string>

#include "solvers/integrators/simulate_system.h"
#include "solvers/systems/table_model_config.h"

namespace user_test {
namespace {

struct DecayConfig {
  double a = 1.0, x0 = 1.0;
};

struct DecayOutputs {
  double x = 0;
};

struct DecaySystem {
  static constexpr int kSize = 1;
  using State = std::array<double, kSize>;
  DecayConfig c;
  State initial_state() const { return {c.x0}; }
  DecayOutputs Evaluate(double /*t*/, const State& x, State* dxdt) const {
    if (dxdt != nullptr) (*dxdt)[0] = -c.a * x[0];
    return {x[0]};
  }
};

struct DecayIse {
  static constexpr int kSize = 1;
  std::array<double, kSize> operator()(double /*t*/, const DecayOutputs& y) const {
    return {y.x * y.x};
  }
};

using P = obsverify::Parameter<DecayConfig>;

std::span<const P> DecayParameters() {
  static const std::array<P, 2> table = [] {
    P a, x0;
    a.row.name = a.row.key = a.row.flag = "a";
    a.row.default_text = "1";
    a.row.unit = "1/s";
    a.row.help = "decay rate";
    a.row.positive = true;
    a.get = [](const DecayConfig& c) { return c.a; };
    a.set = [](DecayConfig& c, double v) { c.a = v; };
    x0.row.name = x0.row.key = x0.row.flag = "x0";
    x0.row.default_text = "1";
    x0.row.help = "initial state";
    x0.get = [](const DecayConfig& c) { return c.x0; };
    x0.set = [](DecayConfig& c, double v) { c.x0 = v; };
    return std::array<P, 2>{a, x0};
  }();
  return table;
}

obsverify::ModelRunResult Simulate(const DecayConfig& c, const obsverify::TimedKick& /*kick*/,
                                   const obsverify::SimulationOptions& o,
                                   const obsverify::ModelRecording* /*recording*/) {
  const auto run = obsverify::SimulateSystem(DecaySystem{c}, o, DecayIse{});
  obsverify::ModelRunResult r;
  r.status = run.status;
  r.message = run.message;
  r.t_end = run.t_end;
  r.stats = run.stats;
  r.metrics = {run.integrals[0]};
  return r;
}

}  // namespace

const obsverify::Model& DecayModel() {
  static const obsverify::Model model = [] {
    obsverify::Model m;
    m.name = "decay";
    m.description = "x' = -a x, a test model registered from outside the registry";
    m.parameters = obsverify::RowsOf(DecayParameters());
    m.schemes = {"default"};
    m.states = {{"x", false, "the state"}};
    m.metrics = {{"ise", "s", "integral of x^2"}};
    m.make = []() -> std::unique_ptr<obsverify::ModelConfig> {
      obsverify::ModelFunctions<DecayConfig> f;
      f.simulate = &Simulate;
      return std::make_unique<obsverify::TableModelConfig<DecayConfig>>(&DecayModel(),
                                                                        DecayParameters(), f);
    };
    return m;
  }();
  return model;
}

}  // namespace user_test

OBSVERIFY_REGISTER_MODEL(user_test::DecayModel);
