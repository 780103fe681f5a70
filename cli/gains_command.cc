// obsverify gains: a published STA gain pair against the Levant–Moreno prescription.
#include <fmt/format.h>

#include <memory>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "studies/gain_ratio.h"

namespace obsverify::cli {

void RegisterGains(CLI::App& app, Action* action) {
  struct Args {
    double alpha1 = 0, alpha2 = 0;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "gains", "Check a published STA pair (alpha1 integral, alpha2 proportional) against 1.430");
  sub->add_option("--alpha1", args->alpha1, "Integral gain alpha1")->required();
  sub->add_option("--alpha2", args->alpha2, "Proportional gain alpha2")->required();
  sub->add_flag("--json", args->json, "Print one JSON object instead of a table");
  sub->callback([args, action] {
    *action = [args]() {
      std::string error;
      static constexpr FieldFlag kFlags[] = {{"GainPair::alpha1", "--alpha1"},
                                             {"GainPair::alpha2", "--alpha2"}};
      if (!ValidGainPair(args->alpha1, args->alpha2, &error))
        throw UsageError(InFlagWords(error, kFlags));
      const GainRatioCheck g = CheckGainPair(args->alpha1, args->alpha2);
      if (args->json) {
        PrintJson({{"alpha1", g.alpha1},
                   {"alpha2", g.alpha2},
                   {"implied_L", g.implied_L},
                   {"required_kp", g.required_kp},
                   {"ratio", g.ratio},
                   {"required_ratio", kLevantRatio},
                   {"excess", g.excess}});
        return 0;
      }
      fmt::print("(alpha1, alpha2) = ({:g}, {:g})\n", g.alpha1, g.alpha2);
      fmt::print("  implied L = alpha1/1.1          {:.4g}\n", g.implied_L);
      fmt::print("  required kps = 1.5 sqrt(L)      {:.4g}\n", g.required_kp);
      fmt::print("  alpha2 / sqrt(alpha1)           {:.4g}   (required {:.4f})\n", g.ratio,
                 kLevantRatio);
      fmt::print("  excess                          {:.3g}x\n", g.excess);
      return 0;
    };
  });
}

}  // namespace obsverify::cli
