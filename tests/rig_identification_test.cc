// Two-phase identification (paper section "Identification") on synthesised logs whose
// parameters are NOT the paper's: noise-free, quantised, with every non-ideality, and with the
// measured (noisy) duty a real driver logs.
// The logs' own J, b, c metadata are removed first, so the fit can only use the data.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "models/rig_parameters.h"
#include "replay/identification.h"
#include "replay/level_segments.h"
#include "replay/rig_synth.h"
#include "tests/rig_test_util.h"

namespace obsverify {
namespace {

struct Truth {
  double J, b, c;
  const char* name = "";
};
// The test's name in ctest (otherwise gtest prints the object's bytes, pointers included).
void PrintTo(const Truth& t, std::ostream* os) { *os << t.name; }

RigLog WithoutParameters(RigLog log) {
  std::vector<RigLogMetaEntry> kept;
  for (const RigLogMetaEntry& e : log.meta.entries)
    if (e.key != "J" && e.key != "b" && e.key != "c") kept.push_back(e);
  log.meta = RigLogMetadata::FromEntries(kept, "stripped");
  return log;
}

RigSynthOptions Identification(const Truth& p, bool ideal, double counts_per_rev,
                               std::uint64_t seed) {
  RigSynthOptions o;
  o.experiment = RigExperiment::kIdentification;
  if (ideal) {
    o.plant = RigPlantParams::Ideal(p.J, p.b, p.c, o.vt);
    o.disturbance_std = 0;
  } else {
    o.plant.J = p.J;
    o.plant.b = p.b;
    o.plant.c = p.c;
  }
  o.counts_per_rev = counts_per_rev;
  o.seed = seed;
  return o;
}

double RelErr(double x, double truth) { return std::abs(x / truth - 1); }

void ExpectRecovered(const IdentificationResult& r, const Truth& p, double tol) {
  EXPECT_LT(RelErr(r.J, p.J), tol) << "J " << r.J << " vs " << p.J;
  EXPECT_LT(RelErr(r.b, p.b), tol) << "b " << r.b << " vs " << p.b;
  EXPECT_LT(RelErr(r.c, p.c), tol) << "c " << r.c << " vs " << p.c;
}

class IdentificationTest : public ::testing::TestWithParam<Truth> {};

// Noise-free: the ideal plant and an encoder of 1e12 counts per revolution. The method's own
// bias (the exponential tail left in the second half of each step, the smoothing of Phase B)
// is far below 1%.
TEST_P(IdentificationTest, NoiseFree) {
  const Truth p = GetParam();
  const RigLog log = WithoutParameters(SynthesiseRigLog(Identification(p, true, 1e12, 1)));
  const IdentificationResult r = Identify(log);
  ExpectRecovered(r, p, 0.01);
  ASSERT_TRUE(r.asymmetry.has_value());
  EXPECT_LT(std::abs(*r.asymmetry), 0.005);
  EXPECT_EQ(r.segments_used, static_cast<int>(r.segments.size()));
}

// Quantised: the paper's 8384-count encoder and one sample of latency, ideal plant.
TEST_P(IdentificationTest, Quantised) {
  const Truth p = GetParam();
  const RigLog log = WithoutParameters(SynthesiseRigLog(Identification(p, true, 8384, 2)));
  ASSERT_EQ(log.meta.latency_samples(), 1);
  ExpectRecovered(Identify(log), p, 0.05);
}

// Quantised and non-ideal: asymmetry, Stribeck, backlash, disturbance, latency. J, b, c are
// still recovered, and the Coulomb asymmetry between the directions is measured.
TEST_P(IdentificationTest, QuantisedWithEveryNonIdeality) {
  const Truth p = GetParam();
  const RigSynthOptions o = Identification(p, false, 8384, 3);
  const IdentificationResult r = Identify(WithoutParameters(SynthesiseRigLog(o)));
  ExpectRecovered(r, p, 0.05);
  ASSERT_TRUE(r.asymmetry.has_value());
  EXPECT_NEAR(*r.asymmetry, o.plant.coulomb_asymmetry, 0.01);
}

// A driver that logs the MEASURED duty: every level of the staircase is
// level + N(0, 0.002^2), with one sample of latency, the 10.6% Coulomb asymmetry, the Stribeck
// peak and the rest of the non-ideal plant. Phase A finds its levels by the change-point rule
// (docs/model.md §5.1) and J, b, c come within 10% (measured: J within
// 1.5%, b and c within 0.1%, for these two plants and the paper's rig).
RigSynthOptions MeasuredDuty(const Truth& p, std::uint64_t seed) {
  RigSynthOptions o = Identification(p, false, 8384, seed);
  o.duty_noise_std = 0.002;
  return o;
}

TEST_P(IdentificationTest, MeasuredDutyWithNoise) {
  const Truth p = GetParam();
  const RigSynthOptions o = MeasuredDuty(p, 6);
  ASSERT_EQ(o.latency_samples, 1);
  ASSERT_EQ(o.plant.coulomb_asymmetry, 0.106);
  ASSERT_GT(o.plant.stribeck_ratio, 1);
  const RigLog log = WithoutParameters(SynthesiseRigLog(o));
  const IdentificationResult r = Identify(log);
  ExpectRecovered(r, p, 0.10);
  // Every level of the staircase, in both directions, is one segment.
  EXPECT_EQ(r.segments.size(), static_cast<std::size_t>(2 * o.levels));
  EXPECT_NEAR(r.duty_noise_sigma, 0.002, 0.0002);
  ASSERT_TRUE(r.asymmetry.has_value());
  EXPECT_NEAR(*r.asymmetry, o.plant.coulomb_asymmetry, 0.02);
}

INSTANTIATE_TEST_SUITE_P(NotThePapers, IdentificationTest,
                         ::testing::Values(Truth{0.05, 0.2, 0.1, "J005_b02_c01"},
                                           Truth{0.012, 0.05, 0.22, "J0012_b005_c022"}),
                         [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(IdentificationTest, PhaseBFoundWithoutItsMetadata) {
  const Truth p{0.05, 0.2, 0.1};
  const RigLog log = SynthesiseRigLog(Identification(p, true, 8384, 4));
  std::vector<RigLogMetaEntry> kept;
  for (const RigLogMetaEntry& e : log.meta.entries)
    if (e.key != "phase_b_start") kept.push_back(e);
  RigLog bare = log;
  bare.meta = RigLogMetadata::FromEntries(kept, "bare");
  const IdentificationResult a = Identify(log), b = Identify(bare);
  EXPECT_EQ(a.phase_b_start, b.phase_b_start);
  EXPECT_EQ(a.J, b.J);
}

// The paper's rig itself under the measured-duty noise, over a few seeds.
RigLog WithoutPhaseBStart(RigLog log) {
  std::vector<RigLogMetaEntry> kept;
  for (const RigLogMetaEntry& e : log.meta.entries)
    if (e.key != "phase_b_start") kept.push_back(e);
  log.meta = RigLogMetadata::FromEntries(kept, "bare");
  return log;
}

// A log from a driver with one sample of latency starts with a sample at duty 0 before the
// staircase (its first command is not applied yet), and may end with a few more. Without the
// log's phase_b_start, Phase B is still found after the staircase, not at that first short
// segment, and J, b, c come out within the tolerance of the same log without the padding.
TEST_P(IdentificationTest, ShortLeadInAndTailWithoutPhaseBStart) {
  const Truth p = GetParam();
  for (const bool noisy : {false, true}) {
    RigSynthOptions o = noisy ? MeasuredDuty(p, 7) : Identification(p, true, 8384, 7);
    const double tol = noisy ? 0.10 : 0.05;
    const IdentificationResult plain = Identify(WithoutParameters(SynthesiseRigLog(o)));
    ExpectRecovered(plain, p, tol);
    for (const auto& [lead_in, tail] : {std::pair{1, 0}, {1, 3}, {3, 0}, {5, 5}, {0, 3}}) {
      o.lead_in = lead_in;
      o.tail = tail;
      const RigLog log = WithoutPhaseBStart(WithoutParameters(SynthesiseRigLog(o)));
      if (!noisy && lead_in > 0) {
        ASSERT_EQ(log.duty.front(), 0.0);
      }
      const IdentificationResult r = Identify(log);
      SCOPED_TRACE(::testing::Message()
                   << "noisy " << noisy << " lead-in " << lead_in << " tail " << tail);
      ExpectRecovered(r, p, tol);
      EXPECT_EQ(r.segments.size(), plain.segments.size());
      EXPECT_NEAR(r.phase_b_start, plain.phase_b_start + lead_in * o.sample_period,
                  0.5 * o.sample_period);
      // The ideal plant rests through the lead-in, so its log is the plain one shifted: the
      // fit moves by far less than 0.2%. (The noisy plant draws its disturbance per sample, so
      // padding changes the draws: there only the tolerance against the truth applies.)
      if (!noisy) {
        EXPECT_LT(RelErr(r.J, plain.J), 0.002) << r.J << " vs " << plain.J;
        EXPECT_LT(RelErr(r.b, plain.b), 0.002) << r.b << " vs " << plain.b;
        EXPECT_LT(RelErr(r.c, plain.c), 0.002) << r.c << " vs " << plain.c;
      }
    }
  }
}

TEST(LevelSegments, PhaseBStartPassesOverALeadInAtRest) {
  auto segs = [](std::initializer_list<std::pair<std::size_t, double>> list) {
    std::vector<LevelSegment> v;
    std::size_t at = 0;
    for (const auto& [n, mean] : list) {
      v.push_back({at, at + n, mean});
      at += n;
    }
    return v;
  };
  // Without a lead-in: the first short segment.
  EXPECT_EQ(FirstShortAfterLeadIn(segs({{300, 0.3}, {300, -0.3}, {1, 0.1}}), 250, 0), 2u);
  // A lead-in at duty 0, of one sample or a few, before the staircase.
  EXPECT_EQ(FirstShortAfterLeadIn(segs({{1, 0}, {300, 0.3}, {300, -0.3}, {1, 0.1}}), 250, 0), 3u);
  EXPECT_EQ(FirstShortAfterLeadIn(segs({{4, 0.004}, {300, 0.3}, {1, 0.1}}), 250, 0.01), 2u);
  // A short first segment that is not at rest is the changing input itself.
  EXPECT_EQ(FirstShortAfterLeadIn(segs({{92, 0.97}, {464, 0.2}, {248, 0.1}}), 250, 0.48), 0u);
  EXPECT_EQ(FirstShortAfterLeadIn(segs({{1, 0.001}, {300, 0.3}, {1, 0.1}}), 250, 0), 0u);
  // Short segments at rest that add up to a long stretch are not a lead-in.
  EXPECT_EQ(FirstShortAfterLeadIn(segs({{200, 0}, {200, 0}, {300, 0.3}, {1, 0.1}}), 250, 0), 0u);
  // No short segment at all.
  EXPECT_EQ(FirstShortAfterLeadIn(segs({{300, 0.3}, {300, -0.3}}), 250, 0), 2u);
  EXPECT_EQ(FirstShortAfterLeadIn({}, 250, 0), 0u);
}

TEST(IdentificationTest, MeasuredDutyOnThePapersRig) {
  const Truth p{kPaperRig.J, kPaperRig.b, kPaperRig.c};
  for (std::uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE(seed);
    ExpectRecovered(Identify(WithoutParameters(SynthesiseRigLog(MeasuredDuty(p, seed)))), p, 0.10);
  }
}

// The measured-duty noise is a measurement: the plant's motion (and so the encoder counts) is
// that of the noise-free log, the logged duty differs by the noise, and a seed gives the same
// log twice.
TEST(IdentificationTest, DutyNoiseChangesOnlyTheLoggedDuty) {
  RigSynthOptions clean = Identification({0.05, 0.2, 0.1}, false, 8384, 7);
  RigSynthOptions noisy = clean;
  noisy.duty_noise_std = 0.002;
  const RigLog a = SynthesiseRigLog(clean), b = SynthesiseRigLog(noisy);
  EXPECT_EQ(a.counts, b.counts);
  ASSERT_EQ(a.duty.size(), b.duty.size());
  double sum2 = 0;
  for (std::size_t k = 0; k < a.duty.size(); ++k)
    sum2 += (b.duty[k] - a.duty[k]) * (b.duty[k] - a.duty[k]);
  EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(a.duty.size())), 0.002, 0.0001);
  EXPECT_EQ(FormatRigLog(b), FormatRigLog(SynthesiseRigLog(noisy)));
  ASSERT_TRUE(b.meta.Find("duty_noise_std") != nullptr);
  EXPECT_TRUE(a.meta.Find("duty_noise_std") == nullptr);  // a noise-free log is as before
  // Without its phase_b_start the noisy log's Phase B is found where the metadata put it.
  std::vector<RigLogMetaEntry> kept;
  for (const RigLogMetaEntry& e : b.meta.entries)
    if (e.key != "phase_b_start") kept.push_back(e);
  RigLog bare = b;
  bare.meta = RigLogMetadata::FromEntries(kept, "bare");
  EXPECT_EQ(Identify(b).phase_b_start, Identify(bare).phase_b_start);
}

// Regression: a rule of exact equality found "0 steady constant-duty
// segments" once the logged duty carried measurement noise. The noise is added here by the test
// itself, to a log synthesised without it.
TEST(IdentificationTest, NoisyLoggedDutyStillHasItsLevels) {
  const Truth p{0.05, 0.2, 0.1};
  RigLog log = WithoutParameters(SynthesiseRigLog(Identification(p, false, 8384, 8)));
  const std::size_t levels = Identify(log).segments.size();
  std::mt19937_64 engine(8);
  std::normal_distribution<double> noise(0.0, 0.002);
  for (double& d : log.duty) d += noise(engine);
  IdentificationResult r;
  ASSERT_NO_THROW(r = Identify(log));
  EXPECT_EQ(r.segments.size(), levels);
  EXPECT_EQ(r.segments_used, static_cast<int>(levels));
  ExpectRecovered(r, p, 0.10);
}

// The change-point rule itself (replay/level_segments.h).
TEST(LevelSegments, ExactWithoutNoise) {
  const std::vector<double> u{1, 1, 1, 2, 2, 2, 2, 0.5};
  EXPECT_EQ(DifferenceNoiseSigma(u, 0, u.size()), 0.0);
  const std::vector<LevelSegment> s = LevelSegments(u, 0, u.size(), 0.0);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].end, 3u);
  EXPECT_EQ(s[0].mean, 1.0);
  EXPECT_EQ(s[1].begin, 3u);
  EXPECT_EQ(s[1].mean, 2.0);
  EXPECT_EQ(s[2].begin, 7u);  // the last sample alone
}

TEST(LevelSegments, NoisyLevelsAndALoneOutlier) {
  std::mt19937_64 engine(1);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::vector<double> u;
  for (int k = 0; k < 400; ++k) u.push_back((k < 200 ? 0.5 : 0.6) + noise(engine));
  u[100] = 0.53;  // 15 sigma: one sample, not a level
  const double sigma = DifferenceNoiseSigma(u, 0, u.size());
  EXPECT_NEAR(sigma, 0.002, 0.0003);
  const std::vector<LevelSegment> s = LevelSegments(u, 0, u.size(), kLevelThresholdSigmas * sigma);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].begin, 200u);  // the step, at its first sample
  EXPECT_NEAR(s[0].mean, 0.5, 0.001);
  EXPECT_NEAR(s[1].mean, 0.6, 0.001);
  // The exact rule (no tolerance) on the same samples cuts them into scraps.
  EXPECT_GT(LevelSegments(u, 0, u.size(), 0.0).size(), 100u);
}

TEST(IdentificationTest, TrackingLogIsRefused) {
  RigSynthOptions o;
  o.T = 2;
  EXPECT_THROW(Identify(SynthesiseRigLog(o)), IdentificationError);
}

TEST(IdentificationTest, CommandLineJson) {
  RigSynthOptions o = Identification({0.05, 0.2, 0.1}, false, 8384, 5);
  const std::string path = testing_rig::TempPath("id.csv");
  WriteRigLog(SynthesiseRigLog(o), path);
  const testing_rig::CliRun r = testing_rig::RunCli("identify " + path + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"J", "b", "c", "asymmetry", "phase_a_rms_residual",
                          "phase_b_rms_residual", "free_fit", "segments"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["J"].get<double>(), 0.05, 0.05 * 0.05);

  const testing_rig::CliRun table = testing_rig::RunCli("identify " + path, "table");
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_NE(table.out.find("asymmetry"), std::string::npos);

  // The measured-duty option from the command line, and the noise identify finds in it.
  const std::string noisy = testing_rig::TempPath("noisy.csv");
  const testing_rig::CliRun synth = testing_rig::RunCli(
      "rig-synth --experiment identification --J 0.05 --b 0.2 --c 0.1 --duty-noise 0.002 --out " +
          noisy,
      "synth");
  ASSERT_EQ(synth.status, 0) << synth.err;
  const testing_rig::CliRun id = testing_rig::RunCli("identify " + noisy + " --json", "noisy");
  ASSERT_EQ(id.status, 0) << id.err;
  const auto jn = nlohmann::json::parse(id.out);
  EXPECT_NEAR(jn["duty_noise_sigma"].get<double>(), 0.002, 0.0002);
  EXPECT_DOUBLE_EQ(jn["level_tolerance"].get<double>(),
                   kLevelThresholdSigmas * jn["duty_noise_sigma"].get<double>());
  EXPECT_NEAR(jn["J"].get<double>(), 0.05, 0.05 * 0.1);
  EXPECT_DOUBLE_EQ(j["duty_noise_sigma"].get<double>(), 0.0);
  for (const char* bad : {"-0.1", "2", "nan"}) {
    const testing_rig::CliRun e =
        testing_rig::RunCli("rig-synth --experiment identification --duty-noise " +
                                std::string(bad) + " --out " + noisy,
                            "bad_noise");
    EXPECT_EQ(e.status, 2) << bad;
    EXPECT_EQ(testing_rig::Lines(e.err), 1) << e.err;
  }

  RigSynthOptions t;
  t.T = 1;
  const std::string tracking = testing_rig::TempPath("tracking.csv");
  WriteRigLog(SynthesiseRigLog(t), tracking);
  const testing_rig::CliRun bad = testing_rig::RunCli("identify " + tracking, "bad");
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(bad.out.empty());
  EXPECT_EQ(testing_rig::Lines(bad.err), 1) << bad.err;
}

}  // namespace
}  // namespace obsverify
