// Models from outside the tree: the registration functions (solvers/systems/model_registry.h), a
// model file's path on every front end that names a model, and C++ models linked with obsverify's
// main, registered with OBSVERIFY_REGISTER_MODEL (docs/cli.md, "Your own C++ models").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_run.h"
#include "solvers/systems/model_registry.h"
#include "solvers/systems/relay_model.h"
#include "studies/spec/study_file.h"
#include "studies/spec/toml_reader.h"

namespace obsverify {
namespace {

using test_support::CliRun;
using test_support::RunCli;
using test_support::RunProgram;

// A copy of the relay under another name: a well-formed model to register.
Model Renamed(std::string_view name) {
  Model m = RelayModel();
  m.name = name;
  return m;
}

bool OneErrorLine(const CliRun& r) {
  return r.err.starts_with("obsverify: error: ") && r.err.find('\n') == r.err.size() - 1;
}

TEST(RegisterModel, RefusesAnotherInterfaceVersionWithBothNumbers) {
  static const Model m = Renamed("next_version");
  std::string error;
  EXPECT_FALSE(RegisterModel(&m, kModelApiVersion + 1, &error));
  EXPECT_EQ(error, "model 'next_version' was built against model interface " +
                       std::to_string(kModelApiVersion + 1) + ", this obsverify has " +
                       std::to_string(kModelApiVersion) + ": rebuild it against this package");
  EXPECT_EQ(FindModel("next_version"), nullptr);
}

TEST(RegisterModel, RefusesATakenNameABadNameAndNoMake) {
  std::string error;
  static const Model taken = Renamed("relay");
  EXPECT_FALSE(RegisterModel(&taken, kModelApiVersion, &error));
  EXPECT_EQ(error, "model name 'relay' is taken by another model");
  static const Model path_like = Renamed("cart.toml");
  EXPECT_FALSE(RegisterModel(&path_like, kModelApiVersion, &error));
  EXPECT_NE(error.find("is not an identifier"), std::string::npos) << error;
  static Model no_make = Renamed("no_make");
  no_make.make = nullptr;
  EXPECT_FALSE(RegisterModel(&no_make, kModelApiVersion, &error));
  EXPECT_EQ(error, "model 'no_make' has no make() for its configurations");
  EXPECT_FALSE(RegisterModel(nullptr, kModelApiVersion, &error));
}

TEST(RegisterModel, AddsAModelThatResolvesByName) {
  static const Model m = Renamed("relay_copy");
  std::string error;
  ASSERT_TRUE(RegisterModel(&m, kModelApiVersion, &error)) << error;
  EXPECT_EQ(ResolveModel("relay_copy", "", &error), &m);
  EXPECT_NE(ModelNames().find("relay_copy"), std::string::npos);
  EXPECT_FALSE(RegisterModel(&m, kModelApiVersion, &error));  // the name is now taken
}

TEST(ResolveModel, TellsPathsFromNames) {
  EXPECT_TRUE(IsModelFilePath("cart.toml"));
  EXPECT_TRUE(IsModelFilePath("models/cart"));
  EXPECT_TRUE(IsModelFilePath("./x"));
  EXPECT_FALSE(IsModelFilePath("relay"));
  EXPECT_FALSE(IsModelFilePath("toml"));
  EXPECT_FALSE(IsModelFilePath(".toml_like"));
  std::string error;
  EXPECT_EQ(ResolveModel("nosuch", "", &error), nullptr);
  EXPECT_EQ(error.rfind("unknown model 'nosuch' (models: pendulum, relay", 0), 0) << error;
  // A relative path is taken from base_dir: the load error names the joined path.
  EXPECT_EQ(ResolveModel("absent_model.toml", "some/dir", &error), nullptr);
  EXPECT_EQ(error.rfind("some/dir/absent_model.toml", 0), 0) << error;
}

TEST(MissingSolverCapability, NamesTheCapabilityAndTheSolver) {
  static Model m = Renamed("no_jacobian");
  m.capabilities.jacobian = false;
  SimulationOptions o;
  o.solver = "rosenbrock4";
  EXPECT_EQ(MissingSolverCapability(m, o),
            "model 'no_jacobian' has no jacobian (needed by solver rosenbrock4)");
  o.solver = "sampled";
  EXPECT_EQ(MissingSolverCapability(m, o),
            "model 'no_jacobian' has no plant/controller split (needed by solver sampled)");
  // CVODE forms its Newton matrix from difference quotients without one.
  o.solver = "cvode-bdf";
  EXPECT_EQ(MissingSolverCapability(m, o), "");
  o.solver = "rosenbrock4";
  EXPECT_EQ(MissingSolverCapability(RelayModel(), o), "");
}

TEST(ModelFileOnTheCommandLine, ALoadErrorIsOneLineNamingThePath) {
  for (const char* command : {"simulate", "converge", "workprecision", "roundoff", "models"}) {
    const CliRun r = RunCli({command, "--model", "absent_model.toml"});
    EXPECT_EQ(r.status, 2) << command << ": " << r.err;
    EXPECT_TRUE(OneErrorLine(r)) << command << ": " << r.err;
    EXPECT_EQ(r.err.rfind("obsverify: error: absent_model.toml", 0), 0) << command << ": " << r.err;
  }
  const CliRun r = RunCli({"simulate", "--model=sub/absent_model"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("obsverify: error: sub/absent_model", 0), 0) << r.err;
}

TEST(ModelsCommand, DescribesOneModelByName) {
  const CliRun r = RunCli({"models", "--model", "relay", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["models"].size(), 1u);
  EXPECT_EQ(j["models"][0]["name"], "relay");
  const CliRun md = RunCli({"models", "--model", "relay", "--markdown"});
  ASSERT_EQ(md.status, 0) << md.err;
  EXPECT_EQ(md.out.rfind("## Model `relay`", 0), 0) << md.out;
  EXPECT_EQ(md.out.find("pendulum"), std::string::npos) << md.out;
  const CliRun bad = RunCli({"models", "--model", "nosuch"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(OneErrorLine(bad)) << bad.err;
  EXPECT_NE(bad.err.find("unknown model 'nosuch'"), std::string::npos) << bad.err;
}

// A study file's model path is relative to the study file, not to the working directory.
TEST(ModelFileInAStudy, PathIsRelativeToTheStudyFile) {
  const std::filesystem::path dir = test_support::TempDir("study");
  const std::filesystem::path study = dir / "s.toml";
  std::ofstream(study) << "[study]\nid = \"s\"\n\n[[run]]\nid = \"r\"\nmodel = "
                          "\"absent_model.toml\"\nT = 1\n";
  try {
    LoadStudy(study.string());
    FAIL() << "loaded";
  } catch (const DataFileError& e) {
    const std::string what = e.what();
    EXPECT_EQ(
        what.rfind(study.string() + ":6: [[run]]: model: " + (dir / "absent_model.toml").string(),
                   0),
        0)
        << what;
  }
}

const std::string kCartFile = OBSVERIFY_SOURCE_DIR "/examples/own_model/cart.toml";

TEST(ModelFileOnTheCommandLine, ItsRowsAreFlagsAndItRuns) {
  const CliRun models = RunCli({"models", "--model", kCartFile, "--json"});
  ASSERT_EQ(models.status, 0) << models.err;
  const nlohmann::json m = nlohmann::json::parse(models.out)["models"].at(0);
  EXPECT_EQ(m["name"], "cart");
  std::vector<std::string> params;
  for (const auto& row : m["parameters"]) params.push_back(row["name"]);
  for (const char* name : {"Fc", "kp", "x1_0", "xh2_0"})
    EXPECT_NE(std::find(params.begin(), params.end(), name), params.end()) << name;
  const auto run = [](const std::string& fc) {
    return RunCli({"simulate", "--model", kCartFile, "--Fc", fc, "--solver", "euler", "--dt",
                   "1e-3", "--T", "2", "--json"});
  };
  const CliRun a = run("0.3"), b = run("0.6");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const nlohmann::json ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["model"], "cart");
  EXPECT_EQ(jb["parameters"]["Fc"], 0.6);
  const double ise_a = ja["metrics"]["ise"].get<double>(), ise_b = jb["metrics"]["ise"];
  EXPECT_TRUE(std::isfinite(ise_a) && ise_a > 0) << a.out;
  EXPECT_NE(ise_a, ise_b);  // --Fc reached the file's parameter
  // Another model's flag is refused for the file's model, naming it.
  const CliRun k = RunCli({"simulate", "--model", kCartFile, "--d-amp", "1", "--dt", "1e-3"});
  EXPECT_EQ(k.status, 2);
  EXPECT_EQ(k.err,
            "obsverify: error: --d-amp is not a parameter of model 'cart' (see `obsverify "
            "models`)\n");
}

// --arith belongs to the pendulum; a model file names its realisation row instead.
TEST(ModelFileOnTheCommandLine, ArithPointsToTheRealisationRow) {
  const CliRun r = RunCli({"simulate", "--model", kCartFile, "--solver", "euler", "--dt", "1e-3",
                           "--T", "0.1", "--arith", "fused"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "obsverify: error: --arith is the pendulum's; model 'cart' chooses its realisation "
            "with --realisation (plain,fma)\n");
  const CliRun fma = RunCli({"simulate", "--model", kCartFile, "--solver", "euler", "--dt", "1e-3",
                             "--T", "0.1", "--realisation", "fma", "--json"});
  EXPECT_EQ(fma.status, 0) << fma.err;
  EXPECT_NE(fma.out.find("\"realisation\": \"fma\""), std::string::npos) << fma.out;
}

// A file parameter named like a solver option would take that option's value unnoticed: the
// loader refuses it.
TEST(ModelFileOnTheCommandLine, AParameterNamedLikeASolverOptionIsRefused) {
  const std::filesystem::path dir = test_support::TempDir("dt_param");
  std::ofstream(dir / "dt.toml") << R"([model]
name = "dt_param"

[parameters]
dt = { value = 2.0 }

[states]
x = { initial = 1.0 }

[equations]
x = "-dt*x"

[metrics]
ise = { integrand = "x^2" }
)";
  const std::string path = (dir / "dt.toml").string();
  const CliRun r = RunCli({"simulate", "--model", path, "--solver", "euler", "--dt", "1e-3"});
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(r.err, "obsverify: error: " + path +
                       ": parameter 'dt' clashes with the solver option dt; rename it in the "
                       "file\n");
  std::ofstream(dir / "s.toml") << "[study]\nid = \"s\"\n\n[[run]]\nid = \"r\"\nmodel = "
                                   "\"dt.toml\"\n";
  try {
    LoadStudy((dir / "s.toml").string());
    FAIL() << "loaded";
  } catch (const DataFileError& e) {
    EXPECT_NE(std::string(e.what()).find(":6: [[run]]: model: " + path +
                                         ": parameter 'dt' clashes with the solver option dt"),
              std::string::npos)
        << e.what();
  }
  // `model` is the key and flag that name the model: a row of that name is refused too.
  std::ofstream(dir / "model.toml") << R"([model]
name = "model_param"

[parameters]
model = 1.0

[states]
x = 1.0

[equations]
x = "-model*x"

[metrics]
ise = "x^2"
)";
  const std::string model_path = (dir / "model.toml").string();
  const CliRun m = RunCli({"simulate", "--model", model_path, "--solver", "euler", "--dt", "1e-3"});
  EXPECT_EQ(m.status, 2) << m.out;
  EXPECT_EQ(m.err, "obsverify: error: " + model_path +
                       ": parameter 'model' clashes with the key that names the model; rename it "
                       "in the file\n");
}

// A study beside its model file, run from another working directory.
std::filesystem::path CartStudy() {
  const std::filesystem::path dir = test_support::TempDir("cart_study");
  std::filesystem::copy_file(kCartFile, dir / "cart.toml");
  std::ofstream(dir / "cart_study.toml") << R"([study]
id = "cart"

[defaults]
model = "cart.toml"
solver = "euler"
T = 1

[[run]]
id = "r"
dt = 1e-3
Fc = 0.4
roundoff = true

[[convergence]]
id = "h"
dts = [4e-3, 2e-3, 1e-3]

[[map]]
id = "gains"
x = { key = "kp", values = [20, 25] }
y = { key = "kd", values = [8, 10] }
metric = "ise"
dt = 2e-3
)";
  return dir / "cart_study.toml";
}

TEST(ModelFileInAStudy, RunsEveryEntryKindOnTheFile) {
  const CliRun r = RunCli({"study", CartStudy().string(), "--json", "--no-progress"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const std::string text = j.dump();
  EXPECT_NE(text.find("\"model\":\"cart\""), std::string::npos) << text.substr(0, 2000);
  EXPECT_EQ(text.find("\"status\":\"failed\""), std::string::npos) << text.substr(0, 2000);
  EXPECT_NE(text.find("\"status\":\"ok\""), std::string::npos);
}

#ifdef OBSVERIFY_MPIEXEC
// Under mpirun every rank reads the same study file, so loads the model file by the same path;
// the ranks' output is the threaded run's, byte for byte.
TEST(ModelFileInAStudy, MpiRanksLoadTheSameFileAndAgreeWithThreads) {
  const std::string study = CartStudy().string();
  const CliRun threads = RunCli({"study", study, "--json", "--no-progress", "--threads", "2"});
  ASSERT_EQ(threads.status, 0) << threads.err;
  const CliRun mpi =
      RunProgram({OBSVERIFY_MPIEXEC, "--oversubscribe", "--allow-run-as-root", "-n", "2",
                  OBSVERIFY_BINARY, "study", study, "--json", "--no-progress", "--threads", "1"},
                 "mpi");
  ASSERT_EQ(mpi.status, 0) << mpi.err;
  EXPECT_EQ(mpi.out, threads.out);
}
#endif

TEST(UserModelCli, ARegisteredCppModelRunsOnTheWholeCommandLine) {
  const CliRun list = RunProgram({OBSVERIFY_USER_MODEL_CLI, "models"}, "list");
  ASSERT_EQ(list.status, 0) << list.err;
  EXPECT_NE(list.out.find("decay: x' = -a x"), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("relay: "), std::string::npos) << list.out;
  const CliRun run = RunProgram({OBSVERIFY_USER_MODEL_CLI, "simulate", "--model", "decay", "--a",
                                 "2", "--solver", "rk4", "--dt", "1e-3", "--T", "1", "--json"},
                                "run");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  // int_0^1 exp(-4 t) dt = (1 - exp(-4)) / 4, taken by the trapezoid rule on the grid: its
  // leading error h^2 / 12 (f'(1) - f'(0)) with f = exp(-4 t) is 3.3e-7 at h = 1e-3, and the
  // rest (RK4's states, the next term of the rule) stays below 1e-9.
  const double h = 1e-3, exact = (1 - std::exp(-4.0)) / 4;
  const double trapezoid = exact + h * h / 12 * (-4 * std::exp(-4.0) + 4);
  EXPECT_NEAR(j["metrics"]["ise"].get<double>(), trapezoid, 1e-9) << run.out;
}

TEST(UserModelCli, AMissingCapabilityIsOneLineNamingIt) {
  const CliRun r = RunProgram(
      {OBSVERIFY_USER_MODEL_CLI, "simulate", "--model", "decay", "--solver", "rosenbrock4"}, "rb4");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "obsverify: error: model 'decay' has no jacobian (needed by solver rosenbrock4)\n");
}

TEST(UserModelCli, AWrongVersionRegistrationStopsEveryCommand) {
  for (const char* command : {"models", "simulate"}) {
    const CliRun r = RunProgram({OBSVERIFY_WRONG_VERSION_CLI, command}, command);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "obsverify: error: model 'wrong_version' was built against model interface " +
                         std::to_string(kModelApiVersion + 1) + ", this obsverify has " +
                         std::to_string(kModelApiVersion) + ": rebuild it against this package\n");
  }
}

// The cart project of examples/own_model by the model-file route, straight from the tree: its
// claims get the verdicts its claims file expects (one misprint differs, one round-off artefact
// is a realisation), and `reproduce` on its folder writes its own report.
TEST(CartProject, ModelFileRouteGetsTheExpectedVerdicts) {
  const std::string project = std::string(OBSVERIFY_SOURCE_DIR) + "/examples/own_model";
  const CliRun r = RunCli(
      {"verify", "--claims", project + "/claims.toml", "--json", "--strict", "--no-progress"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::map<std::string, std::string> verdicts;
  for (const auto& c : j["claims"]) verdicts[c["id"]] = c["verdict"];
  const std::map<std::string, std::string> expected = {
      {"cart.reference_ise", "reproduced"}, {"cart.reference_ise_e2", "reproduced"},
      {"cart.euler_ise", "reproduced"},     {"cart.euler_isc", "differs"},
      {"cart.euler_ise_e2", "realisation"}, {"cart.ladder_finest", "reproduced"},
      {"cart.ladder_order", "reproduced"},  {"cart.gains_min", "reproduced"}};
  EXPECT_EQ(verdicts, expected);
  EXPECT_EQ(j["summary"]["unexpected"], 0);

  const std::filesystem::path out = test_support::TempDir("cart_report") / "report";
  const CliRun rep =
      RunCli({"reproduce", "--data", project, "--out", out.string(), "--no-progress"});
  ASSERT_EQ(rep.status, 0) << rep.err;
  for (const char* f : {"report.html", "report.md", "plots/map_cart_gains.svg",
                        "tables/map_cart_gains.csv", "tables/claims.csv"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  std::ifstream md(out / "report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("## Cart with Coulomb friction"), std::string::npos);
  EXPECT_NE(text.find("cart.euler_ise_e2"), std::string::npos);
}

}  // namespace
}  // namespace obsverify
