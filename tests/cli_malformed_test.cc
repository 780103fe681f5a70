// Malformed command lines over every subcommand (docs/cli.md §1, §2): obsverify must answer
// each with exit 2, exactly one stderr line "obsverify: error: ..." and an empty stdout, or with
// a valid result (exit 0, or exit 1 for a run that failed numerically, stdout a JSON object under
// --json, stderr notes only). The lines are generated deterministically: every option with every
// value of its kind's pool, each option left without its value, given twice and in the
// --opt=value form, unknown flags, and fixed-seed mixtures of several malformed values. The
// commands run cheap (short horizons, one solver, a short log); `map` a 2 x 2 map of short exact
// runs; `verify` and `reproduce` get a data folder that does not exist, so that no line starts a
// full run whatever its option says. Every line runs in this process (cli::MainInProcess, in
// shards); a deterministic sample also runs through the built binary, and a smaller one is
// compared byte for byte between the two.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "api/loop_run.h"
#include "models/parameter_table.h"
#include "tests/cli_in_process.h"
#include "tests/cli_run.h"

namespace obsverify {
namespace {

using test_support::CliRun;
using test_support::RunCli;
using test_support::RunCliInProcess;
using test_support::TempPath;

enum class Kind { kNumber, kInteger, kPair, kLadder, kText, kPath };

struct Option {
  std::string name;
  Kind kind;
};

struct Command {
  std::string label;
  std::vector<std::string> prefix;                        // subcommand and positionals
  std::vector<std::pair<std::string, std::string>> base;  // a cheap valid configuration
  std::vector<Option> options;
};

// The value pools: malformed (empty, spaces, hex, NaN, inf, out of range, a flag in place of the
// value) and extreme but well-formed (huge, tiny, zero, negative).
const std::vector<std::string> kNumbers = {"",       "--json",
                                           "nan",    "inf",
                                           "-inf",   "0x10",
                                           " 1",     "1 ",
                                           "1e400",  "+-1",
                                           "1,2",    "abc",
                                           "1e",     "1e20",
                                           "-1e20",  "1e308",
                                           "5e-324", "0",
                                           "-1",     "+1",
                                           "2.5",    "9223372036854775808"};
const std::vector<std::string> kIntegers = {"",
                                            "--json",
                                            "nan",
                                            "0x10",
                                            "1e3",
                                            "1.0",
                                            " 1",
                                            "+-1",
                                            "abc",
                                            "0",
                                            "-1",
                                            "+2",
                                            "2147483648",
                                            "9223372036854775807",
                                            "99999999999999999999",
                                            "-9223372036854775809"};
const std::vector<std::string> kPairs = {
    "",      "--json", "1",    "1,",      ",1",  "1,,2",  "1,2,3",       "1;2",     "nan,1",
    "1,inf", "0x1,2",  " 1,2", "1e400,1", "0,0", "-1,-1", "1e308,1e308", "5e-324,1"};
const std::vector<std::string> kLadders = {"",           "--json",    ",",         "1e-3,", ",1e-3",
                                           "1e-3,,5e-4", "nan",       "1e-3,inf",  "0x1",   " 1e-3",
                                           "1e-3;5e-4",  "5e-4,1e-3", "5e-4,5e-4", "0",     "-1e-3",
                                           "1e400",      "5e-324",    "1e20"};
const std::vector<std::string> kTexts = {"",    " ", "--json", "-",       "bogus",
                                         "a,b", ",", "none",   "\xff\xfe"};
// Paths: never a relative name (a valid run would write it into the working directory).
const std::vector<std::string> kPaths = {"", "--json", "/nonexistent-obsverify-dir/x.csv", "/"};

// Syntactically bad in every kind: the mixtures draw from these.
const std::vector<std::string> kBad = {"", "--json", "nan", "0x10", " 1", "1e400", "+-1", "abc"};

const std::vector<std::string>& Pool(Kind k) {
  switch (k) {
    case Kind::kNumber:
      return kNumbers;
    case Kind::kInteger:
      return kIntegers;
    case Kind::kPair:
      return kPairs;
    case Kind::kLadder:
      return kLadders;
    case Kind::kText:
      return kTexts;
    case Kind::kPath:
      return kPaths;
  }
  return kTexts;
}

// The loop options are the pendulum's and the solver options' rows (api/loop_run.h), each with
// the pool of its row's type.
std::vector<Option> LoopOptions(bool with_dt, const std::string& trajectory_flag) {
  std::vector<Option> o;
  for (const ParameterRow& row : api::LoopRows()) {
    if (row.flag.empty() || (row.name == "dt" && !with_dt)) continue;
    const std::string flag =
        row.name == "reference" ? trajectory_flag : "--" + std::string(row.flag);
    const Kind kind = row.type == ParameterType::kReal      ? Kind::kNumber
                      : row.type == ParameterType::kInteger ? Kind::kInteger
                      : row.type == ParameterType::kPair    ? Kind::kPair
                                                            : Kind::kText;
    o.push_back({flag, kind});
  }
  return o;
}

std::vector<std::pair<std::string, std::string>> LoopBase(bool with_dt) {
  std::vector<std::pair<std::string, std::string>> b = {
      {"--scheme", "sta-bl"}, {"--L", "15"}, {"--kp", "1600"}, {"--kv", "1100"}, {"--T", "0.1"}};
  if (with_dt) b.push_back({"--dt", "1e-3"});
  return b;
}

std::vector<Option> Concat(std::vector<Option> a, const std::vector<Option>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The tracking gains and observer parameters that rig-synth and replay take alike.
std::vector<Option> ObserverGainOptions() {
  return {{"--kp", Kind::kNumber},  {"--kv", Kind::kNumber}, {"--L", Kind::kNumber},
          {"--nu", Kind::kNumber},  {"--k1", Kind::kNumber}, {"--gamma", Kind::kPair},
          {"--thh-0", Kind::kPair}, {"--prior", Kind::kPair}};
}

std::vector<Command> Commands(const std::string& synth_out, const std::string& short_log,
                              const std::string& tiny_map) {
  const std::string data = OBSVERIFY_SOURCE_DIR "/data";
  const std::string missing_data = "/nonexistent-obsverify-data";
  std::vector<Command> c;
  {
    Command s{"simulate", {"simulate"}, LoopBase(true), LoopOptions(true, "--reference")};
    s.options.push_back({"--trajectory", Kind::kPath});
    s.options.push_back({"--every", Kind::kNumber});
    s.options.push_back({"--max-trajectory-bytes", Kind::kNumber});
    c.push_back(s);
  }
  {
    Command s{"converge", {"converge"}, LoopBase(false), LoopOptions(false, "--reference")};
    for (auto kv : std::vector<std::pair<std::string, std::string>>{
             {"--dts", "1e-3,5e-4"}, {"--reference-solver", "none"}, {"--threads", "1"}})
      s.base.push_back(kv);
    s.options = Concat(s.options, {{"--dts", Kind::kLadder},
                                   {"--reference-solver", Kind::kText},
                                   {"--threads", Kind::kInteger}});
    c.push_back(s);
  }
  // Another registered model (--model relay): its own flags and the solver options.
  for (const char* sub : {"simulate", "converge", "roundoff"}) {
    const bool simulate = std::string(sub) != "converge";
    Command s{std::string(sub) + " --model relay",
              {sub},
              {{"--model", "relay"}, {"--T", "0.1"}},
              {{"--model", Kind::kText},
               {"--scheme", Kind::kText},
               {"--k", Kind::kNumber},
               {"--x0", Kind::kNumber},
               {"--nu", Kind::kNumber},
               {"--d-amp", Kind::kNumber},
               {"--d-freq", Kind::kNumber},
               {"--T", Kind::kNumber},
               {"--from", Kind::kNumber},
               {"--solver", Kind::kText},
               {"--rtol", Kind::kNumber},
               {"--atol", Kind::kNumber},
               {"--max-steps", Kind::kInteger}}};
    if (std::string(sub) == "roundoff") {
      s.base.push_back({"--threads", "1"});
      for (const Option& o : std::vector<Option>{{"--magnitudes", Kind::kText},
                                                 {"--scale", Kind::kNumber},
                                                 {"--threads", Kind::kInteger},
                                                 {"--max-runs", Kind::kInteger},
                                                 {"--max-total-steps", Kind::kInteger}})
        s.options.push_back(o);
    }
    if (simulate) {
      s.base.push_back({"--dt", "1e-3"});
      s.options.push_back({"--dt", Kind::kNumber});
    } else {
      s.base.push_back({"--dts", "1e-3,5e-4"});
      s.base.push_back({"--reference-solver", "none"});
      s.base.push_back({"--threads", "1"});
    }
    c.push_back(s);
  }
  {
    Command s{"roundoff", {"roundoff"}, LoopBase(true), LoopOptions(true, "--reference")};
    for (auto kv : std::vector<std::pair<std::string, std::string>>{{"--realisations", "plain"},
                                                                    {"--kicks", "eo"},
                                                                    {"--magnitudes", "ulp"},
                                                                    {"--threads", "1"}})
      s.base.push_back(kv);
    s.options = Concat(s.options, {{"--realisations", Kind::kText},
                                   {"--kicks", Kind::kText},
                                   {"--magnitudes", Kind::kLadder},
                                   {"--scale", Kind::kNumber},
                                   {"--match", Kind::kText},
                                   {"--departure-points", Kind::kInteger},
                                   {"--kick-times", Kind::kLadder},
                                   {"--kick-states", Kind::kText},
                                   {"--kick-sizes", Kind::kLadder},
                                   {"--kick-signs", Kind::kText},
                                   {"--coarse-step", Kind::kNumber},
                                   {"--threads", Kind::kInteger},
                                   {"--max-runs", Kind::kInteger},
                                   {"--max-total-steps", Kind::kInteger}});
    c.push_back(s);
  }
  c.push_back({"poles",
               {"poles"},
               {{"--kp", "1600"}, {"--kv", "1100"}},
               {{"--kp", Kind::kNumber}, {"--kv", Kind::kNumber}}});
  c.push_back({"gains",
               {"gains"},
               {{"--alpha1", "16.5"}, {"--alpha2", "6"}},
               {{"--alpha1", Kind::kNumber}, {"--alpha2", Kind::kNumber}}});
  c.push_back({"study",
               {"study", data + "/studies/section3_poles.toml"},
               {{"--threads", "1"}},
               {{"--threads", Kind::kInteger},
                {"--max-runs", Kind::kInteger},
                {"--max-total-steps", Kind::kInteger}}});
  c.push_back({"verify",
               {"verify"},
               {{"--data", missing_data}, {"--threads", "1"}},
               {{"--threads", Kind::kInteger}, {"--claims", Kind::kPath}}});
  c.push_back({"reproduce",
               {"reproduce"},
               {{"--data", missing_data}, {"--threads", "1"}},
               {{"--threads", Kind::kInteger}}});
  c.push_back({"map",
               {"map", tiny_map},
               {{"--threads", "1"}},
               {{"--map", Kind::kText},
                {"--csv", Kind::kPath},
                {"--threads", Kind::kInteger},
                {"--max-runs", Kind::kInteger},
                {"--max-total-steps", Kind::kInteger}}});
  c.push_back({"workprecision",
               {"workprecision"},
               {{"--T", "0.1"},
                {"--solvers", "euler"},
                {"--dts", "1e-3"},
                {"--rtols", "1e-4"},
                {"--repeats", "1"}},
               {{"--scheme", Kind::kText},
                {"--kp", Kind::kNumber},
                {"--kv", Kind::kNumber},
                {"--L", Kind::kNumber},
                {"--T", Kind::kNumber},
                {"--layer-h", Kind::kNumber},
                {"--solvers", Kind::kText},
                {"--dts", Kind::kLadder},
                {"--rtols", Kind::kLadder},
                {"--repeats", Kind::kInteger},
                {"--repeat-budget", Kind::kNumber}}});
  c.push_back({"workprecision --model relay",
               {"workprecision"},
               {{"--model", "relay"},
                {"--T", "0.1"},
                {"--solvers", "euler"},
                {"--dts", "1e-2"},
                {"--repeats", "1"}},
               {{"--model", Kind::kText},
                {"--k", Kind::kNumber},
                {"--x0", Kind::kNumber},
                {"--nu", Kind::kNumber},
                {"--d-amp", Kind::kNumber},
                {"--d-freq", Kind::kNumber},
                {"--from", Kind::kNumber},
                {"--max-steps", Kind::kInteger},
                {"--reference-solver", Kind::kText}}});
  std::vector<Option> synth = {{"--experiment", Kind::kText}, {"--out", Kind::kPath},
                               {"--J", Kind::kNumber},        {"--b", Kind::kNumber},
                               {"--c", Kind::kNumber},        {"--vt", Kind::kNumber},
                               {"--seed", Kind::kInteger},    {"--scheme", Kind::kText}};
  synth = Concat(Concat(synth, ObserverGainOptions()), {{"--T", Kind::kNumber},
                                                        {"--counts-per-rev", Kind::kNumber},
                                                        {"--latency-samples", Kind::kInteger},
                                                        {"--disturbance", Kind::kNumber},
                                                        {"--asymmetry", Kind::kNumber},
                                                        {"--stribeck-ratio", Kind::kNumber},
                                                        {"--backlash-deg", Kind::kNumber},
                                                        {"--substeps", Kind::kInteger},
                                                        {"--levels", Kind::kInteger},
                                                        {"--hold", Kind::kNumber},
                                                        {"--phase-b-duration", Kind::kNumber},
                                                        {"--duty-noise", Kind::kNumber},
                                                        {"--lead-in", Kind::kInteger},
                                                        {"--tail", Kind::kInteger}});
  c.push_back({"rig-synth tracking",
               {"rig-synth"},
               {{"--experiment", "tracking"}, {"--T", "0.1"}, {"--out", synth_out}},
               synth});
  c.push_back({"rig-synth identification",
               {"rig-synth"},
               {{"--experiment", "identification"},
                {"--hold", "0.02"},
                {"--phase-b-duration", "0.02"},
                {"--out", synth_out}},
               synth});
  c.push_back({"identify",
               {"identify", data + "/rig/identification_paper_rig.csv"},
               {},
               {{"--vt", Kind::kNumber}, {"--window", Kind::kNumber}}});
  c.push_back({"replay",
               {"replay", short_log},
               {{"--observers", "fd,sta-bl"}, {"--solvers", "euler"}},
               Concat(Concat({{"--J", Kind::kNumber},
                              {"--b", Kind::kNumber},
                              {"--c", Kind::kNumber},
                              {"--vt", Kind::kNumber}},
                             ObserverGainOptions()),
                      {{"--observers", Kind::kText},
                       {"--solvers", Kind::kText},
                       {"--rtol", Kind::kNumber},
                       {"--atol", Kind::kNumber},
                       {"--max-steps", Kind::kInteger},
                       {"--v0", Kind::kNumber},
                       {"--spectrum-from", Kind::kNumber}})});
  return c;
}

// A generated line, and whether the contract demands that it be refused (exit 2): a malformed
// number, a missing value, an option given twice, an unknown flag. The others may be refused
// (an impossible value) or give a valid result.
struct Generated {
  std::vector<std::string> args;
  bool must_refuse = false;
  int command = -1;   // the index in Commands(); -1 for the whole lines
  int kind = -1;      // the Kind of the option a pool value was given to; -1 for other lines
  bool base = false;  // the command's cheap valid configuration itself
};

// The values of a kind's pool that are malformed in its syntax (docs/cli.md §1): refused
// whatever the option. A text option must refuse only a missing value.
bool Malformed(Kind k, const std::string& v) {
  if (v.rfind("--", 0) == 0) return true;
  static const std::vector<std::string> kNumber = {"",   "nan",   "inf", "-inf", "0x10", " 1",
                                                   "1 ", "1e400", "+-1", "1,2",  "abc",  "1e"};
  static const std::vector<std::string> kInteger = {"",
                                                    "nan",
                                                    "0x10",
                                                    "1e3",
                                                    "1.0",
                                                    " 1",
                                                    "+-1",
                                                    "abc",
                                                    "99999999999999999999",
                                                    "-9223372036854775809"};
  static const std::vector<std::string> kPair = {
      "", "1", "1,", ",1", "1,,2", "1,2,3", "1;2", "nan,1", "1,inf", "0x1,2", " 1,2", "1e400,1"};
  static const std::vector<std::string> kLadder = {"",           ",",         "1e-3,",    ",1e-3",
                                                   "1e-3,,5e-4", "nan",       "1e-3,inf", "0x1",
                                                   " 1e-3",      "1e-3;5e-4", "1e400"};
  auto in = [&v](const std::vector<std::string>& set) {
    for (const std::string& x : set)
      if (x == v) return true;
    return false;
  };
  switch (k) {
    case Kind::kNumber:
      return in(kNumber);
    case Kind::kInteger:
      return in(kInteger);
    case Kind::kPair:
      return in(kPair);
    case Kind::kLadder:
      return in(kLadder);
    case Kind::kText:
    case Kind::kPath:
      return false;
  }
  return false;
}

// The command line with `name` set to `value` (replacing the base's), then --json.
std::vector<std::string> Line(const Command& c,
                              const std::vector<std::pair<std::string, std::string>>& set) {
  std::vector<std::string> out = c.prefix;
  auto overridden = [&](const std::string& name) {
    for (const auto& s : set)
      if (s.first == name) return true;
    return false;
  };
  for (const auto& [name, value] : c.base) {
    if (overridden(name)) continue;
    out.push_back(name);
    out.push_back(value);
  }
  for (const auto& [name, value] : set) {
    out.push_back(name);
    out.push_back(value);
  }
  out.push_back("--json");
  return out;
}

std::vector<std::string> Base(const Command& c) { return Line(c, {}); }

std::vector<Generated> Generate(const std::vector<Command>& commands) {
  std::vector<Generated> lines;
  // Whole lines.
  for (std::vector<std::string> l :
       std::vector<std::vector<std::string>>{{},
                                             {"--json"},
                                             {"bogus"},
                                             {"SIMULATE"},
                                             {"simulate"},
                                             {"poles", "gains"},
                                             {""},
                                             {"--kp", "1", "poles", "--kv", "1"}})
    lines.push_back({l, true});
  std::mt19937_64 random(13);  // fixed seed: the same lines on every run and platform
  auto pick = [&random](std::size_t n) { return static_cast<std::size_t>(random() % n); };
  for (const Command& c : commands) {
    const std::size_t first = lines.size();
    // Every option with every value of its pool, and in the --opt=value form.
    for (const Option& o : c.options) {
      for (const std::string& v : Pool(o.kind))
        lines.push_back(
            {Line(c, {{o.name, v}}), Malformed(o.kind, v), -1, static_cast<int>(o.kind)});
      std::vector<std::string> eq = Base(c);
      std::string assign = o.name;
      assign += '=';
      if (o.kind != Kind::kPath) assign += "0x10";
      eq.insert(eq.end() - 1, assign);
      lines.push_back({eq, o.kind != Kind::kText && o.kind != Kind::kPath});
      // Left without a value: last on the line, and before another option.
      std::vector<std::string> last = Line(c, {{o.name, "1"}});
      last.pop_back();  // --json
      last.pop_back();  // "1"
      last.insert(last.end() - 1, "--json");
      lines.push_back({last, true});
      // Given twice (a valid value each time).
      std::string value = "1";
      for (const auto& [name, v] : c.base)
        if (name == o.name) value = v;
      std::vector<std::string> twice = Line(c, {{o.name, value}});
      twice.insert(twice.end() - 1, o.name);
      twice.insert(twice.end() - 1, value);
      lines.push_back({twice, true});
    }
    // Unknown flags and stray words.
    for (const char* u :
         {"--bogus", "--bogus=1", "-k", "---json", "--JSON", "--kp-", "extra", "--", "-", "-1"}) {
      std::vector<std::string> l = Base(c);
      l.insert(l.end() - 1, u);
      lines.push_back({l, true});
    }
    lines.push_back({Base(c), false, -1, -1, true});  // the base itself: a valid result
    // Mixtures: two or three options with syntactically bad values at once.
    if (c.options.size() >= 2) {
      for (int k = 0; k < 12; ++k) {
        std::vector<std::pair<std::string, std::string>> set;
        bool malformed = false;
        const std::size_t n = 2 + pick(2);
        for (std::size_t i = 0; i < n; ++i) {
          const Option& o = c.options[pick(c.options.size())];
          bool seen = false;
          for (const auto& s : set) seen |= s.first == o.name;
          if (seen) continue;
          const std::string v = o.kind == Kind::kPath ? "" : kBad[pick(kBad.size())];
          malformed |= Malformed(o.kind, v);
          set.push_back({o.name, v});
        }
        lines.push_back({Line(c, set), malformed});
      }
    }
    for (std::size_t i = first; i < lines.size(); ++i)
      lines[i].command = static_cast<int>(&c - commands.data());
  }
  return lines;
}

std::vector<std::string> SplitLines(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

bool HasJsonFlag(const std::vector<std::string>& args) {
  for (const std::string& a : args)
    if (a == "--json") return true;
  return false;
}

bool StderrNotesOnly(const std::string& err) {
  for (const std::string& l : SplitLines(err))
    if (l.rfind("obsverify: note: ", 0) != 0) return false;
  return err.empty() || err.back() == '\n';
}

// Empty if the run kept the contract, else what broke.
std::string Violation(const std::vector<std::string>& args, bool must_refuse, const CliRun& r) {
  if (r.timed_out) return "timed out";
  if (must_refuse && r.status != 2) return "a malformed line not refused";
  if (r.status == 2) {
    if (!r.out.empty()) return "exit 2 with output on stdout";
    const std::vector<std::string> err = SplitLines(r.err);
    if (err.size() != 1 || r.err.back() != '\n') return "exit 2 without exactly one stderr line";
    if (err[0].rfind("obsverify: error: ", 0) != 0) return "exit 2 without 'obsverify: error: '";
    return {};
  }
  if (r.status == 1 && r.out.empty()) {  // an I/O error: one line, nothing on stdout
    const std::vector<std::string> err = SplitLines(r.err);
    if (err.size() == 1 && err[0].rfind("obsverify: I/O error: ", 0) == 0) return {};
    if (err.size() == 1 && err[0].rfind("obsverify: error: --trajectory: ", 0) == 0) return {};
    return "exit 1 without a result or a one-line I/O error";
  }
  if (r.status != 0 && r.status != 1) return "exit status " + std::to_string(r.status);
  if (!StderrNotesOnly(r.err)) return "a result with more than notes on stderr";
  if (!HasJsonFlag(args)) return r.out.empty() ? "a result without output" : "";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(r.out);
  } catch (const std::exception& e) {
    return std::string("stdout is not JSON: ") + e.what();
  }
  if (!j.is_object()) return "stdout is not one JSON object";
  if (r.status == 1 && !(j.contains("status") && j["status"] == "failed"))
    return "exit 1 without status failed";
  return {};
}

std::string Quoted(const std::vector<std::string>& args) {
  std::string s = "obsverify";
  for (const std::string& a : args) s += " '" + a + "'";
  return s;
}

// The first rows of the tracking log: replay's lines stay cheap.
std::string ShortLog() {
  const std::string path = TempPath("short.csv");
  std::ifstream in(OBSVERIFY_SOURCE_DIR "/data/rig/tracking_sta_sign.csv");
  std::ofstream out(path);
  int rows = -1;  // the header line is not a row
  for (std::string l; std::getline(in, l) && rows < 400;) {
    out << l << '\n';
    if (l.empty() || l[0] != '#') ++rows;
  }
  return path;
}

// A 2 x 2 map of exact runs over a short horizon: map's lines stay cheap.
std::string TinyMap() {
  const std::string path = TempPath("tiny_map.toml");
  std::ofstream(path) << R"([study]
id = "tiny"
title = "a cheap map"

[[map]]
id = "m"
x = { key = "kp", values = [400, 1600] }
y = { key = "kv", values = [100, 1100] }
scheme = "ii"
dt = 1e-3
T = 0.1
metric = "ise"
)";
  return path;
}

// The loop options above are the parameter tables'; the rest are written by hand, and this keeps
// them from drifting. Every option that
// takes a value in a subcommand's --help (a type name after it: FLOAT, INT, TEXT) must be in
// that subcommand's tables, or below with the reason it is not generated.
TEST(CliMalformed, TablesCoverEveryValueOptionOfEveryCommand) {
  const std::vector<std::pair<std::string, std::string>> kNotGenerated = {
      // So that no generated line starts a full run, verify and reproduce read a data folder
      // that does not exist; the report folder's contract is tests/safe_output_test.cc's.
      {"verify", "--data"},
      {"reproduce", "--data"},
      {"reproduce", "--out"}};
  const std::vector<Command> commands = Commands("synth.csv", "log.csv", "map.toml");
  const std::regex value_option(R"(^\s+(--[A-Za-z0-9-]+)(,\S+)?\s+[A-Z]+\b)");
  int checked = 0;
  for (const Command& c : commands) {
    const std::string& sub = c.prefix.front();
    const CliRun help = RunCliInProcess({sub, "--help"});
    ASSERT_EQ(help.status, 0) << sub << ": " << help.err;
    std::istringstream lines(help.out);
    for (std::string line; std::getline(lines, line);) {
      std::smatch m;
      if (!std::regex_search(line, m, value_option)) continue;
      const std::string name = m[1];
      bool covered = false;
      for (const Command& d : commands)
        if (d.prefix.front() == sub)
          for (const Option& o : d.options) covered = covered || o.name == name;
      for (const auto& [s, o] : kNotGenerated) covered = covered || (s == sub && o == name);
      EXPECT_TRUE(covered) << sub << " " << name
                           << " takes a value but no table generates lines for it";
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);  // the parse found the options
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

// The children's environment. Under the sanitizers they skip LeakSanitizer's scan at exit,
// which with the start-up is most of a child's time there (0.12 s against 0.08 s): the process
// sample checks the process boundary and, under ASan and UBSan, memory errors and undefined
// behaviour, which stay on; the in-process shards end with one leak scan over all their lines.
std::vector<std::pair<std::string, std::string>> ChildEnvironment() {
  if (!kSanitized) return {};
  const char* set = std::getenv("ASAN_OPTIONS");
  const std::string before = set != nullptr ? set : "";
  return {{"ASAN_OPTIONS", before + (before.empty() ? "" : ":") + "detect_leaks=0"}};
}

// The generated lines and the files they name, removed at the end of the test.
class GeneratedLines {
 public:
  GeneratedLines()
      : short_log_(ShortLog()),
        synth_out_(TempPath("synth.csv")),
        tiny_map_(TinyMap()),
        lines_(Generate(Commands(synth_out_, short_log_, tiny_map_))) {}
  ~GeneratedLines() {
    for (const std::string* f : {&short_log_, &synth_out_, &tiny_map_}) std::filesystem::remove(*f);
  }
  GeneratedLines(const GeneratedLines&) = delete;
  GeneratedLines& operator=(const GeneratedLines&) = delete;
  const std::vector<Generated>& all() const { return lines_; }

 private:
  std::string short_log_, synth_out_, tiny_map_;
  std::vector<Generated> lines_;
};

// Checks every run against the contract: a failure per violation (the first 25 in full), and a
// summary line.
void ExpectContract(const std::vector<Generated>& lines, const std::vector<CliRun>& runs,
                    const std::string& where) {
  long violations = 0, exit2 = 0, results = 0, must_refuse = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    must_refuse += lines[i].must_refuse ? 1 : 0;
    const std::string v = Violation(lines[i].args, lines[i].must_refuse, runs[i]);
    if (runs[i].status == 2) ++exit2;
    if (v.empty()) {
      if (runs[i].status != 2) ++results;
      continue;
    }
    if (++violations > 25) {
      std::cout << "  also: " << v << ": " << Quoted(lines[i].args) << "\n";
      continue;
    }
    ADD_FAILURE() << where << ": " << v << ": " << Quoted(lines[i].args) << "\n  exit "
                  << runs[i].status << "\n  stderr: " << runs[i].err.substr(0, 300)
                  << "\n  stdout: " << runs[i].out.substr(0, 200);
  }
  std::cout << "malformed command lines " << where << ": " << lines.size() << " run ("
            << must_refuse << " that must be refused), " << exit2 << " refused (exit 2), "
            << results << " valid results, " << violations << " contract violations\n";
  ::testing::Test::RecordProperty("lines", static_cast<int>(lines.size()));
  ::testing::Test::RecordProperty("violations", static_cast<int>(violations));
  EXPECT_EQ(violations, 0);
}

// The in-process lines are dealt over this many test cases, which ctest runs in parallel.
constexpr int kShards = 4;

class CliMalformedShard : public ::testing::TestWithParam<int> {};

// Every generated line, in this process through cli::MainInProcess, one after another (the
// standard streams are the process's): shard k takes the lines i with i % kShards == k.
TEST_P(CliMalformedShard, EveryLineKeepsTheContractInProcess) {
  const GeneratedLines generated;
  EXPECT_GE(generated.all().size(), 2000u);
  std::vector<Generated> lines;
  for (std::size_t i = static_cast<std::size_t>(GetParam()); i < generated.all().size();
       i += kShards)
    lines.push_back(generated.all()[i]);
  std::vector<CliRun> runs;
  for (const Generated& l : lines) runs.push_back(RunCliInProcess(l.args));
  ExpectContract(lines, runs, "in process, shard " + std::to_string(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(CliMalformed, CliMalformedShard, ::testing::Range(0, kShards));

// The lines that also go through the binary: every 40th (generation order interleaves the
// commands, options and kinds of value), and for each command its first line and its valid
// base, and for each kind of value the first line given a malformed and a well-formed one.
std::vector<Generated> ProcessSample(const std::vector<Generated>& all) {
  std::vector<bool> take(all.size(), false);
  std::vector<int> seen_command;
  std::vector<std::pair<int, bool>> seen_kind;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Generated& g = all[i];
    take[i] = i % 40 == 0 || g.base;
    if (g.command >= 0 &&
        std::find(seen_command.begin(), seen_command.end(), g.command) == seen_command.end()) {
      seen_command.push_back(g.command);
      take[i] = true;
    }
    const std::pair<int, bool> kind{g.kind, g.must_refuse};
    if (g.kind >= 0 && std::find(seen_kind.begin(), seen_kind.end(), kind) == seen_kind.end()) {
      seen_kind.push_back(kind);
      take[i] = true;
    }
  }
  std::vector<Generated> sample;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (take[i]) sample.push_back(all[i]);
  return sample;
}

// The sample through the real process boundary: exit status, both streams, nothing written at
// exit.
TEST(CliMalformed, SampleKeepsTheContractThroughTheBinary) {
  const GeneratedLines generated;
  const std::vector<Generated> lines = ProcessSample(generated.all());
  EXPECT_GE(lines.size(), 100u);
  std::vector<CliRun> runs(lines.size());
  std::atomic<std::size_t> next{0};
  const auto env = ChildEnvironment();
  // Three workers: the runs are mostly process start-up, so a little overlap pays on 2 cores.
  std::vector<std::thread> workers;
  for (const char* tag : {"w0", "w1", "w2"}) {
    workers.emplace_back([&, tag] {
      const std::string t = tag;
      for (std::size_t i = next++; i < lines.size(); i = next++)
        runs[i] = RunCli(lines[i].args, t, /*timeout_seconds=*/30, env);
    });
  }
  for (std::thread& t : workers) t.join();
  ExpectContract(lines, runs, "through the binary");
}

// A workprecision result carries measured times (`median_seconds`), which no two runs share:
// the byte comparison below masks their values, and only theirs.
CliRun WithoutTimings(const Generated& g, CliRun r) {
  if (g.args.empty() || g.args.front() != "workprecision") return r;
  static const std::regex kTime(R"(("[a-z_]*seconds": )[^,\n]*)");
  r.out = std::regex_replace(r.out, kTime, "$1(a time)");
  return r;
}

std::string Difference(const char* what, const CliRun& a, const CliRun& b) {
  if (a.status != b.status)
    return std::string(what) + ": exit " + std::to_string(a.status) + " against " +
           std::to_string(b.status);
  if (a.out != b.out) return std::string(what) + ": stdout differs:\n" + a.out + "\n---\n" + b.out;
  if (a.err != b.err) return std::string(what) + ": stderr differs:\n" + a.err + "\n---\n" + b.err;
  return {};
}

// An in-process call depends on its line alone: each line of a sample (every command's first
// line, a refusal, and its valid base with --json, every 97th line and the whole lines) runs in
// process, then the whole sample again, so that each second call follows other commands, and
// once through the binary; exit status, stdout and stderr must match byte for byte.
TEST(CliMalformed, InProcessCallsMatchTheBinary) {
  const GeneratedLines generated;
  std::vector<Generated> sample;
  std::vector<int> seen_command;
  for (std::size_t i = 0; i < generated.all().size(); ++i) {
    const Generated& g = generated.all()[i];
    bool first = false;
    if (g.command >= 0 &&
        std::find(seen_command.begin(), seen_command.end(), g.command) == seen_command.end()) {
      seen_command.push_back(g.command);
      first = true;
    }
    if (first || g.command < 0 || g.base || i % 97 == 0) sample.push_back(g);
  }
  std::vector<CliRun> once, twice;
  for (const Generated& g : sample) once.push_back(WithoutTimings(g, RunCliInProcess(g.args)));
  for (const Generated& g : sample) twice.push_back(WithoutTimings(g, RunCliInProcess(g.args)));
  long refused = 0, results = 0;
  for (std::size_t i = 0; i < sample.size(); ++i) {
    const CliRun binary = WithoutTimings(
        sample[i], RunCli(sample[i].args, "binary", /*timeout_seconds=*/30, ChildEnvironment()));
    (binary.status == 2 ? refused : results) += 1;
    const std::string d = Difference("in process against the binary", once[i], binary);
    const std::string d2 = Difference("a second call in process", twice[i], once[i]);
    EXPECT_TRUE(d.empty()) << Quoted(sample[i].args) << "\n" << d;
    EXPECT_TRUE(d2.empty()) << Quoted(sample[i].args) << "\n" << d2;
  }
  std::cout << "compared " << sample.size() << " lines: " << refused << " refused, " << results
            << " results\n";
  EXPECT_GE(refused, 20);
  EXPECT_GE(results, 15);
}

// An in-process call starts from clean standard streams whatever the caller left in them: an
// error flag (which would drop the output and end in an I/O error) and a changed format.
TEST(CliMalformed, InProcessCallStartsFromCleanStreams) {
  const std::vector<std::string> line = {"poles", "--kp", "1600", "--kv", "1100", "--json"};
  const CliRun clean = RunCliInProcess(line);
  ASSERT_EQ(clean.status, 0) << clean.err;
  std::cout << std::hex << std::setprecision(2) << std::showpos;
  std::cout.setstate(std::ios_base::failbit);
  std::cerr.setstate(std::ios_base::failbit);
  const CliRun after = RunCliInProcess(line);
  const CliRun refused = RunCliInProcess({"poles", "--kp", "nan", "--json"});
  const bool out_failed = std::cout.fail(), err_failed = std::cerr.fail();
  const bool hex_kept = (std::cout.flags() & std::ios_base::hex) != 0;
  std::cout.clear();
  std::cerr.clear();
  std::cout << std::dec << std::setprecision(6) << std::noshowpos;
  EXPECT_EQ(Difference("after a failed, reformatted std::cout", after, clean), "");
  EXPECT_EQ(refused.status, 2);
  EXPECT_EQ(test_support::Lines(refused.err), 1) << refused.err;
  // The caller's streams come back as they were, error flags aside.
  EXPECT_FALSE(out_failed);
  EXPECT_FALSE(err_failed);
  EXPECT_TRUE(hex_kept);
}

}  // namespace
}  // namespace obsverify
