// The rig-log synthesiser and the plant it integrates: determinism per seed (library and CLI),
// each non-ideality doing what it says, and the ideal plant being the tanh model exactly.
#include "replay/rig_synth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "models/held_input_plant.h"
#include "models/rig_plant.h"
#include "replay/rig_metrics.h"
#include "tests/rig_test_util.h"

namespace obsverify {
namespace {

using testing_rig::CliRun;
using testing_rig::RunCli;
using testing_rig::Slurp;
using testing_rig::TempPath;

RigSynthOptions ShortIdentification() {
  RigSynthOptions o;
  o.experiment = RigExperiment::kIdentification;
  o.levels = 2;
  o.hold = 0.6;
  o.phase_b_duration = 0.5;
  return o;
}

RigSynthOptions ShortTracking(Scheme scheme) {
  RigSynthOptions o;
  o.scheme = scheme;
  o.T = 1.5;
  return o;
}

TEST(RigSynthTest, SameSeedSameBytesDifferentSeedDifferentBytes) {
  for (RigSynthOptions o :
       {ShortTracking(Scheme::kStaSign), ShortTracking(Scheme::kIi), ShortIdentification()}) {
    ASSERT_TRUE(o.IsValid(nullptr));
    o.seed = 11;
    const std::string a = FormatRigLog(SynthesiseRigLog(o));
    const std::string b = FormatRigLog(SynthesiseRigLog(o));
    EXPECT_EQ(a, b);
    o.seed = 12;
    const std::string c = FormatRigLog(SynthesiseRigLog(o));
    EXPECT_NE(a, c);
  }
}

TEST(RigSynthTest, CommandLineIsDeterministicPerSeed) {
  const std::string p1 = TempPath("a.csv"), p2 = TempPath("b.csv"), p3 = TempPath("c.csv");
  const std::string common = "rig-synth --experiment tracking --scheme sta-bl --T 1 --out ";
  ASSERT_EQ(RunCli(common + p1 + " --seed 5", "a").status, 0);
  ASSERT_EQ(RunCli(common + p2 + " --seed 5", "b").status, 0);
  const CliRun r = RunCli(common + p3 + " --seed 6 --json", "c");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"ise\""), std::string::npos) << r.out;
  EXPECT_FALSE(Slurp(p1).empty());
  EXPECT_EQ(Slurp(p1), Slurp(p2));
  EXPECT_NE(Slurp(p1), Slurp(p3));
}

TEST(RigSynthTest, BadOptionsExitTwo) {
  const std::string out = TempPath("never.csv");
  for (const std::string args :
       {"--experiment wobble", "--experiment tracking --J 0", "--experiment tracking --T -1",
        "--experiment tracking --scheme pid", "--experiment identification --c 0.7",
        "--experiment tracking --counts-per-rev 0", "--experiment tracking --substeps 1"}) {
    const CliRun r = RunCli("rig-synth " + args + " --out " + out);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_TRUE(r.out.empty()) << args;
    EXPECT_EQ(testing_rig::Lines(r.err), 1) << args << ": " << r.err;
  }
  EXPECT_TRUE(Slurp(out).empty()) << "a refused run wrote a file";
}

// --lead-in and --tail pad an identification log with samples at duty 0 before the staircase
// and after the sinusoids; the log says so, and its phase_b_start moves with the staircase.
TEST(RigSynthTest, LeadInAndTailPadTheIdentificationLog) {
  const std::string plain = TempPath("plain.csv"), padded = TempPath("padded.csv");
  const std::string common = "rig-synth --experiment identification --ideal --out ";
  ASSERT_EQ(RunCli(common + plain, "plain").status, 0);
  const CliRun r = RunCli(common + padded + " --lead-in 2 --tail 3", "padded");
  ASSERT_EQ(r.status, 0) << r.err;
  const RigLog a = ReadRigLog(plain), b = ReadRigLog(padded);
  ASSERT_EQ(b.size(), a.size() + 5);
  EXPECT_EQ(b.duty[0], 0.0);
  EXPECT_EQ(b.duty[1], 0.0);
  EXPECT_EQ(b.duty[2], a.duty[0]);
  EXPECT_NE(a.duty[0], 0.0);
  for (std::size_t k = b.size() - 4; k < b.size(); ++k) EXPECT_EQ(b.duty[k], 0.0) << k;
  ASSERT_NE(b.meta.Find("lead_in_samples"), nullptr);
  EXPECT_EQ(*b.meta.Find("lead_in_samples"), "2");
  EXPECT_EQ(*b.meta.Find("tail_samples"), "3");
  EXPECT_EQ(a.meta.Find("lead_in_samples"), nullptr);
  EXPECT_NEAR(*b.meta.phase_b_start, *a.meta.phase_b_start + 2 * a.meta.sample_period, 1e-12);
  for (const std::string bad : {"--lead-in -1", "--tail -1", "--lead-in 1000001"}) {
    const CliRun e = RunCli(common + padded + " " + bad, "bad");
    EXPECT_EQ(e.status, 2) << bad;
    EXPECT_NE(e.err.find(bad.substr(0, bad.find(' '))), std::string::npos) << e.err;
  }
}

TEST(RigPlantTest, IdealPlantIsTheTanhModel) {
  const double J = 0.05, b = 0.2, c = 0.1, vt = 20;
  RigPlant plant(RigPlantParams::Ideal(J, b, c, vt));
  HeldInputPlant model(PlantParams{J, b, c, 0.0, vt, 1.0}, Reference(), {0.0, 0.0});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-3, 3);
  for (int i = 0; i < 100; ++i) {
    const double q = U(rng), w = U(rng), u = U(rng) / 3;
    plant.set_input(u);
    model.set_input(u);
    RigPlant::State dx;
    HeldInputPlant::State dm;
    plant({q, w, q, w}, dx, 0.0);
    model({q, w}, dm, 0.0);
    EXPECT_DOUBLE_EQ(dx[0], dm[0]);
    EXPECT_NEAR(dx[1], dm[1], 1e-12 * (1 + std::abs(dm[1])));
    EXPECT_EQ(dx[2], dx[0]);  // the rigid load follows
    EXPECT_EQ(dx[3], dx[1]);
  }
}

TEST(RigPlantTest, NonIdealitiesAreThere) {
  RigPlantParams p;  // the paper's: asymmetry 10.6%, Stribeck 1.4, 1 degree backlash
  const RigPlant plant(p);
  // Coulomb asymmetry at a speed where the Stribeck peak has vanished.
  const double fp = plant.Friction(2.0), fn = -plant.Friction(-2.0);
  EXPECT_NEAR((fp - fn) / (0.5 * (fp + fn)), p.coulomb_asymmetry, 1e-9);
  EXPECT_NEAR(0.5 * (fp + fn), p.c, 1e-9);
  // Stribeck: more friction just after breakaway than at speed.
  EXPECT_GT(plant.Friction(0.03), 1.2 * p.c);
  // Backlash: no torque inside the gap, restoring torque beyond it.
  const double delta = 0.5 * p.backlash;
  EXPECT_EQ(plant.GearTorque({0.9 * delta, 0.0, 0.0, 0.0}), 0.0);
  EXPECT_EQ(plant.GearTorque({-0.9 * delta, 0.0, 0.0, 0.0}), 0.0);
  EXPECT_GT(plant.GearTorque({1.1 * delta, 0.0, 0.0, 0.0}), 0.0);
  EXPECT_LT(plant.GearTorque({-1.1 * delta, 0.0, 0.0, 0.0}), 0.0);
}

TEST(RigSynthTest, LatencyDelaysTheInputBySamples) {
  // Ideal plant, no disturbance: with one sample of latency the plant rests one more sample,
  // then sees the same input sequence, so the counts are the latency-free ones shifted by one.
  RigSynthOptions o = ShortIdentification();
  o.plant = RigPlantParams::Ideal(0.0287, 0.1102, 0.1584, 20);
  o.disturbance_std = 0;
  o.latency_samples = 0;
  const RigLog a = SynthesiseRigLog(o);
  o.latency_samples = 1;
  const RigLog b = SynthesiseRigLog(o);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 1; k < a.size(); ++k) ASSERT_EQ(b.counts[k], a.counts[k - 1]) << k;
  EXPECT_NE(a.counts, b.counts);
  EXPECT_EQ(b.meta.latency, 0.002);
}

TEST(RigSynthTest, EncoderQuantisesToOneCount) {
  // The open-loop trajectory does not depend on the encoder: a coarse and an almost exact
  // encoder see the same motion to within one quantum (plus the fine encoder's own).
  RigSynthOptions o = ShortIdentification();
  o.counts_per_rev = 1e12;
  const std::vector<double> fine = SynthesiseRigLog(o).PositionRad();
  o.counts_per_rev = 8384;
  const RigLog coarse_log = SynthesiseRigLog(o);
  const std::vector<double> coarse = coarse_log.PositionRad();
  const double quantum = 2 * std::numbers::pi / 8384;
  double worst = 0;
  for (std::size_t k = 0; k < fine.size(); ++k)
    worst = std::max(worst, std::abs(coarse[k] - fine[k]));
  EXPECT_LE(worst, quantum * (1 + 1e-6));
  EXPECT_GT(worst, 0.5 * quantum);  // and it is quantised: not the fine position
}

TEST(RigSynthTest, DutyIsSaturatedAndTheLogSaysItIsSynthesised) {
  const RigLog log = SynthesiseRigLog(ShortTracking(Scheme::kStaSign));
  double peak = 0;
  for (double d : log.duty) peak = std::max(peak, std::abs(d));
  EXPECT_EQ(peak, 1.0);  // xd'(0) = 3 rad/s asks for more than full duty at the start
  ASSERT_NE(log.meta.Find("generator"), nullptr);
  EXPECT_NE(log.meta.Find("generator")->find("synthesised"), std::string::npos);
}

TEST(RigSynthTest, TrackingRunMetricsAreTheLogs) {
  RigSynthOptions o = ShortTracking(Scheme::kIi);
  o.seed = 3;
  const SynthesisedTrackingRun run = SynthesiseTrackingRun(o);
  const RigLog reread = ParseRigLog(FormatRigLog(run.log), "run");
  const auto m = LogTrackingMetrics(reread);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(run.metrics.ise, m->ise);
  EXPECT_EQ(run.metrics.itae, m->itae);
  EXPECT_EQ(run.metrics.isc, m->isc);
  EXPECT_GT(run.metrics.ise, 0);
  // The convenience form is the paper's protocol at the given scheme, gains and seed.
  RigSynthOptions paper;
  paper.scheme = Scheme::kIi;
  paper.gains = {4000, 25};
  paper.seed = 8;
  EXPECT_EQ(FormatRigLog(SynthesiseTrackingRun(Scheme::kIi, {4000, 25}, 8).log),
            FormatRigLog(SynthesiseRigLog(paper)));
}

}  // namespace
}  // namespace obsverify
