#include "cart_model.h"

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cart_loop.h"
#include "solvers/integrators/fixed_step_integrator.h"
#include "solvers/integrators/fixed_step_simulator.h"
#include "solvers/integrators/simulate_system.h"
#include "solvers/solver_registry.h"
#include "solvers/systems/table_model_config.h"

namespace own_model {
namespace {

using obsverify::ModelRecording;
using obsverify::ModelRunResult;
using obsverify::Parameter;
using obsverify::ParameterRow;
using obsverify::ParameterType;
using obsverify::SimulationOptions;
using obsverify::TimedKick;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// CartLoop's parameters and the whole initial state (CartLoop starts the cart at rest at 0).
struct CartConfig {
  CartParams p;
  double x1_0 = 0, x2_0 = 0;
};

using P = Parameter<CartConfig>;

// A real row: name, key and flag alike, as a model file's rows are.
P Real(std::string_view name, std::string_view default_text, std::string_view unit,
       std::string_view help, double (*get)(const CartConfig&), void (*set)(CartConfig&, double)) {
  P p;
  p.row.name = p.row.key = p.row.flag = name;
  p.row.type = ParameterType::kReal;
  p.row.default_text = default_text;
  p.row.unit = unit;
  p.row.help = help;
  p.row.axis = true;
  p.get = get;
  p.set = set;
  return p;
}

std::array<P, 13> MakeTable() {
  std::array<P, 13> t = {
      Real(
          "m", "1", "kg", "cart mass", [](const CartConfig& c) { return c.p.m; },
          [](CartConfig& c, double v) { c.p.m = v; }),
      Real(
          "b", "0.5", "N s/m", "viscous friction coefficient",
          [](const CartConfig& c) { return c.p.b; }, [](CartConfig& c, double v) { c.p.b = v; }),
      Real(
          "Fc", "0.3", "N", "Coulomb friction force, unknown to the observer",
          [](const CartConfig& c) { return c.p.Fc; }, [](CartConfig& c, double v) { c.p.Fc = v; }),
      Real(
          "k1", "2", "m/s", "observer gain on sign(eo)", [](const CartConfig& c) { return c.p.k1; },
          [](CartConfig& c, double v) { c.p.k1 = v; }),
      Real(
          "k2", "20", "m/s^2", "observer velocity gain on sign(eo)",
          [](const CartConfig& c) { return c.p.k2; }, [](CartConfig& c, double v) { c.p.k2 = v; }),
      Real(
          "kp", "25", "N/m", "proportional gain", [](const CartConfig& c) { return c.p.kp; },
          [](CartConfig& c, double v) { c.p.kp = v; }),
      Real(
          "kd", "10", "N s/m", "derivative gain", [](const CartConfig& c) { return c.p.kd; },
          [](CartConfig& c, double v) { c.p.kd = v; }),
      Real(
          "A", "1", "m", "reference amplitude", [](const CartConfig& c) { return c.p.A; },
          [](CartConfig& c, double v) { c.p.A = v; }),
      Real(
          "w", "2", "rad/s", "reference angular frequency",
          [](const CartConfig& c) { return c.p.w; }, [](CartConfig& c, double v) { c.p.w = v; }),
      Real(
          "x1_0", "0", "m", "initial value of x1 (cart position)",
          [](const CartConfig& c) { return c.x1_0; }, [](CartConfig& c, double v) { c.x1_0 = v; }),
      Real(
          "x2_0", "0", "m/s", "initial value of x2 (cart velocity)",
          [](const CartConfig& c) { return c.x2_0; }, [](CartConfig& c, double v) { c.x2_0 = v; }),
      Real(
          "xh1_0", "0.05", "m", "initial value of xh1 (observer's position estimate)",
          [](const CartConfig& c) { return c.p.xh1_0; },
          [](CartConfig& c, double v) { c.p.xh1_0 = v; }),
      Real(
          "xh2_0", "0.5", "m/s", "initial value of xh2 (observer's velocity estimate)",
          [](const CartConfig& c) { return c.p.xh2_0; },
          [](CartConfig& c, double v) { c.p.xh2_0 = v; }),
  };
  t[0].row.positive = true;  // m
  t[1].row.min = 0;          // b
  t[2].row.min = 0;          // Fc
  t[3].row.positive = true;  // k1: the sliding's sigma_eq = e2 / k1
  return t;
}

std::span<const P> CartParameters() {
  static const std::array<P, 13> table = MakeTable();
  return table;
}

// The outputs cart.toml declares, in its order: r, rdot, eo, u, e1, e2.
std::array<double, 6> Outputs(const CartParams& p, double t, std::span<const double> x,
                              const CartOutputs& y) {
  return {p.A * std::sin(p.w * t), p.A * p.w * std::cos(p.w * t), x[2] - x[0], y.u, y.e1, y.e2};
}

// Hands each sample at or after a multiple of the recording's `every` to its sink.
class CartTap {
 public:
  CartTap(const CartParams& p, const ModelRecording* recording)
      : p_(p), user_(recording != nullptr && recording->sink ? recording : nullptr) {}
  void operator()(const obsverify::BasicTrajectorySample<CartOutputs>& s) {
    if (user_ == nullptr) return;
    const double every = user_->every;
    if (every > 0) {
      if (s.t < next_ - 1e-9 * every) return;
      while (next_ <= s.t + 1e-9 * every) next_ += every;
    }
    const std::array<double, 6> out = Outputs(p_, s.t, s.x, s.out);
    user_->sink(obsverify::ModelSample{s.t, s.x, out});
  }
  bool active() const { return user_ != nullptr; }

 private:
  CartParams p_;
  const ModelRecording* user_;
  double next_ = 0;
};

bool CartFits(const CartConfig& /*c*/, const TimedKick& kick, const SimulationOptions& o,
              std::string* error) {
  return o.IsValid(error) && obsverify::KickFitsOptions(kick, o, error);
}

bool CartValid(const CartConfig& /*c*/, std::string* error) {
  error->clear();  // the rows carry every check
  return true;
}

obsverify::IntegrationResult<CartMetrics::kSize> Run(const CartLoop& cart,
                                                     const SimulationOptions& o,
                                                     const TimedKick& kick, CartTap* tap) {
  using obsverify::SolverId;
  const CartMetrics g;
  // A kick needs the fixed-step grid; the other solvers go through the generic dispatch.
  if (*obsverify::ParseSolver(o.solver) == SolverId::kEuler)
    return obsverify::SimulateFixedStepEverySample<obsverify::EulerIntegrator>(cart, o, g, *tap,
                                                                               kick);
  if (*obsverify::ParseSolver(o.solver) == SolverId::kRk4)
    return obsverify::SimulateFixedStepEverySample<obsverify::Rk4Integrator>(cart, o, g, *tap,
                                                                             kick);
  obsverify::BasicRecording<CartOutputs> rec;
  rec.every = 0;
  rec.sink = [tap](const obsverify::BasicTrajectorySample<CartOutputs>& s) { (*tap)(s); };
  return obsverify::SimulateSystem(cart, o, g, tap->active() ? &rec : nullptr);
}

ModelRunResult SimulateCart(const CartConfig& c, const TimedKick& kick, const SimulationOptions& o,
                            const ModelRecording* recording) {
  std::string error;
  if (!CartFits(c, kick, o, &error)) {
    ModelRunResult r;
    r.metrics.assign(CartMetrics::kSize, kNaN);
    r.status = obsverify::SimulationStatus::kFailed;
    r.message = error;
    return r;
  }
  const CartLoop cart = CartLoop(c.p).WithInitialState({c.x1_0, c.x2_0, c.p.xh1_0, c.p.xh2_0});
  CartTap tap(c.p, recording);
  const auto run = Run(cart, o, kick, &tap);
  ModelRunResult r = obsverify::ModelOutcome(run);  // status, message, statistics
  r.metrics.assign(CartMetrics::kSize, kNaN);
  if (run.ok()) r.metrics.assign(run.integrals.begin(), run.integrals.end());
  return r;
}

}  // namespace

const obsverify::Model& CartModel() {
  static const obsverify::Model model = [] {
    obsverify::Model m;
    m.name = "cart_cpp";
    m.description =
        "cart with Coulomb friction, a first-order sliding-mode observer and PD tracking (C++)";
    m.parameters = obsverify::RowsOf(CartParameters());
    m.schemes = {"default"};
    m.states = {{"x1", true, "cart position"},
                {"x2", true, "cart velocity"},
                {"xh1", true, "observer's position estimate"},
                {"xh2", true, "observer's velocity estimate"}};
    m.outputs = {"r", "rdot", "eo", "u", "e1", "e2"};
    m.metrics = {{"ise", "m^2 s", "integral of the squared tracking error"},
                 {"itae", "m s^2", "integral of t |e1|"},
                 {"isc", "N^2 s", "integral of the squared control"},
                 {"ise_e2", "m^2/s", "integral of the squared velocity error"}};
    m.capabilities.switching_surfaces = true;
    m.capabilities.sliding = true;
    m.capabilities.jacobian = false;  // CartLoop has no Linearize: rosenbrock4 is refused
    m.make = []() -> std::unique_ptr<obsverify::ModelConfig> {
      obsverify::ModelFunctions<CartConfig> f;
      f.valid = &CartValid;
      f.simulate = &SimulateCart;
      f.fits = &CartFits;
      return std::make_unique<obsverify::TableModelConfig<CartConfig>>(&CartModel(),
                                                                       CartParameters(), f);
    };
    return m;
  }();
  return model;
}

}  // namespace own_model

OBSVERIFY_REGISTER_MODEL(own_model::CartModel);
