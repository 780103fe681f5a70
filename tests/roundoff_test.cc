// The round-off classification and the verdicts built on it (studies/roundoff.h,
// verify/verdict.h), on hand-made ensembles whose modes are known by construction; the cost of
// planning an ensemble's batches, and the bound on an ensemble's size.
#include "studies/roundoff.h"

#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cli/roundoff_command.h"
#include "solvers/loop/simulate.h"
#include "studies/convergence.h"
#include "studies/member_batches.h"
#include "studies/parallel_for.h"
#include "studies/work_limits.h"
#include "tests/cli_run.h"
#include "verify/verdict.h"
#include "verify/verifier.h"

namespace obsverify {
namespace {

PublishedValue P(const char* text) { return *ParsePublished(text, nullptr); }

TEST(AnalyseFigure, TightEnsembleAroundTheExactRunIsRobust) {
  const std::vector<double> v{1.0, 1.0 + 1e-9, 1.0 - 1e-9, 1.0 + 2e-9};
  const FigureAnalysis a = AnalyseFigure(1.0, v);
  EXPECT_EQ(a.cls, RoundoffClass::kRobust);
  ASSERT_EQ(a.modes.size(), 1u);
  EXPECT_EQ(a.modes[0].count, 4);
  EXPECT_EQ(a.exact_mode, 0);
}

TEST(AnalyseFigure, ExactRunAwayFromATightEnsembleIsSingular) {
  // The b.l. Panel A shape: exact 2139 on the invariant, members near 2081.
  const std::vector<double> v{2080.0, 2081.0, 2081.8, 2080.5};
  const FigureAnalysis a = AnalyseFigure(2139.0, v);
  EXPECT_EQ(a.cls, RoundoffClass::kSingular);
  EXPECT_EQ(a.exact_mode, -1);
  ASSERT_TRUE(a.Generic());
  EXPECT_DOUBLE_EQ(*a.Generic(), 0.5 * (2080.5 + 2081.0));
}

TEST(AnalyseFigure, TwoClustersAreTwoModesWithTheirFractions) {
  // 3 of 4 near 9535, one at 3650: a gap far above 1% of the median.
  const std::vector<double> v{9530.0, 3650.5, 9541.0, 9535.0};
  const FigureAnalysis a = AnalyseFigure(2139.0, v);
  EXPECT_EQ(a.cls, RoundoffClass::kMultimodal);
  ASSERT_EQ(a.modes.size(), 2u);
  EXPECT_EQ(a.modes[0].count, 1);
  EXPECT_DOUBLE_EQ(a.modes[0].fraction, 0.25);
  EXPECT_EQ(a.modes[1].count, 3);
  EXPECT_EQ(a.majority_mode, 1);
  EXPECT_EQ(a.exact_mode, -1);
}

TEST(AnalyseFigure, WideUnimodalSpreadIsChaoticAndFailedMembersAreCounted) {
  // 5964..6009 in steps of 5: every gap (5) is below 1% of 6000, the range (45) above 0.1%.
  std::vector<double> v;
  for (double x = 5964; x <= 6009; x += 5) v.push_back(x);
  v.push_back(std::numeric_limits<double>::quiet_NaN());
  const FigureAnalysis a = AnalyseFigure(5990.0, v);
  EXPECT_EQ(a.cls, RoundoffClass::kChaotic);
  EXPECT_EQ(a.failed, 1);
  EXPECT_EQ(a.modes.size(), 1u);
}

TEST(JudgeWithEnsemble, SingularExactRunWithMatchingGenericValueIsReproducedGeneric) {
  const FigureAnalysis a = AnalyseFigure(2139.0, std::vector<double>{2080.0, 2081.0, 2081.8});
  const Judgement j = JudgeWithEnsemble(P("2082"), {}, 2139.0, a);
  EXPECT_EQ(j.verdict, Verdict::kReproducedGeneric);
  EXPECT_DOUBLE_EQ(*j.measured, 2081.0);
  EXPECT_DOUBLE_EQ(*j.exact, 2139.0);
}

TEST(JudgeWithEnsemble, PublishedValueInAMinorityModeIsARealisation) {
  const FigureAnalysis a =
      AnalyseFigure(2139.0, std::vector<double>{9530.0, 3650.5, 9541.0, 9535.0});
  const Judgement j = JudgeWithEnsemble(P("3651"), {}, 2139.0, a);
  EXPECT_EQ(j.verdict, Verdict::kRealisation);
  EXPECT_DOUBLE_EQ(j.mode_fraction, 0.25);
  // Neither the exact run nor any mode holds 5000.
  EXPECT_EQ(JudgeWithEnsemble(P("5000"), {}, 2139.0, a).verdict, Verdict::kDiffers);
}

// A note states the matching mode as a count of members; a mode of one run is "one member",
// never a percentage.
std::string JoinedNotes(const Judgement& j, const PublishedValue& p) {
  std::string s;
  for (const std::string& n : RoundoffNotes(j, p)) s += n + " | ";
  return s;
}

TEST(JudgeWithEnsemble, NotesCountTheMembersOfTheMatchingMode) {
  const FigureAnalysis a =
      AnalyseFigure(2139.0, std::vector<double>{9530.0, 3650.5, 9541.0, 9535.0});
  const Judgement one = JudgeWithEnsemble(P("3651"), {}, 2139.0, a);
  ASSERT_EQ(one.verdict, Verdict::kRealisation);
  EXPECT_EQ(one.mode_members, 1);
  const std::string n1 = JoinedNotes(one, P("3651"));
  EXPECT_NE(n1.find("it lies in a mode of one member of the round-off ensemble (multimodal)"),
            std::string::npos)
      << n1;
  EXPECT_NE(n1.find("3650.5 (one member); 9530..9541 (3 of 4 members)"), std::string::npos) << n1;
  EXPECT_EQ(n1.find('%'), std::string::npos) << n1;

  const Judgement three = JudgeWithEnsemble(P("9535"), {}, 2139.0, a);
  ASSERT_EQ(three.verdict, Verdict::kReproducedGeneric);
  EXPECT_EQ(three.mode_members, 3);
  EXPECT_EQ(three.generic_members, 4);
  const std::string n3 = JoinedNotes(three, P("9535"));
  EXPECT_NE(n3.find("the generic value 9535 (3 of 4 members of the round-off ensemble) matches"),
            std::string::npos)
      << n3;

  const FigureAnalysis single = AnalyseFigure(2139.0, std::vector<double>{2081.0});
  const Judgement g = JudgeWithEnsemble(P("2081"), {}, 2139.0, single);
  ASSERT_EQ(g.verdict, Verdict::kReproducedGeneric);
  const std::string ng = JoinedNotes(g, P("2081"));
  EXPECT_NE(ng.find("(one member of the round-off ensemble) matches"), std::string::npos) << ng;
  EXPECT_EQ(ng.find('%'), std::string::npos) << ng;
}

TEST(JudgeWithEnsemble, ExactMatchStaysReproducedWhateverTheEnsemble) {
  const FigureAnalysis a = AnalyseFigure(2139.0, std::vector<double>{2080.0, 2081.0});
  EXPECT_EQ(JudgeWithEnsemble(P("2140"), {}, 2139.0, a).verdict, Verdict::kReproduced);
}

TEST(AgreeingDigits, CountsTheSignificantDigitsOfThePrintedNumber) {
  // -1.4565 against a printed -1.455: within 1%, but the last digit is off.
  const auto d = AgreeingDigits(P("-1.455"), -1.4565);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->printed, 4);
  EXPECT_EQ(d->agreeing, 3);
  EXPECT_EQ(AgreeingDigits(P("2082"), 2081.5)->agreeing, 4);
  EXPECT_EQ(AgreeingDigits(P("0.02988"), 0.029878)->agreeing, 4);
  EXPECT_EQ(AgreeingDigits(P("0.02988"), 0.0391)->agreeing, 0);
}

// A short sign-STA run: cheap members, all of them in lanes but the fused ones.
std::pair<LoopConfig, SimulationOptions> ShortRun() {
  LoopConfig c;
  c.scheme = Scheme::kStaSign;
  c.L = 20;
  SimulationOptions o;
  o.dt = 1e-3;
  o.T = 0.02;
  return {c, o};
}

RoundoffOptions ManyKicks(int n) {
  RoundoffOptions ro;
  ro.magnitudes.clear();
  for (int k = 0; k < n; ++k) ro.magnitudes.push_back(1e-15 * (k + 1));
  return ro;
}

// Planning and running an ensemble builds each member's run once for the batching and once to
// run it: linear in the members, whatever the number of batches.
TEST(MemberBatches, EachMemberJobIsBuiltOnceToBatchAndOnceToRun) {
  const auto [c, o] = ShortRun();
  const std::vector<RoundoffMember> members = RoundoffMembers(c, o, ManyKicks(40));
  ASSERT_GT(members.size(), 400u);
  const long before = MemberJobsBuilt();
  const std::vector<MemberBatch> batches = BatchMembers(c, o, members);
  EXPECT_EQ(MemberJobsBuilt() - before, static_cast<long>(members.size()));
  ASSERT_GT(batches.size(), 40u);
  std::vector<SimulationResult> results(members.size());
  for (const MemberBatch& b : batches) {
    const std::vector<SimulationResult> r = RunMemberBatch(c, o, members, b);
    ASSERT_EQ(r.size(), b.members.size());
    for (std::size_t i = 0; i < r.size(); ++i) results[b.members[i]] = r[i];
  }
  EXPECT_EQ(MemberJobsBuilt() - before, 2 * static_cast<long>(members.size()));
  // Still the members run one by one, bit for bit.
  for (std::size_t m : {std::size_t{0}, members.size() / 2, members.size() - 1}) {
    const SimulationResult one = Simulate(members[m].Apply(c), members[m].Apply(o));
    ASSERT_EQ(results[m].status, one.status) << members[m].Label();
    EXPECT_EQ(std::bit_cast<std::uint64_t>(results[m].metrics.ise),
              std::bit_cast<std::uint64_t>(one.metrics.ise))
        << members[m].Label();
  }
}

// The count that bounds an ensemble before it is built is the size of the list it would build.
TEST(RoundoffMembers, CountIsTheSizeOfTheList) {
  auto [c, o] = ShortRun();
  RoundoffOptions ro;
  const auto size = [&] { return static_cast<double>(RoundoffMembers(c, o, ro).size()); };
  EXPECT_EQ(RoundoffMemberCount(c, o, ro), size());
  ro = ManyKicks(7);
  EXPECT_EQ(RoundoffMemberCount(c, o, ro), size());
  ro.targets.clear();
  EXPECT_EQ(RoundoffMemberCount(c, o, ro), size());
  ro = RoundoffOptions{};
  ro.realisations.push_back(Arithmetic::kVector);
  c.scheme = Scheme::kIi;  // no vector realisation off the STA schemes
  EXPECT_EQ(RoundoffMemberCount(c, o, ro), size());
  o.solver = "cvode-bdf";  // only the plain realisation
  EXPECT_EQ(RoundoffMemberCount(c, o, ro), size());
}

TEST(WorkLimits, NameTheLimitAndTheOptionThatRaisesIt) {
  WorkCount w;
  SimulationOptions o;
  o.dt = 1e-3;
  o.T = 60;
  w.Add(100, o);
  EXPECT_EQ(w.steps, 6e6);
  std::string error;
  EXPECT_TRUE(WithinLimits(w, {}, &error));
  EXPECT_FALSE(WithinLimits(w, {99, kDefaultMaxTotalSteps}, &error));
  EXPECT_EQ(error, "100 simulations, more than the limit of 99 (--max-runs raises it)");
  EXPECT_FALSE(WithinLimits(w, {100, 5'999'999}, &error));
  EXPECT_EQ(error,
            "6e+06 steps in all (T / dt summed over the simulations), more than the limit of "
            "5999999 (--max-total-steps raises it)");
  EXPECT_FALSE((WorkLimits{0, 1}.IsValid(&error)));
  EXPECT_EQ(error, "--max-runs = 0: must be >= 1");
}

// 2000 kick sizes of three values in each realisation: some 24,000 members, past a limit of
// 1000, refused in one line before anything runs; and the steps they would take, past theirs.
TEST(RoundoffCli, AnEnsembleBeyondTheLimitIsOneErrorLine) {
  std::string magnitudes;
  for (int k = 0; k < 2000; ++k) {
    if (k > 0) magnitudes += ",";
    magnitudes += std::to_string(k + 1) + "e-15";
  }
  const std::vector<std::string> run = {"roundoff", "--scheme",     "sta-sign", "--kp",  "1600",
                                        "--kv",     "1100",         "--L",      "20",    "--dt",
                                        "1e-3",     "--magnitudes", magnitudes, "--json"};
  std::vector<std::string> args = run;
  args.insert(args.end(), {"--max-runs", "1000"});
  const auto r = test_support::RunCli(args);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(test_support::Lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("obsverify: error: the ensemble needs ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(" simulations, more than the limit of 1000 (--max-runs raises it)"),
            std::string::npos)
      << r.err;
  args = run;
  args.insert(args.end(), {"--T", "600", "--max-total-steps", "100000000"});
  const auto steps = test_support::RunCli(args);
  EXPECT_EQ(steps.status, 2);
  EXPECT_NE(steps.err.find("steps in all (T / dt summed over the simulations), more than the "
                           "limit of 100000000 (--max-total-steps raises it)"),
            std::string::npos)
      << steps.err;
  const auto zero =
      test_support::RunCli({"roundoff", "--scheme", "sta-sign", "--kp", "1600", "--kv", "1100",
                            "--L", "20", "--dt", "1e-3", "--max-runs", "0"});
  EXPECT_EQ(zero.status, 2);
  EXPECT_NE(zero.err.find("--max-runs = 0: must be >= 1"), std::string::npos) << zero.err;
}

// A caller's stop flag (the Python module's Ctrl-C): unset, it changes no result; set, no job
// starts and the call throws Cancelled.
TEST(RoundoffEnsemble, StopFlagCancelsBetweenBatchesAndOtherwiseChangesNothing) {
  cli::RoundoffArgs args;
  args.parameters.by_flag = {{"scheme", "sta-sign"}, {"kp", "1600"}, {"kv", "1100"}, {"L", "20"},
                             {"dt", "1e-3"},         {"T", "2"}};
  args.threads = 2;
  const nlohmann::json plain = cli::RoundoffJson(cli::ComputeRoundoff(args));
  std::atomic<bool> stop{false};
  args.stop = &stop;
  EXPECT_EQ(cli::RoundoffJson(cli::ComputeRoundoff(args)).dump(), plain.dump());
  stop = true;
  EXPECT_THROW(cli::ComputeRoundoff(args), Cancelled);
}

TEST(ConvergenceLadder, StopFlagCancelsBetweenRuns) {
  LoopConfig config;
  config.scheme = Scheme::kIi;
  config.gains.kp = 1600;
  config.gains.kv = 1100;
  SimulationOptions base;
  base.T = 0.2;
  ConvergenceOptions co;
  co.dts = {2e-4, 1e-4, 5e-5};
  co.reference_solver = "";
  std::atomic<bool> stop{true};
  co.stop = &stop;
  EXPECT_THROW(RunConvergence(config, base, co), Cancelled);
  stop = false;
  EXPECT_EQ(RunConvergence(config, base, co).rows.size(), 3u);
}

}  // namespace
}  // namespace obsverify
