// obsverify poles: the pole analysis of paper section 3 (docs/model.md §3).
#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "studies/pole_analysis.h"

namespace obsverify::cli {
namespace {

nlohmann::json Complex(std::complex<double> z) {
  if (z.imag() == 0) return z.real();
  return {{"re", z.real()}, {"im", z.imag()}};
}

nlohmann::json Optional(const std::optional<double>& x) {
  return x ? nlohmann::json(*x) : nlohmann::json();
}

}  // namespace

void RegisterPoles(CLI::App& app, Action* action) {
  struct Args {
    double kp = 0, kv = 0;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("poles", "Poles, damping and nominal ISE of s^2 + kv s + kp");
  sub->add_option("--kp", args->kp, "Proportional gain")->required();
  sub->add_option("--kv", args->kv, "Derivative gain")->required();
  sub->add_flag("--json", args->json, "Print one JSON object instead of a table");
  sub->callback([args, action] {
    *action = [args]() {
      PoleAnalysisInput in;
      in.kp = args->kp;
      in.kv = args->kv;
      std::string error;
      static constexpr FieldFlag kFlags[] = {{"PoleAnalysisInput::kp", "--kp"},
                                             {"PoleAnalysisInput::kv", "--kv"}};
      if (!in.IsValid(&error)) throw UsageError(InFlagWords(error, kFlags));
      const PoleAnalysis a = AnalysePoles(in);
      if (args->json) {
        PrintJson({{"kp", in.kp},
                   {"kv", in.kv},
                   {"p1", Complex(a.p1)},
                   {"p2", Complex(a.p2)},
                   {"real_poles", a.real},
                   {"zeta", a.zeta},
                   {"omega_n", a.omega_n},
                   {"spread", a.spread},
                   {"ise_nom", a.ise_nom},
                   {"ise_nom_modal", Optional(a.ise_nom_modal)},
                   {"c1", a.c1},
                   {"c2", a.c2},
                   {"ise_dominant", a.ise_dominant},
                   {"euler_h_max_p1", a.euler_h_max_p1},
                   {"euler_h_max_p2", a.euler_h_max_p2},
                   {"friction_stiffness", a.friction_stiffness},
                   {"euler_h_max_friction", a.euler_h_max_friction}});
        return 0;
      }
      auto pole = [](std::complex<double> z) {
        return z.imag() == 0 ? fmt::format("{:.6g}", z.real())
                             : fmt::format("{:.6g} {:+.6g}i", z.real(), z.imag());
      };
      fmt::print("s^2 + {:g} s + {:g}   (e1(0) = {:g}, e1'(0) = {:g})\n", in.kv, in.kp, in.e0,
                 in.de0);
      fmt::print("  p1 (slow)            {}\n", pole(a.p1));
      fmt::print("  p2 (fast)            {}\n", pole(a.p2));
      fmt::print("  zeta                 {:.6g}\n", a.zeta);
      fmt::print("  spread |p2|/|p1|     {:.6g}\n", a.spread);
      fmt::print("  ISE_nom              {:.6g}\n", a.ise_nom);
      if (a.ise_nom_modal) fmt::print("  ISE_nom (modal)      {:.6g}\n", *a.ise_nom_modal);
      fmt::print("  dominant-pole ISE    {:.6g}\n", a.ise_dominant);
      fmt::print("  Euler h_max (p1)     {:.6g} s\n", a.euler_h_max_p1);
      fmt::print("  Euler h_max (p2)     {:.6g} s\n", a.euler_h_max_p2);
      fmt::print("  Euler h_max friction {:.6g} s  (th2 vt / J = {:.6g} 1/s)\n",
                 a.euler_h_max_friction, a.friction_stiffness);
      return 0;
    };
  });
}

}  // namespace obsverify::cli
