// The rig-log format (docs/rig_log_format.md): exact round trip, every malformed case refused
// with its line number (in the library and through the CLI: exit 2, one line, no stdout), and
// the well-formed variations a real rig may write accepted.
#include "replay/rig_log.h"

#include <gtest/gtest.h>

#include <string>

#include "replay/rig_synth.h"
#include "tests/rig_test_util.h"

namespace obsverify {
namespace {

using testing_rig::CliRun;
using testing_rig::Lines;
using testing_rig::RunCli;
using testing_rig::TempPath;
using testing_rig::WriteFile;

const std::string kMeta = "# sample_period: 0.002\n# counts_per_rev: 8384\n";

std::string Good() {
  return kMeta +
         "t,counts,duty,ref\n"
         "0,0,0.5,0\n"
         "0.002,3,0.25,0.01\n"
         "0.004,7,-0.125,0.02\n";
}

TEST(RigLogTest, ParsesColumnsAndMetadata) {
  const RigLog log = ParseRigLog(Good(), "good.csv");
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log.meta.sample_period, 0.002);
  EXPECT_EQ(log.meta.counts_per_rev, 8384);
  EXPECT_EQ(log.counts[2], 7);
  EXPECT_EQ(log.duty[2], -0.125);
  ASSERT_TRUE(log.has_ref());
  EXPECT_EQ(log.ref[1], 0.01);
  EXPECT_DOUBLE_EQ(log.PositionRad()[2], 7 * 2 * 3.14159265358979323846 / 8384);
}

TEST(RigLogTest, SynthesisedLogRoundTripsBitForBit) {
  RigSynthOptions o;
  o.T = 1;
  const RigLog a = SynthesiseRigLog(o);
  const std::string text = FormatRigLog(a);
  const RigLog b = ParseRigLog(text, "synth");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a.t[k], b.t[k]) << k;
    ASSERT_EQ(a.counts[k], b.counts[k]) << k;
    ASSERT_EQ(a.duty[k], b.duty[k]) << k;
    ASSERT_EQ(a.ref[k], b.ref[k]) << k;
  }
  EXPECT_EQ(FormatRigLog(b), text);
  ASSERT_TRUE(b.meta.scheme.has_value());
  EXPECT_EQ(*b.meta.scheme, Scheme::kStaSign);
  EXPECT_EQ(b.meta.latency_samples(), 1);
}

TEST(RigLogTest, AcceptsWhatRealRigsWrite) {
  // CRLF, free comments, columns in another order, an extra column, spaces, a leading '+',
  // time printed with 6 decimals, one trailing blank line.
  const std::string text =
      "# a free comment without a key\r\n"
      "# sample_period: 0.002\r\n"
      "#counts_per_rev:8384\r\n"
      "# operator: bench 3\r\n"
      "duty, t ,counts,current\r\n"
      "+0.5, 0.000000, 0, 0.1\r\n"
      "0.25, 0.002000, +3, 0.2\r\n"
      "-0.125, 0.004000, -7, 0.3\r\n"
      "\r\n";
  const RigLog log = ParseRigLog(text, "crlf.csv");
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log.duty[0], 0.5);
  EXPECT_EQ(log.counts[2], -7);
  EXPECT_FALSE(log.has_ref());
  ASSERT_EQ(log.extra.size(), 1u);
  EXPECT_EQ(log.extra[0].name, "current");
  EXPECT_EQ(log.extra[0].values[2], 0.3);
  ASSERT_NE(log.meta.Find("operator"), nullptr);
  EXPECT_EQ(*log.meta.Find("operator"), "bench 3");
}

struct Malformed {
  const char* name;
  std::string text;
  long line;             // expected line number in the message
  const char* contains;  // expected fragment of the message
};
// The test's name in ctest (otherwise gtest prints the object's bytes, pointers included).
void PrintTo(const Malformed& m, std::ostream* os) { *os << m.name; }

std::vector<Malformed> MalformedCases() {
  const std::string header = "t,counts,duty\n";
  const std::string row0 = "0,0,0.5\n";
  // With two metadata lines and the header, the first data row is line 4.
  return {
      {"empty", "", 1, "empty file"},
      {"blank_lines_only", "\n  \n\n", 1, "empty file"},
      {"metadata_only", kMeta, 2, "no header row"},
      {"missing_duty", kMeta + "t,counts\n0,0\n0.002,1\n", 3, "no column 'duty'"},
      {"missing_counts", kMeta + "t,duty\n0,0\n0.002,1\n", 3, "no column 'counts'"},
      {"missing_t", kMeta + "counts,duty\n0,0\n1,1\n", 3, "no column 't'"},
      {"duplicate_column", kMeta + "t,counts,duty,duty\n0,0,0,0\n", 3, "twice"},
      {"non_numeric_duty", kMeta + header + row0 + "0.002,1,abc\n", 5, "'abc' is not a number"},
      {"non_numeric_time", kMeta + header + row0 + "x,1,0\n", 5, "column 't'"},
      {"empty_cell", kMeta + header + row0 + "0.002,,0\n", 5, "column 'counts'"},
      {"plus_minus", kMeta + header + row0 + "0.002,1,+-0.5\n", 5, "'+-0.5' is not a number"},
      {"number_then_text", kMeta + header + row0 + "0.002,1,0.5x\n", 5, "'0.5x' is not a number"},
      {"two_numbers_in_a_cell", kMeta + header + row0 + "0.002,1 2,0\n", 5, "'1 2'"},
      {"nan_duty", kMeta + header + row0 + "0.002,1,nan\n", 5, "not finite"},
      {"inf_time", kMeta + header + row0 + "inf,1,0\n", 5, "not finite"},
      {"overflow_duty", kMeta + header + row0 + "0.002,1,1e999\n", 5, "not finite"},
      {"fractional_counts", kMeta + header + row0 + "0.002,1.5,0\n", 5, "not an integer"},
      // A double holds every count up to 2^53 exactly; the next one would be rounded.
      {"counts_beyond_2_53", kMeta + header + row0 + "0.002,9007199254740993,0\n", 5,
       "'9007199254740993' is beyond +-2^53"},
      {"counts_below_minus_2_53", kMeta + header + row0 + "0.002,-9007199254740993,0\n", 5,
       "beyond +-2^53"},
      {"counts_beyond_int64", kMeta + header + row0 + "0.002,+99999999999999999999999,0\n", 5,
       "beyond +-2^53"},
      {"counts_2_53_as_double_text", kMeta + header + row0 + "0.002,9.007199254740993e15,0\n", 5,
       "not an integer"},
      {"too_few_cells", kMeta + header + row0 + "0.002,1\n", 5, "2 cells"},
      {"too_many_cells", kMeta + header + row0 + "0.002,1,0,9\n", 5, "4 cells"},
      {"repeated_time", kMeta + header + row0 + "0,1,0\n", 5, "does not increase"},
      {"decreasing_time", kMeta + header + row0 + "0.002,1,0\n0.001,1,0\n", 6, "does not increase"},
      {"dropped_sample", kMeta + header + row0 + "0.002,1,0\n0.006,1,0\n", 6, "irregular time"},
      {"jittered_time", kMeta + header + row0 + "0.0021,1,0\n", 5, "irregular time"},
      {"sample_period_zero", "# sample_period: 0\n# counts_per_rev: 8384\n" + header + row0, 1,
       "sample_period must be > 0"},
      {"sample_period_negative", "# sample_period: -0.002\n# counts_per_rev: 8384\n" + header, 1,
       "sample_period must be > 0"},
      {"sample_period_text", "# sample_period: fast\n# counts_per_rev: 8384\n" + header, 1,
       "not a number"},
      {"counts_per_rev_zero", "# sample_period: 0.002\n# counts_per_rev: 0\n" + header + row0, 2,
       "counts_per_rev must be > 0"},
      {"counts_per_rev_negative", "# sample_period: 0.002\n# counts_per_rev: -8384\n" + header, 2,
       "counts_per_rev must be > 0"},
      {"no_sample_period", "# counts_per_rev: 8384\n" + header + row0, 2, "sample_period"},
      {"no_counts_per_rev", "# sample_period: 0.002\n" + header + row0, 2, "counts_per_rev"},
      {"duplicate_key", kMeta + "# sample_period: 0.002\n" + header, 3, "given twice"},
      {"latency_not_whole", kMeta + "# latency: 0.003\n" + header + row0, 3, "not a whole number"},
      {"unknown_scheme", kMeta + "# scheme: pid\n" + header + row0, 3, "unknown value 'pid'"},
      {"inertia_zero", kMeta + "# J: 0\n" + header + row0, 3, "J must be > 0"},
      {"empty_line_in_data", kMeta + header + row0 + "\n0.002,1,0\n", 5, "empty line"},
      {"comment_in_data", kMeta + header + row0 + "# note\n", 5, "after the header"},
      {"one_sample", kMeta + header + row0, 4, "at least 2"},
      {"no_samples", kMeta + header, 3, "at least 2"},
  };
}

// 2^53 itself and its negative are counts a double holds exactly, and are read as written.
TEST(RigLogTest, CountsUpToTwoToThe53AreExact) {
  const RigLog log = ParseRigLog(
      kMeta + "t,counts,duty\n0,9007199254740992,0\n0.002,-9007199254740992,0\n", "edge.csv");
  EXPECT_EQ(log.counts[0], std::int64_t{1} << 53);
  EXPECT_EQ(log.counts[1], -(std::int64_t{1} << 53));
  EXPECT_EQ(static_cast<std::int64_t>(static_cast<double>(log.counts[0])), log.counts[0]);
}

class RigLogMalformedTest : public ::testing::TestWithParam<Malformed> {};

TEST_P(RigLogMalformedTest, RefusedWithItsLineNumber) {
  const Malformed& c = GetParam();
  try {
    (void)ParseRigLog(c.text, "bad.csv");
    FAIL() << "accepted a malformed log";
  } catch (const RigLogError& e) {
    EXPECT_EQ(e.line(), c.line) << e.what();
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("bad.csv:" + std::to_string(c.line) + ": ", 0), 0u) << what;
    EXPECT_NE(what.find(c.contains), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

// The same refusal through the command line: exit 2, one line on stderr, nothing on stdout.
TEST_P(RigLogMalformedTest, CommandLineExitsTwo) {
  const Malformed& c = GetParam();
  const std::string path = TempPath("log.csv");
  WriteFile(path, c.text);
  for (const char* command : {"identify", "replay"}) {
    const CliRun r = RunCli(std::string(command) + " " + path + " --json", command);
    EXPECT_EQ(r.status, 2) << command << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << command << ": " << r.out;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(path + ":" + std::to_string(c.line) + ": "), std::string::npos) << r.err;
  }
}

INSTANTIATE_TEST_SUITE_P(AllCases, RigLogMalformedTest, ::testing::ValuesIn(MalformedCases()),
                         [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(RigLogTest, UnreadableFileExitsTwo) {
  const CliRun r = RunCli("replay /nonexistent/dir/run.csv");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("cannot open"), std::string::npos) << r.err;
}

TEST(RigLogTest, WriterReplacesTheFileWhole) {
  RigSynthOptions o;
  o.T = 0.5;
  const RigLog log = SynthesiseRigLog(o);
  const std::string path = TempPath("written.csv");
  WriteFile(path, "old content\n");
  WriteRigLog(log, path);
  EXPECT_EQ(testing_rig::Slurp(path), FormatRigLog(log));
  EXPECT_EQ(ReadRigLog(path).size(), log.size());
}

}  // namespace
}  // namespace obsverify
