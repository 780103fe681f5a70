// The parsers' limits: no input crashes a reader or makes it take time or
// memory out of proportion to the file. Each case failed on the code before the limit: a stack
// overflow (deep expressions), a hang (a FIFO), an unbounded read (/dev/zero), hundreds of MB
// for a 200 kB rig log, undefined behaviour inside toml++.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/input_file.h"
#include "io/toml_text.h"
#include "replay/rig_log.h"
#include "studies/spec/expression.h"
#include "studies/spec/study_file.h"
#include "studies/spec/toml_reader.h"
#include "tests/cli_run.h"
#include "verify/claims_file.h"

namespace obsverify {
namespace {

using test_support::CliRun;
using test_support::Lines;
using test_support::RunCli;
using test_support::TempDir;
using test_support::TempPath;

std::string Repeat(const std::string& s, std::size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (std::size_t i = 0; i < n; ++i) out += s;
  return out;
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A failed command: exit 2, one line on stderr containing `what`, nothing on stdout.
void ExpectOneLineError(const CliRun& r, const std::string& what) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("obsverify: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
}

// ---------------------------------------------------------------------------------------------
// Expressions: nesting depth.

std::string Nested(const std::string& open, const std::string& close, std::size_t n) {
  return Repeat(open, n) + "1" + Repeat(close, n);
}

TEST(ExpressionDepth, UpToTheLimitParses) {
  std::string error;
  const std::size_t n = kMaxFormulaDepth;
  EXPECT_TRUE(CheckExpression(Nested("(", ")", n), nullptr, &error)) << error;
  EXPECT_TRUE(CheckExpression(Nested("-", "", n), nullptr, &error)) << error;
  EXPECT_TRUE(CheckExpression(Nested("abs(", ")", n), nullptr, &error)) << error;
  EXPECT_TRUE(CheckExpression(Repeat("1^", n) + "1", nullptr, &error)) << error;
  EXPECT_EQ(*EvaluateExpression(Nested("-(", ")", n / 2), {}, &error), 1.0) << error;
}

TEST(ExpressionDepth, PastTheLimitIsAnErrorNotACrash) {
  // 25,000 levels overflowed the stack (SIGSEGV) before the limit.
  for (const std::string& expr :
       {Nested("(", ")", kMaxFormulaDepth + 1), Nested("(", ")", 25000), Nested("-", "", 25000),
        Nested("sqrt(", ")", 25000), Repeat("2^", 25000) + "2", Repeat("(-", 25000) + "1"}) {
    std::string error;
    EXPECT_FALSE(CheckExpression(expr, nullptr, &error));
    EXPECT_NE(error.find("nested deeper than 256"), std::string::npos) << error;
    EXPECT_LT(error.size(), 300u) << "the expression is cut in the message";
    const ReferenceResolver none = [](const ExpressionReference&, std::string*) {
      return std::optional<double>(1.0);
    };
    EXPECT_FALSE(EvaluateExpression(expr, none, &error));
  }
}

TEST(ExpressionDepth, StudyAndVerifyReportTheFileLineAndKey) {
  const std::filesystem::path dir = TempDir("deep");
  const std::string deep = Nested("(", ")", 25000);
  const std::string study = (dir / "deep.toml").string();
  WriteFile(study, "[study]\nid = \"x\"\n\n[[derived]]\nid = \"d\"\nexpr = \"" + deep + "\"\n");
  ExpectOneLineError(RunCli({"study", study}), study + ":6: derived 'd': expression '");
  ExpectOneLineError(RunCli({"study", study}), "nested deeper than 256");

  // verify: the same expression in a claim.
  std::filesystem::create_directories(dir / "data" / "studies");
  std::filesystem::copy_file(OBSVERIFY_SOURCE_DIR "/data/studies/kp_eff.toml",
                             dir / "data" / "studies" / "kp_eff.toml");
  WriteFile((dir / "data" / "claims.toml").string(),
            "[[claim]]\nid = \"c\"\nwhere = \"here\"\nquantity = \"q\"\npublished = \"1\"\n"
            "expr = \"" +
                Repeat("-", 25000) + "1\"\n");
  ExpectOneLineError(RunCli({"verify", "--data", (dir / "data").string()}),
                     "nested deeper than 256");
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// Input files: only regular files of bounded size.

TEST(InputFile, ReadsARegularFile) {
  const std::string path = TempPath("plain.txt");
  WriteFile(path, "abc\n");
  EXPECT_EQ(ReadInputFile(path, 4), "abc\n");
  EXPECT_THROW(ReadInputFile(path, 3), InputFileError);
  std::filesystem::remove(path);
}

TEST(InputFile, RefusesDevicesDirectoriesAndFifos) {
  const std::string fifo = TempPath("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const auto& [path, what] :
       std::vector<std::pair<std::string, std::string>>{{"/dev/zero", "a character device"},
                                                        {"/dev/urandom", "a character device"},
                                                        {"/tmp", "a directory"},
                                                        {fifo, "a FIFO"}}) {
    try {
      ReadInputFile(path, kMaxTomlFileBytes);
      ADD_FAILURE() << path << " was read";
    } catch (const InputFileError& e) {
      EXPECT_EQ(std::string(e.what()), path + ": cannot read: " + what + ", not a regular file");
    }
  }
  std::filesystem::remove(fifo);
}

TEST(InputFile, FifoAsStudyClaimsOrRigLogDoesNotBlock) {
  // Before, the open blocked for ever (no writer); the timeout turns a hang into a failure.
  const std::filesystem::path dir = TempDir("fifo");
  const std::string fifo = (dir / "in.toml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ExpectOneLineError(RunCli({"study", fifo}, "study", 20), fifo + ": cannot read: a FIFO");
  ExpectOneLineError(RunCli({"replay", fifo}, "replay", 20), fifo + ": cannot read: a FIFO");
  ExpectOneLineError(RunCli({"identify", fifo}, "identify", 20), "a FIFO");
  std::filesystem::create_directories(dir / "data" / "studies");
  ASSERT_EQ(::mkfifo((dir / "data" / "claims.toml").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo((dir / "data" / "studies" / "a.toml").c_str(), 0600), 0);
  ExpectOneLineError(RunCli({"verify", "--data", (dir / "data").string()}, "verify", 20), "a FIFO");
  std::filesystem::remove_all(dir);
}

TEST(InputFile, EndlessDevicesAsStudyAreRefusedAtOnce) {
  // Before, /dev/zero was read until the allocation failed.
  ExpectOneLineError(RunCli({"study", "/dev/zero"}, "zero", 20),
                     "/dev/zero: cannot read: a character device, not a regular file");
  ExpectOneLineError(RunCli({"study", "/dev/urandom"}, "urandom", 20), "a character device");
  ExpectOneLineError(RunCli({"replay", "/dev/zero"}, "replay", 20), "a character device");
}

TEST(InputFile, OversizedFilesAreRefusedBeforeTheyAreRead) {
  const std::string toml = TempPath("big.toml");
  {
    std::ofstream f(toml, std::ios::binary);
    f << "# big\n";
  }
  std::filesystem::resize_file(toml, kMaxTomlFileBytes + 1);  // sparse: nothing is written
  ExpectOneLineError(RunCli({"study", toml}), "more than the limit of 4 MiB");
  const std::string log = TempPath("big.csv");
  {
    std::ofstream f(log, std::ios::binary);
    f << "# sample_period: 0.002\n";
  }
  std::filesystem::resize_file(log, kMaxRigLogBytes + 1);
  ExpectOneLineError(RunCli({"replay", log}), "more than the limit of 256 MiB");
  std::filesystem::remove(toml);
  std::filesystem::remove(log);
}

// ---------------------------------------------------------------------------------------------
// Rig logs: memory in proportion to the file, bounded columns and lines.

const std::string kRigHead = "# sample_period: 0.002\n# counts_per_rev: 8384\n";

std::string WideHeader(std::size_t extra) {
  std::string h = "t,counts,duty";
  for (std::size_t i = 0; i < extra; ++i) h += ",x" + std::to_string(i);
  return h + "\n";
}

// Resident memory of this process now, kB.
long ResidentKb() {
  long pages = 0, resident = 0;
  std::ifstream("/proc/self/statm") >> pages >> resident;
  return resident * (::sysconf(_SC_PAGESIZE) / 1024);
}

// What a child that parses `text` (and fails or not) adds to the resident memory it starts
// with (a forked child starts with this process's pages; a sanitizer build has many), kB.
// False if the child could not be run.
bool ParseAddedKb(const std::string& text, long* added_kb) {
  const long before = ResidentKb();
  const pid_t pid = ::fork();
  if (pid == 0) {
    try {
      ParseRigLog(text, "wide.csv");
    } catch (const RigLogError&) {
    }
    ::_exit(0);
  }
  int status = 0;
  struct rusage ru {};
  if (pid < 0 || ::wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status)) return false;
  *added_kb = ru.ru_maxrss - before;
  return true;
}

TEST(RigLogLimits, WideHeaderOverEmptyLinesTakesLittleMemory) {
  // 250 extra columns over 200,000 newlines: 200 kB of text. Every column was sized to the
  // newline count first, 253 x 200,000 x 8 bytes = 405 MB; now at most ~4 bytes per byte.
  const std::string text = kRigHead + WideHeader(250) + "0,0,0" + std::string(200000, '\n');
  EXPECT_THROW(ParseRigLog(text, "wide.csv"), RigLogError);
  long kb = 0;
  ASSERT_TRUE(ParseAddedKb(text, &kb));
  EXPECT_LT(kb, 100 * 1024) << "the parse took " << kb << " kB more";
}

TEST(RigLogLimits, RowsAtTheBoundStillParse) {
  // The row bound (2 ncol bytes a row) is tight for the shortest rows: one digit a cell.
  std::string text = kRigHead + WideHeader(3);
  for (int k = 0; k < 5; ++k) text += "0.00" + std::to_string(2 * k) + ",1,0,0,0,0\n";
  const RigLog log = ParseRigLog(text, "a.csv");
  EXPECT_EQ(log.size(), 5u);
  std::string shortest = "# sample_period: 1\n# counts_per_rev: 1\nt,counts,duty\n";
  for (int k = 0; k < 9; ++k) shortest += std::to_string(k) + ",0,0\n";
  shortest += "9,0,0";  // no final newline
  EXPECT_EQ(ParseRigLog(shortest, "b.csv").size(), 10u);
}

TEST(RigLogLimits, TooManyColumnsIsAnError) {
  try {
    ParseRigLog(kRigHead + WideHeader(kMaxRigLogColumns) + "0,0,0\n", "wide.csv");
    ADD_FAILURE() << "accepted";
  } catch (const RigLogError& e) {
    EXPECT_NE(std::string(e.what()).find("wide.csv:3: header has 259 columns, more than the "
                                         "limit of 256"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(ParseRigLog(kRigHead + WideHeader(kMaxRigLogColumns - 3) +
                                  Repeat("0,", kMaxRigLogColumns - 1) + "0\n" + "0.002," +
                                  Repeat("0,", kMaxRigLogColumns - 2) + "0\n",
                              "wide.csv"));
}

TEST(RigLogLimits, LongLinesAndEndlessMetadataAreErrors) {
  try {
    ParseRigLog(kRigHead + "# note: " + std::string(kMaxRigLogLineBytes, 'x') + "\n", "a.csv");
    ADD_FAILURE() << "accepted";
  } catch (const RigLogError& e) {
    EXPECT_NE(std::string(e.what()).find("a.csv:3: line of"), std::string::npos) << e.what();
  }
  std::string meta = kRigHead;
  for (std::size_t i = 0; i < kMaxRigLogMetadata; ++i) meta += "# k" + std::to_string(i) + ": 1\n";
  try {
    ParseRigLog(meta + "t,counts,duty\n0,0,0\n0.002,0,0\n", "m.csv");
    ADD_FAILURE() << "accepted";
  } catch (const RigLogError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 1000 metadata lines"), std::string::npos)
        << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// TOML: what the Debian toml++ 3.3.0 mishandles is refused before it parses.

TEST(TomlText, RefusesWhatTomlPlusPlusMishandles) {
  // "\xcb\x95" reached __builtin_unreachable() in toml++'s non-ASCII whitespace test, and "[#"
  // broke parse_key()'s assumption (an assertion failure where toml++'s assertions are on).
  long line = 0;
  std::string why;
  EXPECT_FALSE(CheckTomlText("\xcb\x95", &line, &why));
  EXPECT_EQ(line, 1);
  EXPECT_EQ(why, "a non-ASCII character outside a string or comment");
  EXPECT_FALSE(CheckTomlText("[#", &line, &why));
  EXPECT_EQ(why, "a table header must start with a key");
  EXPECT_FALSE(CheckTomlText("a = 1\n[[ #x\n", &line, &why));
  EXPECT_EQ(line, 2);
  EXPECT_FALSE(CheckTomlText("a = 1\nb\xcb\x95 = 2\n", &line, &why));
  EXPECT_EQ(line, 2);
  EXPECT_FALSE(CheckTomlText("a = \"\xff\"\n", &line, &why));
  EXPECT_EQ(why, "not valid UTF-8");
  EXPECT_FALSE(CheckTomlText("a = \"\xed\xa0\x80\"\n", &line, &why));  // a surrogate
  EXPECT_FALSE(CheckTomlText("a = \"\xc0\xaf\"\n", &line, &why));      // overlong '/'
}

TEST(TomlText, RefusesNonAsciiWhereTomlPlusPlusTestsForWhitespace) {
  // In a multi-line basic string toml++ asks its non-ASCII whitespace test about the character
  // after a backslash and, after a line-ending backslash (spaces, tabs, line breaks), about the
  // first one that is not whitespace. U+00E9 (\xc3\xa9) lies in one of the test's holes: under
  // UBSan each text below reaches __builtin_unreachable() in toml++ 3.3.0.
  long line = 0;
  std::string why;
  EXPECT_FALSE(CheckTomlText("a = \"\"\"\\\xc3\xa9\"\"\"\n", &line, &why));
  EXPECT_EQ(line, 1);
  EXPECT_EQ(why, "a non-ASCII character after a backslash in a multi-line string");
  for (const auto& [bad, bad_line] :
       std::vector<std::pair<std::string, long>>{{"a = 1\nb = \"\"\"x\\\n\xc3\xa9\"\"\"\n", 3},
                                                 {"a = 1\nb = \"\"\"\\\n\n   \xc3\xa9\"\"\"\n", 4},
                                                 {"a = 1\nb = \"\"\"\\   \xc3\xa9\"\"\"\n", 2}}) {
    EXPECT_FALSE(CheckTomlText(bad, &line, &why)) << bad;
    EXPECT_EQ(why,
              "a non-ASCII character first after a line-ending backslash in a multi-line string");
    EXPECT_EQ(line, bad_line) << bad;
  }
  // Elsewhere in the same strings, and after escapes that are not line endings, it is valid.
  for (const char* ok :
       {"a = \"\"\"\xc3\xa9\\\n  x\xc3\xa9\"\"\"\n", "a = \"\"\"\\\\\xc3\xa9 \\\"\xc3\xa9\"\"\"\n",
        "a = '''\\\xc3\xa9'''\n",  // a literal string has no escapes
        "a = \"\\\\\xc3\xa9\"\n"}) {
    EXPECT_TRUE(CheckTomlText(ok, &line, &why)) << ok << ": line " << line << ": " << why;
  }
}

TEST(TomlText, RefusesNonAsciiInAStringGluedToABareValue) {
  // toml++ reads a value that does not start with a quote, '[' or '{' by scanning to the next
  // whitespace, ']', '}', ',' or '#', through any string glued to it, asking its whitespace test
  // about each character: the claims fuzzer's a = -id("""\xc3\xa9""") reached the test's hole.
  long line = 0;
  std::string why;
  for (const char* bad : {"aa=-id(\"\"\"\xc3\xa9\"\"\"-\n\"-\n", "a = 1\"\xc3\xa9\"\n",
                          "a = [x'\xc3\xa9']\n", "a = x={\"\xc3\xa9\"\n", "a = 1.\"\xc3\xa9\"\n"}) {
    EXPECT_FALSE(CheckTomlText(bad, &line, &why)) << bad;
    EXPECT_EQ(why,
              "a non-ASCII character in a string glued to a bare value (toml++ scans it as the "
              "value)");
  }
  // A string that starts a value, an element or an inline table's key is not scanned.
  for (const char* ok : {"a=\"\xc3\xa9\"\nb=['\xc3\xa9',1,\"\xc3\xa9\"]\n",
                         "c = {x.\"\xc3\xa9\" = 1, y = [1], z = \"\xc3\xa9\", w = {q = 2}, "
                         "v = '''\xc3\xa9'''}\n",
                         "d = 1 # \xc3\xa9\n\"\xc3\xa9\".x = 2\n"}) {
    EXPECT_TRUE(CheckTomlText(ok, &line, &why)) << ok << ": line " << line << ": " << why;
  }
}

TEST(TomlText, BrokenTomlPlusPlusAssumptionsAreSyntaxErrors) {
  // toml++ 3.3.0 asserts on these (the fuzzers' third kind of finding); Debian's library has
  // its assertions compiled out and reports each as a syntax error, which the loaders pass on.
  for (const char* text : {"a = [1,}]\n", "a = {x = [}]}\n", "x = 1979-05-27T\"07:32:00Z\n"}) {
    long line = 0;
    std::string why;
    EXPECT_TRUE(CheckTomlText(text, &line, &why)) << text;  // not the pre-check's business
    const std::string path = TempPath("broken.toml");
    WriteFile(path, text);
    EXPECT_THROW(LoadStudy(path), DataFileError) << text;
    EXPECT_THROW(LoadClaims(path), DataFileError) << text;
    std::filesystem::remove(path);
  }
}

TEST(TomlText, AcceptsValidTomlWithUnicodeStringsAndComments) {
  long line = 0;
  std::string why;
  for (const char* ok : {
           "\xEF\xBB\xBF"
           "a = 1\n",                                       // byte order mark
           "a = \"\xcb\x95 \\\" \xcb\x95\"  # \xcb\x95\n",  // in strings and comments
           "a = '\xcb\x95'\n[b]\nc = \"\"\"x\n\xcb\x95\n\"\"\"\"\"\n",
           "d = '''\n[#\n'''''\n",  // a header-like line inside a multi-line string
           "e = [ # a comment after an array's '['\n  [1, 2],\n  [3],\n]\n[t]\n",
           "[ a . \"b\" ]\n[[ 'c' ]]\n[\"\xcb\x95\"]\n",
           "x = { y = [ [1] ] }\n[z]\n",
       }) {
    EXPECT_TRUE(CheckTomlText(ok, &line, &why)) << ok << ": line " << line << ": " << why;
  }
}

TEST(TomlText, StudyAndClaimsLoadersTurnThemIntoErrors) {
  // (The release build of Debian's libtomlplusplus happens to report both as syntax errors;
  // the messages show that the pre-check, not toml++'s undefined behaviour, refused them.)
  for (const auto& [text, why] : std::vector<std::pair<std::string, std::string>>{
           {"\xcb\x95", "a non-ASCII character outside a string or comment"},
           {"[#", "a table header must start with a key"}}) {
    const std::string path = TempPath("bad.toml");
    WriteFile(path, text);
    EXPECT_THROW(LoadStudy(path), DataFileError);
    EXPECT_THROW(LoadClaims(path), DataFileError);
    try {
      TomlReader r(path);
      ADD_FAILURE() << "parsed";
    } catch (const DataFileError& e) {
      EXPECT_EQ(std::string(e.what()), path + ":1: TOML syntax error: " + why);
    }
    ExpectOneLineError(RunCli({"study", path}), path + ":1: TOML syntax error: " + why);
    std::filesystem::remove(path);
  }
}

// ---------------------------------------------------------------------------------------------
// TOML: keys of many dotted parts make tables as deep, which toml++ builds and tears down
// recursively: 50,000 levels overflowed the stack (SIGSEGV).

std::string Dotted(std::size_t parts) { return Repeat("a.", parts - 1) + "a"; }

const std::string kTooDeep =
    "keys, tables and arrays nested deeper than 256 levels (each part of a dotted key is a level)";

TEST(TomlDepth, DottedKeysUpToTheLimitPass) {
  long line = 0;
  std::string why;
  const std::size_t n = kMaxTomlDepth;
  for (const std::string& ok :
       {"[" + Dotted(n) + "]\n", "[[" + Dotted(n - 1) + "]]\n", Dotted(n) + " = 1\n",
        "[" + Dotted(n - 10) + "]\n" + Dotted(10) + " = 1\n", "x = {" + Dotted(n - 1) + " = 1}\n",
        "[ a . \"b.c\" . 'd' ]\n" + Dotted(n - 4) + " = \"" + Repeat(".", 1000) + "\"\n",
        "[t]\nx = " + Repeat("[", n - 2) + "1" + Repeat("]", n - 2) + "\n"}) {
    EXPECT_TRUE(CheckTomlText(ok, &line, &why)) << ok.substr(0, 80) << ": " << why;
  }
}

TEST(TomlDepth, DeeperKeysAreRefusedWithTheLine) {
  const std::size_t n = kMaxTomlDepth + 1;
  for (const auto& [bad, bad_line] : std::vector<std::pair<std::string, long>>{
           {"[" + Dotted(n) + "]\n", 1},
           {"a = 1\n[[" + Dotted(n - 1) + "]]\n", 2},
           {"a = 1\n\n" + Dotted(n) + " = 1\n", 3},
           {"[" + Dotted(200) + "]\n" + Dotted(57) + " = 1\n", 2},
           {"x = {y = 1, " + Dotted(n - 1) + " = 1}\n", 1},
           {"x = " + Repeat("{a = ", 150) + "{" + Dotted(110) + " = 1" + Repeat("}", 151) + "\n",
            1},
           {"[t]\nx = [\n" + Repeat("[", n - 2) + "1" + Repeat("]", n - 1) + "\n", 3},
           {"[" + Dotted(50000) + "]\n", 1},
           {Dotted(50000) + " = 1\n", 1}}) {
    long line = 0;
    std::string why;
    EXPECT_FALSE(CheckTomlText(bad, &line, &why)) << bad.substr(0, 80);
    EXPECT_EQ(why, kTooDeep);
    EXPECT_EQ(line, bad_line) << bad.substr(0, 80);
  }
}

TEST(TomlDepth, StudyVerifyAndClaimsRefuseFiftyThousandLevels) {
  // A 100 kB file: study and verify crashed with SIGSEGV in toml++ before the bound.
  const std::filesystem::path dir = TempDir("dotted");
  const std::string study = (dir / "deep.toml").string();
  WriteFile(study, "[study]\nid = \"x\"\n[" + Dotted(50000) + "]\n");
  ExpectOneLineError(RunCli({"study", study}), study + ":3: TOML syntax error: " + kTooDeep);
  std::filesystem::create_directories(dir / "data" / "studies");
  std::filesystem::copy_file(OBSVERIFY_SOURCE_DIR "/data/studies/kp_eff.toml",
                             dir / "data" / "studies" / "kp_eff.toml");
  const std::string claims = (dir / "data" / "claims.toml").string();
  WriteFile(claims, "[[claim]]\nid = \"c\"\n" + Dotted(50000) + " = 1\n");
  ExpectOneLineError(RunCli({"verify", "--data", (dir / "data").string()}),
                     claims + ":3: TOML syntax error: " + kTooDeep);
  EXPECT_THROW(LoadClaims(claims), DataFileError);
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// Round-off ensembles: the member count is not a study-file key (it is fixed by the
// realisations, targets and magnitudes, studies/roundoff.h), so a file cannot ask for a
// million members; the old key is refused by name.

TEST(RoundoffMembers, TheOldCountKeyIsRefused) {
  const std::string path = TempPath("members.toml");
  WriteFile(path, "[study]\nid = \"x\"\n[[run]]\nid = \"a\"\nroundoff_members = 1000000\n");
  ExpectOneLineError(RunCli({"study", path}), "unknown key 'roundoff_members'");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace obsverify
