// A model file as a Model on every solver (solvers/systems/file_model.h, docs/model_files.md
// "Running a model file"): the relay and the cart as files against their C++ versions, the
// forward-mode Jacobian, rosenbrock4 on a smooth file, the fma realisation, the refusals, the
// per-path cache and the realisation members of a round-off ensemble.
#include "solvers/systems/file_model.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "examples/own_model/cart_loop.h"
#include "solvers/integrators/simulate_system.h"
#include "solvers/systems/file_system.h"
#include "studies/model_roundoff.h"

namespace obsverify {
namespace {

const std::string kSource = OBSVERIFY_SOURCE_DIR;
const std::string kRelayFile = kSource + "/tests/data/models/relay.toml";
const std::string kCartFile = kSource + "/examples/own_model/cart.toml";

// A smooth damped, forced oscillator: no switch site, so every solver takes it. Its gains are
// not powers of two, so that a fused product rounds differently from a separate one.
constexpr const char* kOscillator = R"toml(
[model]
name = "oscillator"
description = "a damped, forced oscillator"

[parameters]
c = 0.3
w = 2.1
f = 0.7

[states]
x = 1.0
v = 0.0

[equations]
x = "v"
v = "-w^2*x - c*v + f*sin(t)"

[outputs]
energy = "0.5*v^2 + 0.5*w^2*x^2"

[metrics]
ise = "x^2"
iae_v = "v*v + sin(x)*x"
)toml";

std::shared_ptr<const ModelFile> Load(const std::string& path) {
  std::string error;
  std::shared_ptr<const ModelFile> f = LoadModelFile(path, &error);
  EXPECT_NE(f, nullptr) << error;
  return f;
}

std::shared_ptr<const Model> ModelOf(std::shared_ptr<const ModelFile> f) {
  std::shared_ptr<const Model> m = MakeFileModel(std::move(f));
  EXPECT_NE(m, nullptr);
  return m;
}

std::shared_ptr<const Model> Oscillator() {
  std::string error;
  std::shared_ptr<const ModelFile> f = ParseModelFile(kOscillator, "oscillator.toml", &error);
  EXPECT_NE(f, nullptr) << error;
  return ModelOf(f);
}

SimulationOptions Options(std::string solver, double dt, double T) {
  SimulationOptions o;
  o.solver = std::move(solver);
  o.dt = dt;
  o.T = T;
  return o;
}

void Set(const Model& m, ModelConfig* c, std::string_view row, double v) {
  const int i = m.ParameterIndex(row);
  ASSERT_GE(i, 0) << row;
  c->SetReal(i, v);
}

struct Sample {
  double t;
  std::vector<double> x, out;
};

std::vector<Sample> Record(const ModelConfig& c, const SimulationOptions& o, ModelRunResult* r) {
  std::vector<Sample> samples;
  ModelRecording rec;
  rec.sink = [&](const ModelSample& s) {
    samples.push_back({s.t, {s.x.begin(), s.x.end()}, {s.outputs.begin(), s.outputs.end()}});
  };
  *r = c.Simulate(o, &rec);
  return samples;
}

int OutputIndex(const Model& m, std::string_view name) {
  for (std::size_t i = 0; i < m.outputs.size(); ++i)
    if (m.outputs[i] == name) return static_cast<int>(i);
  ADD_FAILURE() << "no output " << name;
  return 0;
}

// ---- The relay as a file against the built-in relay, scheme sign --------------------------

TEST(FileModel, RelayFileIsTheBuiltInRelayBitForBit) {
  const std::shared_ptr<const Model> file = ModelOf(Load(kRelayFile));
  const Model* relay = FindModel("relay");
  ASSERT_NE(relay, nullptr);
  for (const char* solver : {"euler", "odeint-euler", "rk4"}) {
    SCOPED_TRACE(solver);
    std::unique_ptr<ModelConfig> a = file->make();
    std::unique_ptr<ModelConfig> b = relay->make();
    ASSERT_TRUE(b->SetText(relay->ParameterIndex("scheme"), "sign"));
    for (auto [row, v] : {std::pair{"k", 1.5}, {"d_amp", 0.9}, {"d_freq", 3.0}}) {
      Set(*file, a.get(), row, v);
      Set(*relay, b.get(), row, v);
    }
    Set(*file, a.get(), "x_0", 0.7);
    Set(*relay, b.get(), "x0", 0.7);
    const SimulationOptions o = Options(solver, 1e-3, 4);
    ModelRunResult ra, rb;
    const std::vector<Sample> sa = Record(*a, o, &ra);
    const std::vector<Sample> sb = Record(*b, o, &rb);
    ASSERT_TRUE(ra.ok()) << ra.message;
    ASSERT_TRUE(rb.ok()) << rb.message;
    EXPECT_EQ(ra.metrics[file->MetricIndex("ise")], rb.metrics[relay->MetricIndex("ise")]);
    EXPECT_EQ(ra.on_invariant, rb.on_invariant);
    ASSERT_EQ(sa.size(), sb.size());
    ASSERT_EQ(sa.size(), 4001u);
    const int u = OutputIndex(*file, "u"), d = OutputIndex(*file, "d");
    for (std::size_t i = 0; i < sa.size(); ++i) {
      ASSERT_EQ(sa[i].t, sb[i].t);
      ASSERT_EQ(sa[i].x[0], sb[i].x[0]) << "t = " << sa[i].t;
      ASSERT_EQ(sa[i].out[u], sb[i].out[0]) << "t = " << sa[i].t;
      ASSERT_EQ(sa[i].out[d], sb[i].out[1]) << "t = " << sa[i].t;
    }
  }
}

// ---- The cart as a file against own_model::CartLoop ----------------------------------------

IntegrationResult<4> RunCartLoop(const SimulationOptions& o,
                                 std::vector<Sample>* samples = nullptr) {
  const own_model::CartLoop cart{own_model::CartParams{}};
  BasicRecording<own_model::CartOutputs> rec;
  if (samples != nullptr) {
    rec.sink = [&](const BasicTrajectorySample<own_model::CartOutputs>& s) {
      samples->push_back({s.t, {s.x.begin(), s.x.end()}, {s.out.e1, s.out.u, s.out.e2}});
    };
  }
  return SimulateSystem(cart, o, own_model::CartMetrics{}, samples != nullptr ? &rec : nullptr);
}

TEST(FileModel, CartFileIsCartLoopBitForBitOnFixedSteps) {
  const std::shared_ptr<const Model> file = ModelOf(Load(kCartFile));
  const char* metrics[] = {"ise", "itae", "isc", "ise_e2"};
  for (const char* solver : {"euler", "rk4"}) {
    SCOPED_TRACE(solver);
    const SimulationOptions o = Options(solver, 1e-3, 5);
    std::vector<Sample> cpp;
    const IntegrationResult<4> want = RunCartLoop(o, &cpp);
    ASSERT_TRUE(want.ok()) << want.message;
    ModelRunResult got;
    const std::vector<Sample> fs = Record(*file->make(), o, &got);
    ASSERT_TRUE(got.ok()) << got.message;
    for (int k = 0; k < 4; ++k)
      EXPECT_EQ(got.metrics[file->MetricIndex(metrics[k])], want.integrals[k]) << metrics[k];
    ASSERT_EQ(fs.size(), cpp.size());
    const int e1 = OutputIndex(*file, "e1"), u = OutputIndex(*file, "u"),
              e2 = OutputIndex(*file, "e2");
    for (std::size_t i = 0; i < fs.size(); i += 97) {
      ASSERT_EQ(fs[i].x, cpp[i].x) << "t = " << fs[i].t;
      ASSERT_EQ(fs[i].out[e1], cpp[i].out[0]) << "t = " << fs[i].t;
      ASSERT_EQ(fs[i].out[u], cpp[i].out[1]) << "t = " << fs[i].t;
      ASSERT_EQ(fs[i].out[e2], cpp[i].out[2]) << "t = " << fs[i].t;
    }
  }
}

TEST(FileModel, CartFileFollowsCartLoopUnderCvode) {
  const std::shared_ptr<const Model> file = ModelOf(Load(kCartFile));
  SimulationOptions o = Options("cvode-bdf", std::nan(""), 5);
  o.rtol = 1e-9;
  o.atol = 1e-11;
  const IntegrationResult<4> want = RunCartLoop(o);
  ASSERT_TRUE(want.ok()) << want.message;
  const ModelRunResult got = file->make()->Simulate(o);
  ASSERT_TRUE(got.ok()) << got.message;
  EXPECT_GT(got.stats.roots, 0);
  EXPECT_GT(got.stats.sliding_intervals, 0);
  const char* metrics[] = {"ise", "itae", "isc", "ise_e2"};
  for (int k = 0; k < 4; ++k) {
    const double g = got.metrics[file->MetricIndex(metrics[k])], w = want.integrals[k];
    const double rel = std::abs(g - w) / std::abs(w);
    std::printf("cvode-bdf %-7s file %.17g  C++ %.17g  rel %.3g\n", metrics[k], g, w, rel);
    EXPECT_LT(rel, 1e-6) << metrics[k];
  }
  std::printf("roots file %ld C++ %ld, sliding intervals file %ld C++ %ld\n", got.stats.roots,
              want.stats.roots, got.stats.sliding_intervals, want.stats.sliding_intervals);
}

// The other kinds of switch site under CVODE: sat (two witnesses) and max bend the field, a
// comparison in an if makes it jump; each is held between its roots.
constexpr const char* kSaturated = R"toml(
[model]
name = "saturated"

[parameters]
k = 5.0
jump = 0.0

[states]
x = 2.0
v = 0.0

[equations]
x = "v"
v = "-sat(k*x) - 0.5*v + max(0.2*sin(3*t), -0.1) + jump*if(x > 1, -1, 0)"

[metrics]
ise = "x^2"
iae = "abs(x)"
)toml";

TEST(FileModel, SatMaxAndIfAreLocatedByCvode) {
  std::string error;
  const std::shared_ptr<const ModelFile> f = ParseModelFile(kSaturated, "sat.toml", &error);
  ASSERT_NE(f, nullptr) << error;
  const std::shared_ptr<const Model> m = ModelOf(f);
  SimulationOptions o = Options("cvode-bdf", std::nan(""), 8);
  o.rtol = 1e-10;
  o.atol = 1e-12;
  // Continuous (jump = 0): rk4 on a fine grid is the reference.
  const ModelRunResult bdf = m->make()->Simulate(o);
  const ModelRunResult rk4 = m->make()->Simulate(Options("rk4", 1e-4, 8));
  ASSERT_TRUE(bdf.ok()) << bdf.message;
  ASSERT_TRUE(rk4.ok()) << rk4.message;
  EXPECT_EQ(bdf.message, "ok");   // every switching located as a root, none at a step end
  EXPECT_GE(bdf.stats.roots, 4);  // x crosses 1, k x crosses +-1, the max switches
  for (std::size_t k = 0; k < m->metrics.size(); ++k) {
    const double rel = std::abs(bdf.metrics[k] - rk4.metrics[k]) / std::abs(rk4.metrics[k]);
    std::printf("%-4s cvode-bdf %.17g rk4 %.17g rel %.3g, %ld roots\n",
                std::string(m->metrics[k].name).c_str(), bdf.metrics[k], rk4.metrics[k], rel,
                bdf.stats.roots);
    EXPECT_LT(rel, 1e-8);
  }
  // With the jump, located at the same roots: BDF and Adams agree.
  std::unique_ptr<ModelConfig> c = m->make();
  Set(*m, c.get(), "jump", 0.5);
  const ModelRunResult jb = c->Simulate(o);
  o.solver = "cvode-adams";
  const ModelRunResult ja = c->Simulate(o);
  ASSERT_TRUE(jb.ok() && ja.ok()) << jb.message << " / " << ja.message;
  EXPECT_EQ(jb.message, "ok");
  EXPECT_NE(jb.metrics[0], bdf.metrics[0]);
  const double rel = std::abs(jb.metrics[0] - ja.metrics[0]) / std::abs(ja.metrics[0]);
  std::printf("jump: ise bdf %.17g adams %.17g rel %.3g, %ld roots\n", jb.metrics[0], ja.metrics[0],
              rel, jb.stats.roots);
  EXPECT_LT(rel, 1e-8);
}

// The relay file under CVODE slides on x = 0 (Filippov), and stays there to round-off.
TEST(FileModel, RelayFileSlidesUnderCvode) {
  const std::shared_ptr<const Model> m = ModelOf(Load(kRelayFile));
  std::unique_ptr<ModelConfig> c = m->make();
  Set(*m, c.get(), "d_amp", 0.5);
  SimulationOptions o = Options("cvode-bdf", std::nan(""), 6);
  o.rtol = 1e-9;
  o.atol = 1e-12;
  ModelRunResult r;
  const std::vector<Sample> s = Record(*c, o, &r);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.stats.sliding_intervals, 1);
  // x reaches 0 near t = 1 (x' <= -0.5 before) and the disturbance never reaches k = 1.
  double sup = 0;
  for (const Sample& x : s)
    if (x.t > 2.5) sup = std::max(sup, std::abs(x.x[0]));
  EXPECT_LT(sup, 1e-12);
  std::printf("sup |x| after t = 2.5 s: %.3g, on_invariant %d\n", sup, r.on_invariant);
}

// ---- The Jacobian -----------------------------------------------------------------------------

// dfdx and dfdt of the held piece against central differences of the same held piece.
template <int N>
void ExpectJacobianMatchesDifferences(const FileSystem<N>& sys, double t,
                                      const std::array<double, N>& x) {
  const FileMode mode = sys.ModeAt(t, x);
  Linearization<N> lin;
  Linearize(sys, mode, t, x, &lin);
  auto f = [&](double tt, const std::array<double, N>& xx) {
    std::array<double, N> d;
    sys.EvaluateInMode(mode, tt, xx, &d);
    return d;
  };
  for (int j = 0; j <= N; ++j) {
    const double h = 1e-6;
    std::array<double, N> xp = x, xm = x;
    double tp = t, tm = t;
    if (j < N) {
      xp[j] += h;
      xm[j] -= h;
    } else {
      tp += h;
      tm -= h;
    }
    const std::array<double, N> fp = f(tp, xp), fm = f(tm, xm);
    for (int i = 0; i < N; ++i) {
      const double fd = (fp[i] - fm[i]) / (2 * h);
      const double an = j < N ? lin.dfdx[i][j] : lin.dfdt[i];
      EXPECT_NEAR(an, fd, 1e-6 * (1 + std::abs(fd))) << "f" << i << " by " << j;
    }
  }
}

TEST(FileModel, JacobianMatchesCentralDifferences) {
  const std::shared_ptr<const ModelFile> cart = Load(kCartFile);
  const std::vector<double> p = [&] {
    std::vector<double> v;
    for (const ModelFileParameter& q : cart->parameters) v.push_back(q.value);
    return v;
  }();
  const FileSystem<4> sys(cart.get(), p, ExpressionRealisation::kPlain, {0, 0, 0.05, 0.5});
  ExpectJacobianMatchesDifferences<4>(sys, 0.3, {0.1, -0.4, 0.2, 0.3});
  ExpectJacobianMatchesDifferences<4>(sys, 1.7, {-0.5, 0.8, -0.45, 1.1});

  std::string error;
  const std::shared_ptr<const ModelFile> osc = ParseModelFile(kOscillator, "osc.toml", &error);
  ASSERT_NE(osc, nullptr) << error;
  const FileSystem<2> o(osc.get(), std::vector<double>{0.3, 2.1, 0.7},
                        ExpressionRealisation::kPlain, {1, 0});
  ExpectJacobianMatchesDifferences<2>(o, 0.9, {0.4, -1.2});

  // The integrand's rows: d(x^2)/dx = 2x, d(v*v + sin(x)*x)/dv = 2v.
  const FileIntegrand<2> g{&o};
  const std::array<double, 2> x{0.4, -1.2};
  const FileOutputs y = o.Evaluate(0.9, x, nullptr);
  IntegrandJacobian<kMaxModelMetrics, 2> jac;
  g.Linearize(0.9, x, y, Linearization<2>{}, &jac);
  EXPECT_DOUBLE_EQ(jac.dgdx[0][0], 0.8);
  EXPECT_DOUBLE_EQ(jac.dgdx[0][1], 0.0);
  EXPECT_DOUBLE_EQ(jac.dgdx[1][0], std::cos(0.4) * 0.4 + std::sin(0.4));
  EXPECT_DOUBLE_EQ(jac.dgdx[1][1], -2.4);
  EXPECT_EQ(jac.dgdx[2][0], 0.0);
}

TEST(FileModel, Rosenbrock4AgreesWithCvodeOnASmoothFile) {
  const std::shared_ptr<const Model> m = Oscillator();
  SimulationOptions o = Options("rosenbrock4", std::nan(""), 10);
  o.rtol = 1e-10;
  o.atol = 1e-12;
  const ModelRunResult ros = m->make()->Simulate(o);
  o.solver = "cvode-bdf";
  const ModelRunResult bdf = m->make()->Simulate(o);
  ASSERT_TRUE(ros.ok()) << ros.message;
  ASSERT_TRUE(bdf.ok()) << bdf.message;
  EXPECT_GT(ros.stats.jac_evals, 0);
  for (std::size_t k = 0; k < m->metrics.size(); ++k) {
    const double rel = std::abs(ros.metrics[k] - bdf.metrics[k]) / std::abs(bdf.metrics[k]);
    std::printf("%-6s rosenbrock4 %.17g cvode-bdf %.17g rel %.3g\n",
                std::string(m->metrics[k].name).c_str(), ros.metrics[k], bdf.metrics[k], rel);
    EXPECT_LT(rel, 1e-7);
  }
}

// ---- Realisations ------------------------------------------------------------------------------

TEST(FileModel, FmaRealisationDiffersFromPlainButAgrees) {
  const std::shared_ptr<const Model> m = Oscillator();
  const SimulationOptions o = Options("rk4", 1e-3, 10);
  std::unique_ptr<ModelConfig> plain = m->make();
  std::unique_ptr<ModelConfig> fma = m->make();
  const int row = m->ParameterIndex("realisation");
  ASSERT_GE(row, 0);
  EXPECT_EQ(plain->GetText(row), "plain");
  ASSERT_TRUE(fma->SetText(row, "fma"));
  EXPECT_FALSE(fma->SetText(row, "fused"));
  EXPECT_EQ(fma->GetText(row), "fma");
  const ModelRunResult a = plain->Simulate(o), b = fma->Simulate(o);
  ASSERT_TRUE(a.ok() && b.ok());
  bool differs = false;
  for (std::size_t k = 0; k < m->metrics.size(); ++k) {
    differs |= a.metrics[k] != b.metrics[k];
    EXPECT_NEAR(a.metrics[k], b.metrics[k], 1e-10 * std::abs(a.metrics[k]));
    std::printf("%-6s plain %.17g fma %.17g\n", std::string(m->metrics[k].name).c_str(),
                a.metrics[k], b.metrics[k]);
  }
  EXPECT_TRUE(differs);
}

TEST(FileModel, RoundoffEnsembleHasTheFmaMember) {
  const std::shared_ptr<const Model> m = ModelOf(Load(kCartFile));
  std::string note = "unset";
  const std::vector<ModelRoundoffMember> members =
      ModelRoundoffMembers(*m, ModelRoundoffOptions{}, &note);
  EXPECT_EQ(note, "");
  ASSERT_FALSE(members.empty());
  const ModelRoundoffMember& last = members.back();
  EXPECT_EQ(last.realisation, "fma");
  EXPECT_EQ(last.Label(*m), "fma");
  int realisations = 0;
  for (const ModelRoundoffMember& x : members) realisations += !x.realisation.empty();
  EXPECT_EQ(realisations, 1);
  // 4 kickable states, 5 magnitudes, 2 signs, then fma.
  EXPECT_EQ(members.size(), 41u);
  const std::unique_ptr<ModelConfig> base = m->make();
  const std::unique_ptr<ModelConfig> c = last.Apply(*base, 1.0);
  EXPECT_EQ(c->GetText(m->ParameterIndex("realisation")), "fma");
  for (int row = 0; row < m->ParameterIndex("realisation"); ++row)
    EXPECT_EQ(c->GetReal(row), base->GetReal(row)) << m->parameters[row].name;
  // A kicked member moves the initial-value row.
  const std::unique_ptr<ModelConfig> k = members[0].Apply(*base, 1.0);
  EXPECT_NE(k->GetReal(m->ParameterIndex("x1_0")), base->GetReal(m->ParameterIndex("x1_0")));

  // The relay has no realisations: plain members only, as before.
  const Model* relay = FindModel("relay");
  const std::vector<ModelRoundoffMember> rm =
      ModelRoundoffMembers(*relay, ModelRoundoffOptions{}, &note);
  EXPECT_EQ(rm.size(), 10u);
  for (const ModelRoundoffMember& x : rm) EXPECT_TRUE(x.realisation.empty());
  EXPECT_EQ(note, "model 'relay' has no arithmetic realisations: plain members only");
}

// ---- Refusals ------------------------------------------------------------------------------

TEST(FileModel, SampledIsRefusedWithTheMissingCapability) {
  const std::shared_ptr<const Model> m = ModelOf(Load(kCartFile));
  const std::unique_ptr<ModelConfig> c = m->make();
  const SimulationOptions o = Options("sampled", 1e-3, 1);
  std::string error;
  EXPECT_FALSE(c->FitsOptions(o, &error));
  EXPECT_EQ(error, "model 'cart' has no plant/controller split (needed by solver sampled)");
  const ModelRunResult r = c->Simulate(o);
  EXPECT_EQ(r.status, SimulationStatus::kFailed);
  EXPECT_EQ(r.message, error);
  EXPECT_FALSE(m->capabilities.sampled);
}

TEST(FileModel, JumpsAreRefusedUnderErrorControlWithoutEvents) {
  const std::shared_ptr<const Model> m = ModelOf(Load(kCartFile));
  for (const char* solver : {"dopri5", "cash-karp54", "rosenbrock4"}) {
    std::string error;
    EXPECT_FALSE(m->make()->FitsOptions(Options(solver, std::nan(""), 1), &error)) << solver;
    EXPECT_NE(error.find("model 'cart' under solver " + std::string(solver) +
                         ": the right-hand side jumps where 'x2' changes sign (equation x2)"),
              std::string::npos)
        << error;
    EXPECT_EQ(error.find('\n'), std::string::npos);
  }
  // The smooth file runs on all of them.
  const std::shared_ptr<const Model> osc = Oscillator();
  for (const char* solver : {"dopri5", "cash-karp54", "rosenbrock4"}) {
    const ModelRunResult r = osc->make()->Simulate(Options(solver, std::nan(""), 2));
    EXPECT_TRUE(r.ok()) << solver << ": " << r.message;
  }
}

TEST(FileModel, ModelDeclaresRowsAndCapabilities) {
  const std::shared_ptr<const Model> m = ModelOf(Load(kCartFile));
  EXPECT_EQ(m->name, "cart");
  ASSERT_EQ(m->parameters.size(), 9u + 4u + 1u);
  EXPECT_EQ(m->parameters[0].name, "m");
  EXPECT_TRUE(m->parameters[0].positive);
  EXPECT_EQ(m->parameters[1].min, 0);
  EXPECT_EQ(m->parameters[m->ParameterIndex("kd")].default_text, "10");
  EXPECT_EQ(m->parameters[m->ParameterIndex("xh1_0")].default_text, "0.05");
  EXPECT_EQ(m->parameters.back().name, "realisation");
  EXPECT_EQ(m->parameters.back().type, ParameterType::kChoice);
  EXPECT_EQ(m->schemes, std::vector<std::string_view>{"default"});
  ASSERT_EQ(m->states.size(), 4u);
  EXPECT_EQ(m->outputs.size(), 6u);
  EXPECT_EQ(m->metrics.size(), 4u);
  EXPECT_TRUE(m->capabilities.switching_surfaces);
  EXPECT_TRUE(m->capabilities.sliding);
  EXPECT_TRUE(m->capabilities.realisations);
  EXPECT_TRUE(m->capabilities.jacobian);
  EXPECT_FALSE(m->capabilities.sampled);
  // The row checks: m is positive.
  std::unique_ptr<ModelConfig> c = m->make();
  std::string error;
  EXPECT_TRUE(c->IsValid(&error)) << error;
  c->SetReal(0, -1);
  EXPECT_FALSE(c->IsValid(&error));
  EXPECT_NE(error.find("must be > 0"), std::string::npos) << error;
  EXPECT_EQ(c->Simulate(Options("euler", 1e-3, 1)).status, SimulationStatus::kFailed);
  // The relay file's invariant.
  const std::shared_ptr<const Model> r = ModelOf(Load(kRelayFile));
  ASSERT_TRUE(r->invariant.has_value());
  EXPECT_EQ(r->invariant->text, "x = 0");
}

// ---- LoadFileModel -------------------------------------------------------------------------

TEST(FileModel, LoadFileModelCachesByCanonicalPath) {
  std::string error;
  const Model* a = LoadFileModel(kRelayFile, &error);
  ASSERT_NE(a, nullptr) << error;
  const Model* b = LoadFileModel(kSource + "/tests/data/models/../models/./relay.toml", &error);
  EXPECT_EQ(a, b);
  EXPECT_EQ(FindModel("relay_file"), a);
  std::string resolved_error;
  EXPECT_EQ(ResolveModel("tests/data/models/relay.toml", kSource, &resolved_error), a);

  // Another file under a name that is taken.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("file_model_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(kRelayFile, dir / "copy.toml",
                             std::filesystem::copy_options::overwrite_existing);
  error.clear();
  EXPECT_EQ(LoadFileModel((dir / "copy.toml").string(), &error), nullptr);
  EXPECT_EQ(error,
            (dir / "copy.toml").string() + ": model name 'relay_file' is taken by another model");
  std::filesystem::remove_all(dir);
}

TEST(FileModel, LoadFileModelReportsTheLoadError) {
  std::string error;
  EXPECT_EQ(LoadFileModel(kSource + "/tests/data/models/no_such_file.toml", &error), nullptr);
  EXPECT_NE(error.find("no_such_file.toml"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace obsverify
