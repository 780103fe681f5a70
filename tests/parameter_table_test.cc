// The parameter table's generic front ends (command line, study-file keys, result JSON, docs)
// on a small test model, independent of the registered ones.
#include "models/parameter_table.h"

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <array>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "cli/cli_util.h"
#include "cli/parameter_options.h"
#include "models/parameter_docs.h"
#include "reports/parameter_json.h"
#include "solvers/model_registry.h"
#include "solvers/table_model_config.h"
#include "studies/spec/parameter_keys.h"
#include "studies/spec/toml_reader.h"
#include "tests/cli_run.h"

namespace obsverify {
namespace {

struct ToyConfig {
  std::string scheme = "plain";
  double gain = 1;
  double width = 0.5;  // scheme "layer" only
  double count = 3;
  double loud = 0;
  std::array<double, 2> start = {0, 1};
  double need = std::nan("");
};

constexpr ParameterRow kScheme{.name = "scheme",
                               .key = "scheme",
                               .flag = "scheme",
                               .type = ParameterType::kChoice,
                               .default_text = "plain",
                               .help = "Scheme",
                               .choices = "plain,layer"};

const Parameter<ToyConfig> kToyTable[] = {
    {.row = kScheme,
     .get_text = [](const ToyConfig& c) { return c.scheme; },
     .set_text =
         [](ToyConfig& c, std::string_view w) {
           if (!AppliesTo({.schemes = "plain,layer"}, w)) return false;
           c.scheme = std::string(w);
           return true;
         }},
    {.row = {.name = "gain",
             .key = "gain",
             .flag = "gain",
             .default_text = "1",
             .unit = "1/s",
             .help = "Gain of the toy",
             .axis = true,
             .positive = true},
     .get = [](const ToyConfig& c) { return c.gain; },
     .set = [](ToyConfig& c, double v) { c.gain = v; }},
    {.row = {.name = "width",
             .key = "width",
             .flag = "width",
             .default_text = "0.5",
             .help = "Layer width",
             .schemes = "layer",
             .min = 0,
             .max = 2},
     .get = [](const ToyConfig& c) { return c.width; },
     .set = [](ToyConfig& c, double v) { c.width = v; }},
    {.row = {.name = "count",
             .key = "count",
             .flag = "count",
             .type = ParameterType::kInteger,
             .default_text = "3",
             .help = "How many | times",
             .min = 0},
     .get = [](const ToyConfig& c) { return c.count; },
     .set = [](ToyConfig& c, double v) { c.count = v; }},
    {.row = {.name = "loud",
             .key = "loud",
             .flag = "loud",
             .type = ParameterType::kBool,
             .default_text = "false",
             .help = "Whether it is loud"},
     .get = [](const ToyConfig& c) { return c.loud; },
     .set = [](ToyConfig& c, double v) { c.loud = v; }},
    {.row = {.name = "x_start",
             .key = "start",
             .flag = "x-start",
             .type = ParameterType::kPair,
             .default_text = "0,1",
             .help = "Start"},
     .get_pair = [](const ToyConfig& c) { return c.start; },
     .set_pair = [](ToyConfig& c, std::array<double, 2> v) { c.start = v; }},
    {.row = {.name = "need", .key = "need", .flag = "need", .help = "Needed", .required = true},
     .get = [](const ToyConfig& c) { return c.need; },
     .set = [](ToyConfig& c, double v) { c.need = v; }},
};

const Model& ToyModel();

std::unique_ptr<ModelConfig> MakeToy() {
  ModelFunctions<ToyConfig> f;
  f.simulate = [](const ToyConfig&, const TimedKick&, const SimulationOptions&,
                  const ModelRecording*) { return ModelRunResult{}; };
  return std::make_unique<TableModelConfig<ToyConfig>>(&ToyModel(), kToyTable, f);
}

const Model& ToyModel() {
  static const Model model = [] {
    Model m;
    m.name = "toy";
    m.description = "a test model";
    m.parameters = RowsOf<ToyConfig>(kToyTable);
    m.schemes = {"plain", "layer"};
    m.make = MakeToy;
    return m;
  }();
  return model;
}

// A second table with another flag, for a command that takes two tables.
struct OtherConfig {
  double step = 0.1;
};
const Parameter<OtherConfig> kOtherTable[] = {
    {.row = {.name = "step", .key = "step", .flag = "step", .help = "Step", .positive = true},
     .get = [](const OtherConfig& c) { return c.step; },
     .set = [](OtherConfig& c, double v) { c.step = v; }},
};
const Model& OtherModel() {
  static const Model model = [] {
    Model m;
    m.name = "other";
    m.parameters = RowsOf<OtherConfig>(kOtherTable);
    return m;
  }();
  return model;
}

const ToyConfig& Toy(const ModelConfig& c) {
  return dynamic_cast<const TableModelConfig<ToyConfig>&>(c).config();
}

// Parses `argv` through the options of the toy table and applies them to a fresh config.
std::unique_ptr<ModelConfig> FromCommandLine(std::vector<std::string> argv, cli::Notes* notes) {
  CLI::App app;
  cli::ParameterArgs args;
  cli::AddParameterOptions(&app, ToyModel().parameters, &args);
  cli::MakeStrict(&app);
  std::reverse(argv.begin(), argv.end());
  app.parse(argv);
  std::unique_ptr<ModelConfig> c = ToyModel().make();
  cli::ApplyParameterArgs(args, c.get(), notes);
  return c;
}

std::string UsageMessage(std::vector<std::string> argv) {
  cli::Notes notes;
  try {
    FromCommandLine(std::move(argv), &notes);
  } catch (const cli::UsageError& e) {
    return e.what();
  } catch (const CLI::ParseError& e) {
    return std::string("parse: ") + e.what();
  }
  return "";
}

TEST(ParameterOptions, EveryTypeReachesTheConfig) {
  cli::Notes notes;
  const auto c = FromCommandLine({"--scheme", "layer", "--gain", "2.5", "--width", "1.5", "--count",
                                  "7", "--loud", "true", "--x-start", "-1,2", "--need", "4"},
                                 &notes);
  const ToyConfig& t = Toy(*c);
  EXPECT_EQ(t.scheme, "layer");
  EXPECT_EQ(t.gain, 2.5);
  EXPECT_EQ(t.width, 1.5);
  EXPECT_EQ(t.count, 7);
  EXPECT_EQ(t.loud, 1);
  EXPECT_EQ(t.start, (std::array<double, 2>{-1, 2}));
  EXPECT_EQ(t.need, 4);
  EXPECT_TRUE(notes.empty());
}

TEST(ParameterOptions, DefaultsStayWhenNotGiven) {
  cli::Notes notes;
  const auto c = FromCommandLine({"--need", "1"}, &notes);
  EXPECT_EQ(Toy(*c).gain, 1);
  EXPECT_EQ(Toy(*c).start, (std::array<double, 2>{0, 1}));
  EXPECT_EQ(c->scheme(), "plain");
}

TEST(ParameterOptions, ARowOfAnotherSchemeIsNotedAndNotSet) {
  cli::Notes notes;
  const auto c = FromCommandLine({"--width", "1", "--need", "1"}, &notes);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0], "--width is used by --scheme layer only");
  EXPECT_EQ(Toy(*c).width, 0.5);
  // Parsed all the same: a malformed value is an error whatever the scheme.
  EXPECT_EQ(UsageMessage({"--width", "abc", "--need", "1"}),
            "--width: 'abc' is not a finite number");
}

TEST(ParameterOptions, RefusalsNameTheFlag) {
  EXPECT_EQ(UsageMessage({"--gain", "2"}), "--need is required");
  EXPECT_EQ(UsageMessage({"--need", "1", "--gain", "-1"}), "--gain = -1: must be > 0");
  EXPECT_EQ(UsageMessage({"--need", "1", "--scheme", "layer", "--width", "3"}),
            "--width = 3: must be <= 2");
  EXPECT_EQ(UsageMessage({"--need", "1", "--scheme", "odd"}),
            "--scheme: unknown scheme 'odd' (plain, layer)");
  EXPECT_EQ(UsageMessage({"--need", "1", "--count", "1.5"}),
            "parse: --count: '1.5' is not a non-negative integer");
  EXPECT_EQ(UsageMessage({"--need", "1", "--loud", "yes"}), "--loud: 'yes' is not true or false");
  EXPECT_EQ(UsageMessage({"--need", "1", "--x-start", "1"}),
            "--x-start expects 2 comma-separated numbers, got 1: '1'");
  EXPECT_EQ(UsageMessage({"--need", "1", "--x-start", "1,nan"}),
            "--x-start: 'nan' is not a finite number");
  EXPECT_EQ(UsageMessage({"--need", "--gain"}),
            "parse: --need: missing value (got the option '--gain')");
}

TEST(ParameterOptions, HelpComesFromTheRow) {
  CLI::App app;
  cli::ParameterArgs args;
  cli::AddParameterOptions(&app, ToyModel().parameters, &args);
  const std::string help = app.help();
  EXPECT_NE(help.find("--gain NUMBER"), std::string::npos) << help;
  EXPECT_NE(help.find("Gain of the toy (1/s) [1]"), std::string::npos) << help;
  EXPECT_NE(help.find("Layer width (layer only) [0.5]"), std::string::npos) << help;
  EXPECT_NE(help.find("Scheme: plain, layer [plain]"), std::string::npos) << help;
  EXPECT_NE(help.find("--x-start PAIR"), std::string::npos) << help;
}

TEST(ParameterOptions, TwoTablesRegisterTheUnionAndEachTakesItsOwn) {
  CLI::App app;
  cli::ParameterArgs args;
  cli::AddParameterOptions(&app, ToyModel().parameters, &args);
  cli::AddParameterOptions(&app, OtherModel().parameters, &args);
  // Registering a table again adds no option (CLI11 would throw on a duplicate).
  EXPECT_NO_THROW(cli::AddParameterOptions(&app, ToyModel().parameters, &args));
  app.parse(std::vector<std::string>{"0.25", "--step", "3", "--gain"});
  ASSERT_TRUE(args.Given("step"));
  std::unique_ptr<ModelConfig> toy = ToyModel().make();
  TableModelConfig<OtherConfig> other(&OtherModel(), kOtherTable, {});
  ModelConfig* const both[] = {toy.get(), &other};
  args.by_flag["need"] = "1";
  cli::Notes notes;
  cli::ApplyParameterArgs(args, both, &notes);
  EXPECT_EQ(Toy(*toy).gain, 3);
  EXPECT_EQ(other.config().step, 0.25);
  // Alone, the toy refuses the other table's flag.
  try {
    cli::ApplyParameterArgs(args, toy.get(), &notes);
    ADD_FAILURE() << "accepted --step";
  } catch (const cli::UsageError& e) {
    EXPECT_STREQ(e.what(), "--step is not a parameter of model 'toy' (see `obsverify models`)");
  }
}

std::string WriteToml(const std::string& name, const std::string& text) {
  const std::string path = test_support::TempPath(name);
  std::ofstream(path) << text;
  return path;
}

std::string KeyError(const std::string& text) {
  const TomlReader r(WriteToml("keys.toml", text));
  std::unique_ptr<ModelConfig> c = ToyModel().make();
  try {
    ApplyParameterKeys(r, r.root(), "[config]", c.get());
  } catch (const DataFileError& e) {
    const std::string what = e.what();
    return what.substr(what.find(".toml:") + 5);
  }
  return "";
}

TEST(ParameterKeys, EveryTypeReachesTheConfig) {
  const TomlReader r(WriteToml("keys.toml",
                               "scheme = \"layer\"\ngain = 2\nwidth = 0.25\ncount = 4\n"
                               "loud = true\nstart = [3, 4.5]\nother = 1\n"));
  std::unique_ptr<ModelConfig> c = ToyModel().make();
  ApplyParameterKeys(r, r.root(), "[config]", c.get());
  const ToyConfig& t = Toy(*c);
  EXPECT_EQ(t.scheme, "layer");
  EXPECT_EQ(t.gain, 2);
  EXPECT_EQ(t.width, 0.25);
  EXPECT_EQ(t.count, 4);
  EXPECT_EQ(t.loud, 1);
  EXPECT_EQ(t.start, (std::array<double, 2>{3, 4.5}));
  EXPECT_TRUE(IsParameterKey(ToyModel(), "start"));
  EXPECT_FALSE(IsParameterKey(ToyModel(), "x_start"));  // the key, not the name
  EXPECT_FALSE(IsParameterKey(ToyModel(), "other"));
}

TEST(ParameterKeys, ErrorsNameTheLineAndKey) {
  EXPECT_EQ(KeyError("gain = 1\n\ngain_typo = 2\nwidth = \"wide\"\n"),
            ":4: [config]: 'width' must be a number");
  EXPECT_EQ(KeyError("gain = -2\n"), ":1: [config]: gain = -2: must be > 0");
  EXPECT_EQ(KeyError("\ncount = 1.5\n"), ":2: [config]: 'count' must be an integer");
  EXPECT_EQ(KeyError("count = -1\n"), ":1: [config]: count = -1: must be >= 0");
  EXPECT_EQ(KeyError("start = [1]\n"), ":1: [config]: 'start' must be two finite numbers [a, b]");
  EXPECT_EQ(KeyError("scheme = \"odd\"\n"),
            ":1: [config]: 'scheme': unknown scheme 'odd' (plain, layer)");
  EXPECT_EQ(KeyError("loud = 1\n"), ":1: [config]: 'loud' must be true or false");
}

TEST(ParameterJson, RowsOfTheSchemeByName) {
  std::unique_ptr<ModelConfig> c = ToyModel().make();
  c->SetReal(c->model().ParameterIndex("need"), 2);
  const nlohmann::json plain = reports::ParametersJson(*c);
  EXPECT_EQ(
      plain.dump(),
      R"({"count":3,"gain":1.0,"loud":false,"need":2.0,"scheme":"plain","x_start":[0.0,1.0]})");
  ASSERT_TRUE(c->SetText(0, "layer"));
  c->SetReal(c->model().ParameterIndex("need"), std::nan(""));
  const nlohmann::json layer = reports::ParametersJson(*c);
  EXPECT_EQ(layer["width"], 0.5);
  EXPECT_TRUE(layer["need"].is_null());
}

TEST(ParameterDocs, OneMarkdownLinePerRow) {
  EXPECT_EQ(ParameterTableMarkdown(ToyModel().parameters),
            "| name | key | flag | type | default | unit | schemes | axis | meaning |\n"
            "|---|---|---|---|---|---|---|---|---|\n"
            "| `scheme` | `scheme` | `--scheme` | choice: plain, layer | plain |  | all |  | "
            "Scheme |\n"
            "| `gain` | `gain` | `--gain` | real | 1 | 1/s | all | yes | Gain of the toy |\n"
            "| `width` | `width` | `--width` | real | 0.5 |  | layer |  | Layer width |\n"
            "| `count` | `count` | `--count` | integer | 3 |  | all |  | How many \\| times |\n"
            "| `loud` | `loud` | `--loud` | bool | false |  | all |  | Whether it is loud |\n"
            "| `x_start` | `start` | `--x-start` | pair | 0,1 |  | all |  | Start |\n"
            "| `need` | `need` | `--need` | real | required |  | all |  | Needed |\n");
}

}  // namespace
}  // namespace obsverify
