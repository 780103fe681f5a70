// obsverify reproduce: for now the paper's Panel A and Panel B rows (Table 6), ours beside the
// published ones. The full report (every table, plots) comes with the studies issue.
#include <fmt/format.h>

#include <memory>
#include <string>
#include <vector>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "solvers/simulate.h"

namespace obsverify::cli {
namespace {

struct PanelRow {
  std::string label;
  Scheme scheme;
  double kp, kv, L;
  double xh2_0;
  std::optional<std::array<double, 2>> prior;
  Metrics published;
};

std::vector<PanelRow> PanelRows() {
  const std::array<double, 2> wrong_prior{0.01, 0.01};
  return {
      {"A  I&I", Scheme::kIi, 1600, 1100, 0, 0, std::nullopt, {0.00690, 0.0558, 2285}},
      {"A  STA+b.l. L=15",
       Scheme::kStaBoundaryLayer,
       1600,
       1100,
       15,
       0,
       std::nullopt,
       {0.02985, 0.1422, 2082}},
      {"A  STA+sign L=15",
       Scheme::kStaSign,
       1600,
       1100,
       15,
       0,
       std::nullopt,
       {0.03022, 5.1414, 2179}},
      {"B  I&I (1600,400)", Scheme::kIi, 1600, 400, 0, 0, std::nullopt, {0.00398, 0.0230, 2131}},
      {"B  STA+b.l. (6400,160) L=40",
       Scheme::kStaBoundaryLayer,
       6400,
       160,
       40,
       2,
       wrong_prior,
       {0.00249, 0.0676, 2361}},
      {"B  STA+sign (6400,160) L=40",
       Scheme::kStaSign,
       6400,
       160,
       40,
       2,
       wrong_prior,
       {0.00209, 0.3621, 3436}},
  };
}

}  // namespace

void RegisterReproduce(CLI::App& app, Action* action) {
  auto out = std::make_shared<std::string>("reports/out");
  CLI::App* sub =
      app.add_subcommand("reproduce", "Recompute the paper's tables beside the published values");
  sub->add_option("--out", *out, "Report folder [reports/out]");
  sub->callback([action] {
    *action = [] {
      fmt::print("Paper Table 6, Panels A and B (explicit Euler, h = 1 ms, T = 60 s)\n");
      fmt::print("{:<30} {:>10} {:>10} {:>9} {:>9} {:>8} {:>8}\n", "run", "ISE paper", "ISE ours",
                 "ITAE pap", "ITAE our", "ISC pap", "ISC our");
      for (const PanelRow& row : PanelRows()) {
        LoopConfig c;
        c.scheme = row.scheme;
        c.gains = {row.kp, row.kv};
        c.L = row.L > 0 ? row.L : c.L;
        c.xh2_0 = row.xh2_0;
        c.prior = row.prior;
        SimulationOptions o;
        o.dt = 1e-3;
        const SimulationResult r = Simulate(c, o);
        fmt::print("{:<30} {:>10.5f} {:>10.5f} {:>9.4f} {:>9.4f} {:>8.0f} {:>8.0f}  {}\n",
                   row.label, row.published.ise, r.metrics.ise, row.published.itae, r.metrics.itae,
                   row.published.isc, r.metrics.isc, StatusName(r.status));
      }
      return 0;
    };
  });
}

}  // namespace obsverify::cli
