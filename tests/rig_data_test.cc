// The example logs under data/rig/ are exactly what their documented rig-synth commands write
// (data/rig/README.md), and they read, identify and replay.
#include <gtest/gtest.h>

#include "replay/identification.h"
#include "replay/replay.h"
#include "replay/rig_log.h"
#include "tests/rig_test_util.h"

namespace obsverify {
namespace {

using testing_rig::CliRun;
using testing_rig::RunCli;
using testing_rig::Slurp;
using testing_rig::TempPath;

const std::string kDir = std::string(OBSVERIFY_SOURCE_DIR) + "/data/rig/";

TEST(RigDataTest, ShippedLogsAreWhatTheirCommandsWrite) {
  const struct {
    const char* file;
    const char* args;
  } logs[] = {
      {"identification_paper_rig.csv",
       "--experiment identification --levels 4 --hold 2 --phase-b-duration 3 --seed 1"},
      {"tracking_sta_sign.csv", "--experiment tracking --scheme sta-sign --seed 1"},
  };
  for (const auto& l : logs) {
    const std::string out = TempPath(l.file);
    const CliRun r = RunCli(std::string("rig-synth ") + l.args + " --out " + out, l.file);
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string shipped = Slurp(kDir + l.file);
    ASSERT_FALSE(shipped.empty()) << l.file;
    EXPECT_LT(shipped.size(), 400'000u) << l.file << " is larger than an example should be";
    EXPECT_TRUE(Slurp(out) == shipped) << l.file << " differs from what `rig-synth " << l.args
                                       << "` writes now: regenerate it (data/rig/README.md)";
  }
}

TEST(RigDataTest, ExamplesIdentifyAndReplay) {
  const IdentificationResult id = Identify(ReadRigLog(kDir + "identification_paper_rig.csv"));
  EXPECT_NEAR(id.J, 0.0287, 0.05 * 0.0287);
  EXPECT_NEAR(id.b, 0.1102, 0.05 * 0.1102);
  EXPECT_NEAR(id.c, 0.1584, 0.05 * 0.1584);
  const ReplayResult r = Replay(ReadRigLog(kDir + "tracking_sta_sign.csv"), {});
  ASSERT_TRUE(r.log_metrics.has_value());
  for (const ReplayRun& run : r.runs) {
    const bool smooth = run.solver != "euler" && run.solver != "rk4" && run.solver != "none";
    // The sign STA under a smooth solver stalls on its sliding set (rig_replay_test.cc).
    const bool expect_ok = !(run.observer == "sta-sign" && smooth);
    EXPECT_EQ(run.status == SimulationStatus::kOk, expect_ok)
        << run.observer << " " << run.solver << ": " << run.message;
  }
}

}  // namespace
}  // namespace obsverify
