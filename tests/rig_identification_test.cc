// Two-phase identification (paper section "Identification") on synthesised logs whose
// parameters are NOT the paper's: noise-free, quantised, and with every non-ideality.
// The logs' own J, b, c metadata are removed first, so the fit can only use the data.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "replay/identification.h"
#include "replay/rig_synth.h"
#include "tests/rig_test_util.h"

namespace obsverify {
namespace {

struct Truth {
  double J, b, c;
  const char* name = "";
};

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
