#include "studies/spec/formulas.h"

#include <array>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <vector>

#include "models/plant.h"
#include "models/sta_observer.h"
#include "studies/gain_ratio.h"
#include "studies/pole_analysis.h"
#include "studies/spec/user_text.h"

namespace obsverify {
namespace {

struct Formula {
  std::string_view name;
  std::vector<std::string_view> required;
  std::vector<std::string_view> optional;
  std::function<std::optional<double>(const FormulaArgs&, std::string*)> eval;
};

double Arg(const FormulaArgs& a, std::string_view k, double fallback = 0) {
  const auto it = a.find(k);
  return it == a.end() ? fallback : it->second;
}

std::optional<PoleAnalysis> Poles(const FormulaArgs& a, std::string* error) {
  PoleAnalysisInput in;
  in.kp = Arg(a, "kp");
  in.kv = Arg(a, "kv");
  in.e0 = Arg(a, "e0", in.e0);
  in.de0 = Arg(a, "de0", in.de0);
  if (!in.IsValid(error)) return std::nullopt;
  return AnalysePoles(in);
}

Formula PoleField(std::string_view name,
                  std::function<std::optional<double>(const PoleAnalysis&)> f) {
  return {name,
          {"kp", "kv"},
          {"e0", "de0"},
          [f](const FormulaArgs& a, std::string* error) -> std::optional<double> {
            const auto p = Poles(a, error);
            if (!p) return std::nullopt;
            const auto v = f(*p);
            if (!v && error != nullptr) *error = "not defined for complex poles";
            return v;
          }};
}

Formula GainField(std::string_view name, double GainRatioCheck::*field) {
  return {name,
          {"alpha1", "alpha2"},
          {},
          [field](const FormulaArgs& a, std::string* error) -> std::optional<double> {
            const double a1 = Arg(a, "alpha1"), a2 = Arg(a, "alpha2");
            if (!ValidGainPair(a1, a2, error)) return std::nullopt;
            return CheckGainPair(a1, a2).*field;
          }};
}

const std::vector<Formula>& Formulas() {
  using P = const PoleAnalysis&;
  static const std::vector<Formula> kFormulas = {
      PoleField("poles.p1", [](P p) { return p.p1.real(); }),
      PoleField("poles.p2", [](P p) { return p.p2.real(); }),
      PoleField("poles.p1_abs", [](P p) { return std::abs(p.p1); }),
      PoleField("poles.p1_abs_re", [](P p) { return std::abs(p.p1.real()); }),
      PoleField("poles.zeta", [](P p) { return p.zeta; }),
      PoleField("poles.omega_n", [](P p) { return p.omega_n; }),
      PoleField("poles.spread", [](P p) { return p.spread; }),
      PoleField("poles.ise_nom", [](P p) { return p.ise_nom; }),
      PoleField("poles.ise_nom_modal", [](P p) { return p.ise_nom_modal; }),
      PoleField("poles.ise_dominant", [](P p) { return p.ise_dominant; }),
      PoleField("poles.euler_h_max_p1", [](P p) { return p.euler_h_max_p1; }),
      PoleField("poles.euler_h_max_p2", [](P p) { return p.euler_h_max_p2; }),
      PoleField("poles.friction_stiffness", [](P p) { return p.friction_stiffness; }),
      PoleField("poles.euler_h_max_friction", [](P p) { return p.euler_h_max_friction; }),
      // Slow root at s = -a: a^2 - kv a + kp = 0, so kv = (a^2 + kp) / a.
      {"poles.kv_for_slow_pole",
       {"kp", "a"},
       {},
       [](const FormulaArgs& a, std::string* error) -> std::optional<double> {
         const double kp = Arg(a, "kp"), s = Arg(a, "a");
         if (!(kp > 0 && s > 0 && s * s <= kp)) {
           if (error) *error = "needs kp > 0 and 0 < a <= sqrt(kp) (a slow real root)";
           return std::nullopt;
         }
         return (s * s + kp) / s;
       }},
      GainField("gains.implied_L", &GainRatioCheck::implied_L),
      GainField("gains.required_kp", &GainRatioCheck::required_kp),
      GainField("gains.ratio", &GainRatioCheck::ratio),
      GainField("gains.excess", &GainRatioCheck::excess),
      {"gains.levant_ratio",
       {},
       {},
       [](const FormulaArgs&, std::string*) -> std::optional<double> { return kLevantRatio; }},
      {"sta.kps",
       {"L"},
       {},
       [](const FormulaArgs& a, std::string*) -> std::optional<double> {
         return StaProportionalGain(Arg(a, "L"));
       }},
      {"sta.kis",
       {"L"},
       {},
       [](const FormulaArgs& a, std::string*) -> std::optional<double> {
         return StaIntegralGain(Arg(a, "L"));
       }},
      {"ii.pole",
       {},
       {"k1"},
       [](const FormulaArgs& a, std::string*) -> std::optional<double> {
         constexpr PlantParams p = PlantParams::Pendulum();
         return -(p.th1 + Arg(a, "k1", 1.0)) / p.J;
       }},
      {"ii.kp_eff",
       {"kp", "kv"},
       {"k1"},
       [](const FormulaArgs& a, std::string*) -> std::optional<double> {
         constexpr PlantParams p = PlantParams::Pendulum();
         return Arg(a, "kp") + Arg(a, "kv") * Arg(a, "k1", 1.0) / p.J;
       }},
  };
  return kFormulas;
}

const Formula* Find(std::string_view name) {
  for (const Formula& f : Formulas())
    if (f.name == name) return &f;
  return nullptr;
}

}  // namespace

bool CheckFormula(std::string_view name, const FormulaArgs& args, std::string* error) {
  auto fail = [&](std::string why) {
    if (error != nullptr) *error = std::move(why);
    return false;
  };
  const Formula* f = Find(name);
  if (f == nullptr) {
    std::string known;
    for (const Formula& g : Formulas()) known += (known.empty() ? "" : ", ") + std::string(g.name);
    return fail("unknown formula '" + EchoText(name) + "' (known: " + known + ")");
  }
  for (std::string_view r : f->required)
    if (!args.contains(r))
      return fail("formula " + std::string(name) + " needs argument '" + std::string(r) + "'");
  for (const auto& [k, v] : args) {
    bool known = false;
    for (std::string_view r : f->required) known |= (r == k);
    for (std::string_view o : f->optional) known |= (o == k);
    if (!known)
      return fail("formula " + std::string(name) + " has no argument '" + EchoText(k) + "'");
    if (!std::isfinite(v)) return fail("argument '" + EchoText(k) + "' must be finite");
  }
  return true;
}

std::optional<double> EvaluateFormula(std::string_view name, const FormulaArgs& args,
                                      std::string* error) {
  if (!CheckFormula(name, args, error)) return std::nullopt;
  return Find(name)->eval(args, error);
}

}  // namespace obsverify
