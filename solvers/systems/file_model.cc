#include "solvers/systems/file_model.h"

#include <deque>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "models/field_message.h"
#include "solvers/option_parameters.h"
#include "solvers/solver_registry.h"
#include "solvers/systems/file_model_runs.h"
#include "solvers/systems/file_system.h"
#include "solvers/systems/table_model_config.h"

namespace obsverify {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The Model of a file, owning the file and the text of the rows it adds (the Model's
// string_views point into both).
struct FileModel : Model {
  std::shared_ptr<const ModelFile> file;
  std::deque<std::string> text;  // a deque: its strings never move
  int first_initial_row = 0;     // rows: parameters, then <state>_0, then realisation
  int realisation_row = 0;

  std::string_view Keep(std::string s) { return text.emplace_back(std::move(s)); }
};

// A configuration of a file model: one value per real row, and the realisation.
class FileModelConfig final : public ModelConfig {
 public:
  explicit FileModelConfig(const FileModel* model) : model_(model) {
    const ModelFile& f = *model->file;
    for (const ModelFileParameter& p : f.parameters) values_.push_back(p.value);
    for (const ModelFileState& s : f.states) values_.push_back(s.initial);
  }

  const Model& model() const override { return *model_; }
  std::unique_ptr<ModelConfig> Clone() const override {
    return std::make_unique<FileModelConfig>(*this);
  }
  double GetReal(int row) const override { return IsReal(row) ? values_[row] : kNaN; }
  void SetReal(int row, double value) override {
    if (IsReal(row)) values_[row] = value;
  }
  std::string GetText(int row) const override {
    return row == model_->realisation_row ? std::string(RealisationName(realisation_)) : "";
  }
  bool SetText(int row, std::string_view word) override {
    return row == model_->realisation_row && ParseRealisation(word, &realisation_);
  }
  std::array<double, 2> GetPair(int /*row*/) const override { return {kNaN, kNaN}; }
  void SetPair(int /*row*/, std::array<double, 2> /*value*/) override {}
  std::string scheme() const override { return "default"; }
  void SetKick(const TimedKick& kick) override { kick_ = kick; }

  bool IsValid(std::string* error) const override {
    for (int row = 0; row < model_->realisation_row; ++row) {
      *error = CheckRowValue(model_->parameters[row], values_[row]);
      if (!error->empty()) return false;
    }
    if (!KickIsValid(*model_, kick_, error)) return false;
    error->clear();
    return true;
  }

  bool FitsOptions(const SimulationOptions& o, std::string* error) const override {
    if (!o.IsValid(error)) return false;
    const SolverId id = *ParseSolver(o.solver);
    if (id == SolverId::kSampled) {
      *error = MissingCapability(*model_, "plant/controller split", false, "solver sampled");
      return false;
    }
    if (!KickFitsOptions(kick_, o, error)) return false;
    const SwitchSite* jump = FirstJumpSite(*model_->file);
    if (jump != nullptr && Info(id).kind == SolverKind::kAdaptive && id != SolverId::kCvodeBdf &&
        id != SolverId::kCvodeAdams) {
      // As for the relay's sign scheme: the step size collapses onto the discontinuity.
      *error = "model '" + std::string(model_->name) + "' under solver " + o.solver +
               ": the right-hand side jumps where '" + jump->text + "' changes sign (" +
               jump->where +
               "), and an error-controlled solver without event location shrinks its steps "
               "there to the tolerance; use cvode-bdf or cvode-adams (switchings located as "
               "roots) or a fixed-step solver";
      return false;
    }
    error->clear();
    return true;
  }

  ModelRunResult Simulate(const SimulationOptions& o,
                          const ModelRecording* recording) const override {
    std::string error;
    if (!IsValid(&error) || !FitsOptions(o, &error)) {
      ModelRunResult r;
      r.status = SimulationStatus::kFailed;
      r.message = error;
      r.metrics.assign(model_->metrics.size(), kNaN);
      return r;
    }
    const std::span<const double> all(values_);
    FileRunInput in;
    in.file = model_->file.get();
    in.parameters = all.first(model_->file->parameters.size());
    in.initial = all.subspan(model_->first_initial_row, model_->file->states.size());
    in.realisation = realisation_;
    in.kick = kick_;
    return RunFileModelOfSize(in, o, recording);
  }

 private:
  bool IsReal(int row) const { return row >= 0 && row < model_->realisation_row; }

  const FileModel* model_;
  std::vector<double> values_;
  ExpressionRealisation realisation_ = ExpressionRealisation::kPlain;
  TimedKick kick_;
};

// A row name the file's own parameters already use (the initial-value rows and `realisation`
// are added beside them), or "".
std::string RowClash(const ModelFile& f) {
  auto taken = [&](const std::string& name) {
    for (const ModelFileParameter& p : f.parameters)
      if (p.name == name) return true;
    return false;
  };
  for (const ModelFileState& s : f.states) {
    // studies/model_roundoff.cc finds "<state>0" before "<state>_0".
    for (const std::string& name : {s.name + "0", s.name + "_0"})
      if (taken(name))
        return "parameter '" + name + "' clashes with the initial-value row " + s.name + "_0";
  }
  if (taken("realisation")) return "parameter 'realisation' clashes with the realisation row";
  if (taken("model"))
    return "parameter 'model' clashes with the key that names the model; rename it in the file";
  // A parameter named like a solver option could not be told from it on the command line, in
  // a study file or in Python.
  for (const Parameter<SimulationOptions>& o : OptionParameters()) {
    for (std::string_view name : {o.row.name, o.row.key, o.row.flag}) {
      if (!name.empty() && taken(std::string(name)))
        return "parameter '" + std::string(name) + "' clashes with the solver option " +
               std::string(o.row.name) + "; rename it in the file";
    }
  }
  return "";
}

}  // namespace

ModelRunResult RunFileModelOfSize(const FileRunInput& in, const SimulationOptions& o,
                                  const ModelRecording* recording) {
  switch (in.file->states.size()) {
    case 1:
      return RunFileModel<1>(in, o, recording);
    case 2:
      return RunFileModel<2>(in, o, recording);
    case 3:
      return RunFileModel<3>(in, o, recording);
    case 4:
      return RunFileModel<4>(in, o, recording);
    case 5:
      return RunFileModel<5>(in, o, recording);
    case 6:
      return RunFileModel<6>(in, o, recording);
    case 7:
      return RunFileModel<7>(in, o, recording);
    case 8:
      return RunFileModel<8>(in, o, recording);
    default:
      break;
  }
  ModelRunResult r;
  r.status = SimulationStatus::kFailed;
  r.message = "a model file has 1 to " + std::to_string(kMaxModelStates) + " states";
  return r;
}

std::shared_ptr<const Model> MakeFileModel(std::shared_ptr<const ModelFile> file) {
  if (file == nullptr || file->states.empty() ||
      file->states.size() > static_cast<std::size_t>(kMaxModelStates) ||
      file->metrics.size() > static_cast<std::size_t>(kMaxModelMetrics) || !RowClash(*file).empty())
    return nullptr;
  auto m = std::make_shared<FileModel>();
  m->file = file;
  const ModelFile& f = *m->file;
  m->name = f.name;
  m->description = f.description;
  for (const ModelFileParameter& p : f.parameters) {
    ParameterRow r = RealRow(p.name, m->Keep(ShortestNumber(p.value)), p.unit, p.help);
    r.min = p.min;
    r.max = p.max;
    r.positive = p.positive;
    m->parameters.push_back(r);
  }
  m->first_initial_row = static_cast<int>(m->parameters.size());
  for (const ModelFileState& s : f.states) {
    const std::string_view help = m->Keep("initial value of " + s.name +
                                          (s.help.empty() ? std::string() : " (" + s.help + ")"));
    m->parameters.push_back(
        RealRow(m->Keep(s.name + "_0"), m->Keep(ShortestNumber(s.initial)), s.unit, help));
    m->states.push_back({s.name, s.kickable, s.help});
  }
  m->realisation_row = static_cast<int>(m->parameters.size());
  ParameterRow arith;
  arith.name = arith.key = arith.flag = "realisation";
  arith.type = ParameterType::kChoice;
  arith.default_text = "plain";
  arith.choices = "plain,fma";
  arith.help =
      "Evaluator realisation: plain rounds every operation in the written order, fma fuses "
      "a*b + c (docs/model_files.md)";
  m->parameters.push_back(arith);
  m->schemes = {"default"};
  for (const ModelFileOutput& o : f.outputs) m->outputs.push_back(o.name);
  for (const ModelFileMetric& k : f.metrics) m->metrics.push_back({k.name, k.unit, k.help});
  if (f.invariant) {
    m->invariant = InvariantInfo{
        f.invariant->text,
        "holds where both sides are equal bit for bit; on_invariant: reached and kept to T"};
  }
  bool dynamics = false;
  for (const SwitchSite& s : f.program.sites()) dynamics |= s.dynamics;
  m->capabilities.switching_surfaces = dynamics;
  m->capabilities.sliding = f.sliding.has_value();
  m->capabilities.sampled = false;
  m->capabilities.realisations = true;
  m->capabilities.jacobian = true;
  const FileModel* self = m.get();
  m->make = [self]() -> std::unique_ptr<ModelConfig> {
    return std::make_unique<FileModelConfig>(self);
  };
  return m;
}

const Model* LoadFileModel(const std::string& path, std::string* error) {
  // Loaded models stay registered until the process ends (the registry keeps raw pointers).
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const Model>> cache;
  std::error_code ec;
  std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
  const std::string key = ec ? path : canonical.string();
  const std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(key); it != cache.end()) return it->second.get();
  const std::shared_ptr<const ModelFile> file = LoadModelFile(key, error);
  if (file == nullptr) return nullptr;
  if (const std::string clash = RowClash(*file); !clash.empty()) {
    *error = key + ": " + clash;
    return nullptr;
  }
  std::shared_ptr<const Model> model = MakeFileModel(file);
  if (model == nullptr) {
    *error = key + ": not a runnable model file";
    return nullptr;
  }
  if (!RegisterModel(model.get(), kModelApiVersion, error)) {
    *error = key + ": " + *error;
    return nullptr;
  }
  cache.emplace(key, model);
  return model.get();
}

}  // namespace obsverify
