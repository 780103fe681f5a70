// The parameter table and its front ends (command line, study-file keys, result JSON, docs), on a
// small test model and on the registered pendulum model.

#include "models/parameter_table.h"

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "api/loop_run.h"
#include "api/parameter_args.h"
#include "cli/cli_util.h"
#include "cli/parameter_options.h"
#include "models/loop_parameters.h"
#include "models/parameter_docs.h"
#include "reports/parameter_document.h"
#include "reports/parameter_json.h"
#include "reports/result_json.h"
#include "solvers/loop/simulate.h"
#include "solvers/option_parameters.h"
#include "solvers/solver_registry.h"
#include "solvers/systems/model_registry.h"
#include "solvers/systems/pendulum_model.h"
#include "solvers/systems/table_model_config.h"
#include "studies/map.h"
#include "studies/spec/parameter_keys.h"
#include "studies/spec/roundoff_parameters.h"
#include "studies/spec/study_config.h"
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

// The bits of a double: NaN == NaN, and 0 != -0.
std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

TEST(PendulumModel, IsRegisteredFirstAsTheDefault) {
  ASSERT_FALSE(Models().empty());
  EXPECT_EQ(Models().front(), &PendulumModel());
  EXPECT_EQ(&DefaultModel(), &PendulumModel());
  EXPECT_EQ(FindModel("pendulum"), &PendulumModel());
  EXPECT_EQ(PendulumModel().schemes.front(), "sta-sign");
  EXPECT_EQ(PendulumModel().make()->scheme(), "sta-sign");
  EXPECT_EQ(PendulumModel().MetricIndex("u_tv"), 5);
  EXPECT_FALSE(PendulumModel().states[PendulumModel().StateIndex("x1")].kickable);
}

TEST(PendulumModel, RowsReadAndWriteTheLoopConfig) {
  std::unique_ptr<ModelConfig> c = PendulumModel().make();
  const Model& m = c->model();
  c->SetReal(m.ParameterIndex("nu"), 7);
  c->SetReal(m.ParameterIndex("xh2-0"), 0.5);  // by flag
  c->SetPair(m.ParameterIndex("gamma"), {0.1, 2});
  ASSERT_TRUE(c->SetText(m.ParameterIndex("scheme"), "sta-bl"));
  EXPECT_FALSE(c->SetText(m.ParameterIndex("scheme"), "smc"));
  const LoopConfig& loop = LoopOf(*c);
  EXPECT_EQ(loop.nu, 7);
  EXPECT_EQ(loop.xh2_0, 0.5);
  EXPECT_EQ(loop.gamma, (std::array<double, 2>{0.1, 2}));
  EXPECT_EQ(loop.scheme, Scheme::kStaBoundaryLayer);
  // The prior reads as the effective one until it is set.
  EXPECT_EQ(c->GetPair(m.ParameterIndex("prior")), LoopConfig{}.EffectivePrior());
  // The rig's plant brings its reference.
  ASSERT_TRUE(c->SetText(m.ParameterIndex("plant"), "rig"));
  EXPECT_EQ(c->GetText(m.ParameterIndex("plant")), "rig");
  EXPECT_EQ(c->GetText(m.ParameterIndex("reference")), "multisine");
  for (const Parameter<LoopConfig>& p : LoopParameters())
    EXPECT_TRUE(p.row.type != ParameterType::kReal || p.get != nullptr) << p.row.name;
}

// Simulating through the registry is Simulate(), bit for bit.
void ExpectSameRun(const std::string& scheme) {
  SCOPED_TRACE(scheme);
  std::unique_ptr<ModelConfig> c = PendulumModel().make();
  const Model& m = c->model();
  ASSERT_TRUE(c->SetText(m.ParameterIndex("scheme"), scheme));
  c->SetReal(m.ParameterIndex("kp"), 1600);
  c->SetReal(m.ParameterIndex("kv"), 1100);
  SimulationOptions o;
  o.dt = 1e-3;
  o.T = 2;
  o.t_from = 0.5;
  const ModelRunResult a = c->Simulate(o);
  const SimulationResult b = Simulate(LoopOf(*c), o);
  ASSERT_TRUE(b.ok()) << b.message;
  ASSERT_EQ(a.status, b.status);
  const double expected[] = {b.metrics.ise, b.metrics.itae, b.metrics.isc,
                             b.path.eo_sup, b.path.e2_sup,  b.path.u_tv};
  ASSERT_EQ(a.metrics.size(), std::size(expected));
  for (std::size_t i = 0; i < a.metrics.size(); ++i)
    EXPECT_EQ(Bits(a.metrics[i]), Bits(expected[i])) << m.metrics[i].name;
  EXPECT_EQ(a.stats.steps, b.stats.steps);
  EXPECT_EQ(a.on_invariant, b.path.on_invariant);
  EXPECT_EQ(Bits(a.departed_at), Bits(b.path.departed_at));
  EXPECT_EQ(Bits(a.t_end), Bits(b.t_end));
}

TEST(PendulumModel, RunsAreSimulateBitForBit) {
  ExpectSameRun("sta-sign");
  ExpectSameRun("sta-bl");
  ExpectSameRun("ii");
}

TEST(PendulumModel, KicksAndRecordingsAreInTheModelsStates) {
  std::unique_ptr<ModelConfig> c = PendulumModel().make();
  SimulationOptions o;
  o.dt = 1e-3;
  o.T = 0.1;
  TimedKick kick = KickAt(0.05, PendulumModel().StateIndex("xh2"), 0, 1);
  c->SetKick(kick);
  int samples = 0;
  bool off = false;
  ModelRecording rec;
  rec.sink = [&](const ModelSample& s) {
    ++samples;
    EXPECT_EQ(s.x.size(), 4u);
    ASSERT_EQ(s.outputs.size(), 3u);
    off = off || s.outputs[2] != 0 || s.x[3] != s.x[1];
  };
  const ModelRunResult r = c->Simulate(o, &rec);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(samples, 101);
  EXPECT_TRUE(off);  // the kick moved xh2 off x2
  EXPECT_FALSE(r.on_invariant);
  // x1 is not kickable; the I&I loop has no xh2.
  c->SetKick(KickAt(0.05, PendulumModel().StateIndex("x1"), 0, 1));
  EXPECT_FALSE(c->Simulate(o).ok());
  ASSERT_TRUE(c->SetText(0, "ii"));
  c->SetKick(kick);
  const ModelRunResult ii = c->Simulate(o);
  EXPECT_FALSE(ii.ok());
  EXPECT_EQ(ii.message, "kick: state xh2 is an STA observer state; --scheme ii has none");
}

TEST(PendulumModel, ValidationNamesTheRowsKeys) {
  std::unique_ptr<ModelConfig> c = PendulumModel().make();
  c->SetReal(c->model().ParameterIndex("L"), -1);
  std::string error;
  EXPECT_FALSE(c->IsValid(&error));
  EXPECT_EQ(error, "L = -1: must be > 0");
}

TEST(OptionParameters, TheChoicesAreTheRegistries) {
  std::string solvers;
  for (const SolverInfo& s : Solvers())
    solvers += (solvers.empty() ? "" : ",") + std::string(s.name);
  EXPECT_EQ(FindParameter(OptionParameters(), "solver")->row.choices, solvers);
  std::string arith = ArithmeticNames();
  std::erase(arith, ' ');
  EXPECT_EQ(FindParameter(OptionParameters(), "arith")->row.choices, arith);
  std::string advance = AdvanceSolverNames();
  std::erase(advance, ' ');
  EXPECT_EQ(FindParameter(OptionParameters(), "plant_solver")->row.choices, advance);
}

TEST(OptionParameters, TheCommandLineSetsTheOptionsBesideTheModel) {
  CLI::App app;
  cli::ParameterArgs args;
  cli::AddParameterOptions(&app, PendulumModel().parameters, &args);
  cli::AddParameterOptions(&app, OptionsTable().parameters, &args);
  app.parse(std::vector<std::string>{"2", "--T", "cvode-bdf", "--solver", "1100", "--kv", "1600",
                                     "--kp", "sta-bl", "--scheme", "7", "--max-steps"});
  std::unique_ptr<ModelConfig> loop = PendulumModel().make();
  std::unique_ptr<ModelConfig> options = OptionsTable().make();
  ModelConfig* const both[] = {loop.get(), options.get()};
  cli::Notes notes;
  cli::ApplyParameterArgs(args, both, &notes);
  EXPECT_EQ(OptionsOf(*options).solver, "cvode-bdf");
  EXPECT_EQ(OptionsOf(*options).T, 2);
  EXPECT_EQ(OptionsOf(*options).max_steps, 7);
  EXPECT_EQ(LoopOf(*loop).scheme, Scheme::kStaBoundaryLayer);
  EXPECT_EQ(LoopOf(*loop).gains.kp, 1600);
}

TEST(RoundoffParameters, TheKeysReachTheSpec) {
  const TomlReader r(WriteToml("roundoff.toml", "roundoff = false\nroundoff_departures = 4\n"));
  std::unique_ptr<ModelConfig> c = RoundoffTable().make();
  ApplyParameterKeys(r, r.root(), "[defaults]", c.get());
  EXPECT_EQ(RoundoffOf(*c).enabled, std::optional<bool>(false));
  EXPECT_EQ(RoundoffOf(*c).departure_points, 4);
  EXPECT_EQ(RoundoffOf(*c).scale, 1);
  EXPECT_EQ(KeyError("a = 1\n"), "");
}

// docs/parameters.md is the generated text; on a mismatch the expected text is printed, to be
// pasted into the file.
TEST(ParameterDocs, TheFileIsTheGeneratedText) {
  std::ifstream in(std::string(OBSVERIFY_SOURCE_DIR) + "/docs/parameters.md");
  std::stringstream file;
  file << in.rdbuf();
  const std::string expected = reports::ParametersDocument();
  EXPECT_EQ(file.str(), expected) << "docs/parameters.md should read:\n"
                                  << expected << "(end of docs/parameters.md)";
}

// --- the pendulum's front ends, from the tables -------------------------------------------

TEST(LoopFrontEnds, TheMapAxesAreTheAxisRows) {
  std::vector<std::string> axes;
  for (const ParameterRow& row : api::LoopRows())
    if (row.axis) axes.emplace_back(row.key);
  const std::span<const std::string_view> map = MapParameters();
  EXPECT_EQ(map.size(), axes.size());
  for (const std::string& key : axes) {
    EXPECT_NE(std::find(map.begin(), map.end(), key), map.end()) << key;
    LoopConfig c;
    SimulationOptions o;
    ASSERT_TRUE(SetMapParameter(key, 0.125, &c, &o)) << key;
    const auto* loop = FindParameter(LoopParameters(), key);
    const auto* option = FindParameter(OptionParameters(), key);
    EXPECT_EQ(loop != nullptr ? loop->get(c) : option->get(o), 0.125) << key;
  }
  LoopConfig c;
  SimulationOptions o;
  EXPECT_FALSE(SetMapParameter("prior", 1, &c, &o));  // a pair is no axis
}

TEST(LoopFrontEnds, EveryKeyedRowIsAStudyKey) {
  const std::span<const std::string_view> keys = StudyConfigKeys();
  for (const Model* m : {&PendulumModel(), &OptionsTable(), &RoundoffTable()})
    for (const ParameterRow& row : m->parameters)
      EXPECT_EQ(std::find(keys.begin(), keys.end(), row.key) != keys.end(), !row.key.empty())
          << row.name;
}

TEST(LoopFrontEnds, ConfigJsonHoldsTheRowsOfTheScheme) {
  for (const char* scheme : {"sta-sign", "sta-bl", "ii"}) {
    LoopConfig c;
    c.scheme = *ParseScheme(scheme);
    c.layer_h = 1e-3;
    SimulationOptions o;
    o.dt = 1e-3;
    const nlohmann::json j = reports::ConfigJson(c, o);
    for (const ParameterRow& row : api::LoopRows()) {
      // Not in a result's JSON: the plant, the step limit, the tolerances of a fixed-step solver,
      // the sampled plant's solver, an unset sup window; the window start is "from".
      if (row.name == "plant" || row.name == "max_steps" || row.name == "rtol" ||
          row.name == "atol" || row.name == "plant_solver" || row.name == "sup_from")
        continue;
      const std::string name = row.name == "t_from" ? "from" : std::string(row.name);
      EXPECT_EQ(j.contains(name), AppliesTo(row, scheme)) << scheme << " " << name;
    }
  }
}

TEST(LoopFrontEnds, BuildLoopKeepsTheRulesAcrossRows) {
  api::ParameterArgs args;
  args.by_flag = {{"scheme", "ii"}, {"kp", "1600"},
                  {"kv", "1100"},   {"dt", "1e-3"},
                  {"L", "3"},       {"prior", "1,2"},
                  {"eo-0", "1e-9"}, {"rtol", "1e-3"},
                  {"T", "1"},       {"plant-solver", "dopri5"}};
  api::Notes notes;
  const auto [c, o] = api::BuildLoop(args, &notes);
  EXPECT_EQ(c.scheme, Scheme::kIi);
  EXPECT_EQ(o.T, 1);
  EXPECT_EQ(notes, (api::Notes{"--L is used by the STA schemes only",
                               "--prior is used by the STA schemes only (the I&I start is --thh-0)",
                               "--eo-0 is used by the STA schemes only",
                               "--plant-solver is used by --solver sampled only",
                               "--rtol/--atol are used by the adaptive solvers and sampled only"}));
  args.by_flag = {{"scheme", "sta-sign"}, {"kp", "1600"}, {"kv", "1100"}, {"dt", "1e-3"}};
  try {
    api::BuildLoop(args, &notes);
    ADD_FAILURE() << "an STA scheme without --L";
  } catch (const api::UsageError& e) {
    EXPECT_STREQ(e.what(), "--L is required for --scheme sta-sign");
  }
  args.by_flag["L"] = "15";
  args.by_flag["T"] = "0.0015";
  try {
    api::BuildLoop(args, &notes);
    ADD_FAILURE() << "T off the grid";
  } catch (const api::UsageError& e) {
    EXPECT_STREQ(e.what(), "--T = 0.0015: must be a whole number of steps --dt = 0.001");
  }
}

// The two front ends share api/, and neither includes the other.
TEST(Layers, ThePythonModuleIncludesNoCommandLineHeader) {
  std::ifstream module(std::string(OBSVERIFY_SOURCE_DIR) + "/python/module.cc");
  std::ifstream build(std::string(OBSVERIFY_SOURCE_DIR) + "/python/CMakeLists.txt");
  std::stringstream m, b;
  m << module.rdbuf();
  b << build.rdbuf();
  ASSERT_FALSE(m.str().empty());
  EXPECT_EQ(m.str().find("#include \"cli/"), std::string::npos);
  EXPECT_EQ(b.str().find("obsverify_cli_lib"), std::string::npos);
  EXPECT_NE(b.str().find("obsverify_api"), std::string::npos);
}

}  // namespace
}  // namespace obsverify
