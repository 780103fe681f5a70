// obsverify verify: every claim of the paper (data/claims.toml) with its verdict.
// Exit 0 whenever it ran; with --strict, 1 if a claim expected to reproduce does not.
#include <fmt/format.h>

#include <memory>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/data_dir.h"
#include "reports/claims_json.h"
#include "studies/spec/toml_reader.h"

namespace obsverify::cli {

using reports::ClaimsJson;

void RegisterVerify(CLI::App& app, Action* action) {
  struct Args {
    std::string data = DefaultDataDir();
    std::string claims;
    int threads = 0;
    bool json = false, strict = false, no_progress = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("verify", "Every claim of the paper with its verdict");
  sub->add_option("--data", args->data,
                  "Folder with claims.toml and studies/ [the source's data/]");
  sub->add_option("--claims", args->claims,
                  "Verify this claims file alone (its own 'studies', else those of --data) "
                  "[--data's claims.toml]");
  sub->add_option("--threads", args->threads, "Worker threads [hardware concurrency]");
  sub->add_flag("--json", args->json, "Print one JSON object instead of a table");
  sub->add_flag("--strict", args->strict, "Exit 1 if a claim expected to reproduce does not");
  sub->add_flag("--no-progress", args->no_progress, "No progress line on stderr");
  sub->callback([args, action] {
    *action = [args]() {
      if (args->threads < 0) throw UsageError("--threads must be >= 0");
      std::unique_ptr<Verification> v;
      try {
        v = Verification::Run(args->data, {args->threads, !args->no_progress && StderrIsTerminal()},
                              args->claims);
      } catch (const DataFileError& e) {
        throw UsageError(e.what());
      }
      const VerificationSummary s = v->Summary();
      if (args->json) {
        PrintJson(ClaimsJson(*v));
      } else {
        for (const ClaimResult& r : v->results()) {
          const Claim& c = *r.claim;
          const Judgement& j = r.judgement;
          fmt::print("{:<14} {:<34} {:<13} paper {:<9} ours {:<11} {}{}\n", VerdictName(j.verdict),
                     c.id, c.where, c.published.text,
                     j.measured ? fmt::format("{:.5g}", *j.measured) : "-",
                     j.ratio ? fmt::format("x{:.3g}", *j.ratio) : "",
                     r.unexpected() ? "  [not as expected]" : "");
        }
        fmt::print(
            "\n{} claims: {} reproduced, {} reproduced-generic, {} realisation, {} differ, {} not "
            "checkable; {} not as expected\n",
            s.total, s.reproduced, s.reproduced_generic, s.realisation, s.differs, s.not_checkable,
            s.unexpected);
      }
      return args->strict && s.unexpected > 0 ? 1 : 0;
    };
  });
}

}  // namespace obsverify::cli
