// obsverify._core: the Python binding (docs/extending.md §7). Every function takes the
// parameters as the command line's text by row, builds the run through the path the command
// line shares (api/loop_run.h BuildLoop), runs with the GIL released and returns the JSON of
// reports/ as Python objects, so a result is the `--json` output of the same command, bit for
// bit. The Pythonic signatures, generated from the parameter tables (parameters()), are in
// obsverify/__init__.py. Like the command line, this is a front end of api/; neither includes
// the other.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include "api/data_dir.h"
#include "api/errors.h"
#include "api/loop_run.h"
#include "api/number_syntax.h"
#include "api/parameter_args.h"
#include "api/roundoff_run.h"
#include "api/trajectory_file.h"
#include "models/field_message.h"
#include "models/parameter_docs.h"
#include "reports/claims_json.h"
#include "reports/convergence_json.h"
#include "reports/model_run_json.h"
#include "reports/result_json.h"
#include "reports/study_json.h"
#include "solvers/loop/simulate.h"
#include "solvers/option_parameters.h"
#include "solvers/solver_registry.h"
#include "solvers/systems/model_registry.h"
#include "solvers/systems/table_model_config.h"
#include "studies/convergence.h"
#include "studies/parallel_for.h"
#include "studies/roundoff.h"
#include "studies/runner/study_runner.h"
#include "studies/spec/study_file.h"
#include "studies/spec/toml_reader.h"
#include "studies/work_limits.h"
#include "verify/verifier.h"

namespace py = pybind11;

namespace obsverify::python {
namespace {

// A call's notes (api/errors.h) as a Python list: the package issues them as warnings and
// simulate() returns them with its result.
py::list NotesList(const api::Notes& notes) {
  py::list l;
  for (const std::string& n : notes) l.append(py::str(n));
  return l;
}

// Runs `work` (with the GIL released) on a thread of its own while this thread looks for signals
// every few milliseconds, holding the GIL only for the check: a signal whose handler raises
// (Ctrl-C) sets the flag the run's job loops read (studies/parallel_for.h), and once the workers
// have stopped the handler's exception is raised here. Signals are seen on the main thread only,
// as in Python; elsewhere this is just the run.
void RunInterruptible(const std::function<void(const std::atomic<bool>*)>& work) {
  std::atomic<bool> stop{false};
  std::mutex m;
  std::condition_variable cv;
  bool finished = false, interrupted = false;
  std::exception_ptr error;
  {
    py::gil_scoped_release release;
    std::thread runner([&] {
      try {
        work(&stop);
      } catch (...) {
        error = std::current_exception();
      }
      const std::lock_guard lock(m);
      finished = true;
      cv.notify_one();
    });
    std::unique_lock lock(m);
    while (!cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return finished; })) {
      if (interrupted) continue;
      lock.unlock();
      {
        const py::gil_scoped_acquire gil;
        interrupted = PyErr_CheckSignals() != 0;
      }
      if (interrupted) stop = true;
      lock.lock();
    }
    lock.unlock();
    runner.join();
  }
  if (interrupted) throw py::error_already_set();
  if (error) std::rethrow_exception(error);
}

using api::UsageError;

// The work limits (studies/work_limits.h) of a call: the defaults unless max_runs or
// max_total_steps is given.
WorkLimits LimitsFrom(std::optional<long> max_runs, std::optional<long> max_total_steps) {
  WorkLimits limits;
  if (max_runs) limits.runs = *max_runs;
  if (max_total_steps) limits.total_steps = *max_total_steps;
  return limits;
}

// A message of the CLI's with its option names for the work limits replaced by the keyword
// arguments that set them here, so that "(--max-runs raises it)" names max_runs.
std::string PythonNames(std::string message) {
  static constexpr std::pair<std::string_view, std::string_view> kNames[] = {
      {"--max-total-steps", "max_total_steps"}, {"--max-runs", "max_runs"}};
  for (const auto& [option, argument] : kNames)
    for (std::size_t at = message.find(option); at != std::string::npos;
         at = message.find(option, at + argument.size()))
      message.replace(at, option.size(), argument);
  return message;
}

// JSON -> Python as json.loads would read the CLI's output: a non-finite number is null there
// (nlohmann dumps it so), hence None here.
py::object ToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: {
      const double x = j.get<double>();
      return std::isfinite(x) ? py::object(py::float_(x)) : py::object(py::none());
    }
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(ToPython(e));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = ToPython(v);
      return d;
    }
    default:
      return py::none();
  }
}

template <class T>
std::optional<T> Opt(const py::dict& kw, const char* key) {
  if (!kw.contains(key) || kw[key].is_none()) return std::nullopt;
  return kw[key].cast<T>();
}

// The keyword arguments of obsverify/__init__.py by row name, each already the command line's
// text (the shortest exact decimal of a float, "a,b" of a pair): as the options given, by flag.
api::ParameterArgs ParametersFrom(const py::dict& kw) {
  api::ParameterArgs args;
  for (const ParameterRow& row : api::LoopRows()) {
    const std::string name(row.name);
    if (row.flag.empty() || !kw.contains(name) || kw[name.c_str()].is_none()) continue;
    args.by_flag[std::string(row.flag)] = kw[name.c_str()].cast<std::string>();
  }
  return args;
}

py::dict RowDict(const ParameterRow& row) {
  py::dict d;
  d["name"] = std::string(row.name);
  d["key"] = std::string(row.key);
  d["flag"] = std::string(row.flag);
  d["type"] = std::string(ParameterTypeName(row.type));
  d["default"] = std::string(row.default_text);
  d["unit"] = std::string(row.unit);
  d["help"] = std::string(row.help);
  d["schemes"] = std::string(row.schemes);
  d["choices"] = std::string(row.choices);
  d["axis"] = row.axis;
  d["required"] = row.required;
  return d;
}

py::list ParameterList(const Model& m) {
  py::list l;
  for (const ParameterRow& row : m.parameters) l.append(RowDict(row));
  return l;
}

// The rows of a registered model, of a model file by path (relative to the working
// directory), or of the solver options ("solver options").
py::list Parameters(const std::string& name) {
  if (IsModelFilePath(name)) {
    std::string error;
    const Model* file = ResolveModel(name, "", &error);
    if (file == nullptr) throw UsageError(error);
    return ParameterList(*file);
  }
  const Model* m = name == OptionsTable().name ? &OptionsTable() : FindModel(name);
  if (m == nullptr)
    throw UsageError("unknown model '" + name + "' (" + ModelNames() + "; or '" +
                     std::string(OptionsTable().name) + "')");
  return ParameterList(*m);
}

py::list ModelList() {
  py::list l;
  for (const Model* m : Models()) {
    py::dict d;
    d["name"] = std::string(m->name);
    d["description"] = std::string(m->description);
    py::list schemes, states, metrics;
    for (std::string_view s : m->schemes) schemes.append(std::string(s));
    for (const StateInfo& s : m->states) states.append(std::string(s.name));
    for (const MetricInfo& x : m->metrics) metrics.append(std::string(x.name));
    d["schemes"] = schemes;
    d["states"] = states;
    d["metrics"] = metrics;
    d["invariant"] = m->invariant ? py::object(py::str(std::string(m->invariant->text)))
                                  : py::object(py::none());
    d["parameters"] = ParameterList(*m);
    l.append(d);
  }
  return l;
}

// One recorded run, column by column; handed to NumPy without a copy (the array keeps the
// vector alive through a capsule).
struct Columns {
  std::vector<double> t, x1, x2, xh, u, e1, eo;
};

py::array_t<double> Adopt(std::vector<double>&& v) {
  auto* owned = new std::vector<double>(std::move(v));
  py::capsule free(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(static_cast<py::ssize_t>(owned->size()), owned->data(), free);
}

py::tuple SimulateLoop(const py::dict& kw, bool trajectory, std::optional<double> every,
                       std::optional<double> max_bytes) {
  const api::ParameterArgs args = ParametersFrom(kw);
  nlohmann::json j;
  api::Notes notes;
  auto columns = std::make_unique<Columns>();
  {
    py::gil_scoped_release release;
    const auto [config, options] = api::BuildLoop(args, &notes);
    const double interval = api::TrajectoryEvery(every, trajectory, &notes);
    if (max_bytes && !trajectory)
      notes.push_back("max_trajectory_bytes is used with trajectory=True only");
    api::TrajectoryLimit limit = api::ArrayTrajectoryLimit();
    limit.bytes = max_bytes.value_or(limit.bytes);
    limit.raise =
        "raise it with max_trajectory_bytes, or thin the rows with every (seconds "
        "between rows)";
    if (trajectory) {
      if (!(limit.bytes > 0))
        throw UsageError(fmt::format("max_trajectory_bytes = {:g}: must be > 0", limit.bytes));
      api::CheckTrajectorySize(options, interval, limit);
    }
    // eo = xh1 - x1 of the STA schemes (the observer's first state, docs/model.md §1); the I&I
    // observer has no output error.
    const bool sta = IsSta(config.scheme);
    Recording rec;
    rec.every = interval;
    Columns* c = columns.get();
    rec.sink = [c, sta, &limit](const TrajectorySample& s) {
      api::CheckTrajectoryRows(c->t.size() + 1, limit);
      c->t.push_back(s.t);
      c->x1.push_back(s.x[0]);
      c->x2.push_back(s.x[1]);
      c->xh.push_back(s.out.v);
      c->u.push_back(s.out.u);
      c->e1.push_back(s.out.e1);
      c->eo.push_back(sta ? s.x[2] - s.x[0] : std::nan(""));
    };
    const SimulationResult r = Simulate(config, options, trajectory ? &rec : nullptr);
    if (!r.note.empty()) notes.push_back(r.note);
    j = reports::SimulationJson(config, options, r);
  }
  py::object traj = py::none();
  if (trajectory) {
    py::dict d;
    d["t"] = Adopt(std::move(columns->t));
    d["x1"] = Adopt(std::move(columns->x1));
    d["x2"] = Adopt(std::move(columns->x2));
    d["xh"] = Adopt(std::move(columns->xh));
    d["u"] = Adopt(std::move(columns->u));
    d["e1"] = Adopt(std::move(columns->e1));
    d["eo"] = Adopt(std::move(columns->eo));
    traj = std::move(d);
  }
  return py::make_tuple(ToPython(j), traj, NotesList(notes));
}

// obsverify converge --json (cli/converge_command.cc).
py::tuple Converge(const py::dict& kw, const std::string& dts, const std::string& reference_solver,
                   int threads) {
  const api::ParameterArgs args = ParametersFrom(kw);
  nlohmann::json j;
  api::Notes notes;
  RunInterruptible([&](const std::atomic<bool>* stop) {
    if (threads < 0) throw UsageError("--threads must be >= 0");
    auto [config, options] = api::BuildLoop(args, &notes, /*require_step=*/false);
    ConvergenceOptions co;
    co.dts = api::ParseNumbers("--dts", dts);
    co.reference_solver = reference_solver == "none" ? "" : reference_solver;
    co.threads = threads;
    co.stop = stop;
    std::string error;
    if (!ValidateConvergence(config, options, co, &error)) throw UsageError(error);
    j = reports::ConvergenceJson(RunConvergence(config, options, co));
  });
  return py::make_tuple(ToPython(j), NotesList(notes));
}

// obsverify roundoff --json: the command's own functions (cli/roundoff_command.h).
py::tuple Roundoff(const py::dict& kw, const std::string& realisations, const std::string& kicks,
                   const std::string& magnitudes, double scale, const std::string& match,
                   int threads, std::optional<long> max_runs, std::optional<long> max_total_steps) {
  api::RoundoffArgs args;
  args.parameters = ParametersFrom(kw);
  args.realisations = realisations;
  args.kicks = kicks;
  args.magnitudes = magnitudes;
  args.scale = scale;
  args.match = match;
  args.threads = threads;
  args.limits = LimitsFrom(max_runs, max_total_steps);
  nlohmann::json j;
  api::Notes notes;
  RunInterruptible([&](const std::atomic<bool>* stop) {
    args.stop = stop;
    const api::RoundoffRun run = api::ComputeRoundoff(args);
    j = api::RoundoffJson(run);
    notes = run.notes;
  });
  return py::make_tuple(ToPython(j), NotesList(notes));
}

// obsverify study --json (cli/study_command.cc).
py::object RunStudies(const std::vector<std::string>& files, int threads,
                      std::optional<long> max_runs, std::optional<long> max_total_steps) {
  nlohmann::json j;
  RunInterruptible([&](const std::atomic<bool>* stop) {
    if (threads < 0) throw UsageError("--threads must be >= 0");
    std::vector<Study> studies;
    for (const std::string& f : files) studies.push_back(LoadStudy(f));
    RunnerOptions options{threads, false};
    options.stop = stop;
    options.limits = LimitsFrom(max_runs, max_total_steps);
    const StudySet set = StudySet::Run(studies, options);
    nlohmann::json all = nlohmann::json::array();
    for (const StudyResults& s : set.results()) all.push_back(reports::StudyResultsJson(s));
    j = {{"studies", all}};
  });
  return ToPython(j);
}

// obsverify verify --json (cli/verify_command.cc).
py::object Verify(const std::string& data, int threads, std::optional<long> max_runs,
                  std::optional<long> max_total_steps) {
  nlohmann::json j;
  RunInterruptible([&](const std::atomic<bool>* stop) {
    if (threads < 0) throw UsageError("--threads must be >= 0");
    RunnerOptions options{threads, false};
    options.stop = stop;
    options.limits = LimitsFrom(max_runs, max_total_steps);
    const std::unique_ptr<Verification> v =
        Verification::Run(data.empty() ? api::DefaultDataDir() : data, options);
    j = reports::ClaimsJson(*v);
  });
  return ToPython(j);
}

py::list SolverList() {
  py::list l;
  for (const SolverInfo& s : Solvers()) {
    py::dict d;
    d["name"] = std::string(s.name);
    d["kind"] = s.kind == SolverKind::kFixedStep  ? "fixed-step"
                : s.kind == SolverKind::kAdaptive ? "adaptive"
                                                  : "sampled";
    d["fixed_step"] = s.fixed_step;
    d["uses_tolerances"] = s.uses_tolerances;
    d["plant_solver"] = s.advances_intervals;
    d["description"] = std::string(s.description);
    l.append(d);
  }
  return l;
}

}  // namespace
}  // namespace obsverify::python

namespace obsverify::python {
// The registry's run (defined at the end of this file): simulate_model().
void AddModelBindings(py::module_& m);
}  // namespace obsverify::python

PYBIND11_MODULE(_core, m) {
  using namespace obsverify::python;
  m.doc() = "obsverify's C++ core; use the functions of the obsverify package";
  // Bad input is what the CLI reports as "obsverify: error: <what>" (exit 2).
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const obsverify::api::UsageError& e) {
      PyErr_SetString(PyExc_ValueError, PythonNames(e.what()).c_str());
    } catch (const obsverify::DataFileError& e) {
      PyErr_SetString(PyExc_ValueError, PythonNames(e.what()).c_str());
    } catch (const py::cast_error& e) {
      // A wrong type that reached _core past the package's own checks.
      PyErr_SetString(PyExc_TypeError, e.what());
    }
  });
  m.def("simulate", &SimulateLoop, py::arg("kw"), py::arg("trajectory"), py::arg("every"),
        py::arg("max_trajectory_bytes"));
  m.def("converge", &Converge, py::arg("kw"), py::arg("dts"), py::arg("reference_solver"),
        py::arg("threads"));
  m.def("roundoff", &Roundoff, py::arg("kw"), py::arg("realisations"), py::arg("kicks"),
        py::arg("magnitudes"), py::arg("scale"), py::arg("match"), py::arg("threads"),
        py::arg("max_runs"), py::arg("max_total_steps"));
  m.def("study", &RunStudies, py::arg("files"), py::arg("threads"), py::arg("max_runs"),
        py::arg("max_total_steps"));
  m.def("verify", &Verify, py::arg("data"), py::arg("threads"), py::arg("max_runs"),
        py::arg("max_total_steps"));
  m.def("solvers", &SolverList);
  m.def("default_data_dir", [] { return obsverify::api::DefaultDataDir(); });
  m.def("parameters", &Parameters, py::arg("model"));
  m.def("models", &ModelList);
  AddModelBindings(m);
}

// ----- The model registry (solvers/systems/model_registry.h): simulate_model() -----
// Built on the registry and the parameter rows alone, not on the command line's code.

namespace obsverify::python {
namespace {

constexpr FieldName kOptionNames[] = {{"SimulationOptions::solver", "solver"},
                                      {"SimulationOptions::dt", "dt"},
                                      {"SimulationOptions::T", "T"},
                                      {"SimulationOptions::t_from", "t_from"},
                                      {"SimulationOptions::rtol", "rtol"},
                                      {"SimulationOptions::atol", "atol"},
                                      {"SimulationOptions::max_steps", "max_steps"}};

// One keyword argument onto its row: the row's type, its range, a note when it does not apply
// to the scheme (the scheme row is applied first by the caller).
void ApplyKeyword(ModelConfig* c, const std::string& name, const py::handle& value,
                  api::Notes* notes) {
  const Model& m = c->model();
  int row = -1;
  for (std::size_t i = 0; i < m.parameters.size(); ++i)
    if (m.parameters[i].name == name) row = static_cast<int>(i);
  if (row < 0)
    throw py::value_error(name + " is not a parameter of model '" + std::string(m.name) +
                          "' (see obsverify.models())");
  const ParameterRow& r = m.parameters[row];
  if (r.type == ParameterType::kChoice) {
    if (!py::isinstance<py::str>(value)) throw py::type_error(name + " must be a str");
    const std::string word = value.cast<std::string>();
    if (!c->SetText(row, word))
      throw py::value_error(name + ": unknown " + name + " '" + word + "' (" +
                            std::string(r.choices) + ")");
    return;
  }
  if (r.type != ParameterType::kReal && r.type != ParameterType::kInteger)
    throw py::type_error(name + ": this parameter type is not supported from Python yet");
  if (py::isinstance<py::bool_>(value) ||
      !(py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)))
    throw py::type_error(name + " must be a number");
  const double x = value.cast<double>();
  if (!AppliesTo(r, c->scheme())) {
    notes->push_back(name + " is used by scheme " + std::string(r.schemes) + " only");
    return;
  }
  const std::string error = CheckRowValue(r, x);
  if (!error.empty()) throw py::value_error(error);
  c->SetReal(row, x);
}

SimulationOptions OptionsFrom(const py::dict& o) {
  SimulationOptions s;
  auto num = [&](const char* key, double* field) {
    if (o.contains(key) && !o[key].is_none()) *field = o[key].cast<double>();
  };
  if (o.contains("solver") && !o["solver"].is_none()) s.solver = o["solver"].cast<std::string>();
  num("dt", &s.dt);
  num("T", &s.T);
  num("t_from", &s.t_from);
  num("rtol", &s.rtol);
  num("atol", &s.atol);
  if (o.contains("max_steps") && !o["max_steps"].is_none())
    s.max_steps = o["max_steps"].cast<long>();
  return s;
}

py::tuple SimulateModel(const std::string& name, const py::dict& params, const py::dict& opts,
                        bool trajectory, std::optional<double> every) {
  std::string error;
  const Model* m = IsModelFilePath(name) ? ResolveModel(name, "", &error) : FindModel(name);
  if (m == nullptr)
    throw py::value_error(IsModelFilePath(name)
                              ? "model: " + error
                              : "model: unknown model '" + name + "' (" + ModelNames() + ")");
  std::unique_ptr<ModelConfig> c = m->make();
  api::Notes notes;
  if (params.contains("scheme")) ApplyKeyword(c.get(), "scheme", params["scheme"], &notes);
  for (const auto& [key, value] : params) {
    const std::string k = key.cast<std::string>();
    if (k != "scheme") ApplyKeyword(c.get(), k, value, &notes);
  }
  SimulationOptions o = OptionsFrom(opts);
  if (!c->IsValid(&error)) throw py::value_error(error);
  if (!ModelRunFits(*c, o, &error)) throw py::value_error(RenameFields(error, kOptionNames));
  if (every && !(std::isfinite(*every) && *every > 0))
    throw py::value_error("every must be > 0 (seconds between trajectory rows)");
  const std::size_t columns = 1 + m->states.size() + m->outputs.size();
  // The recording's arrays are held to 2 GiB, as simulate()'s are.
  const double max_rows = 2147483648.0 / (8.0 * static_cast<double>(columns));
  std::vector<std::vector<double>> cols(columns);
  ModelRecording rec;
  rec.every = every.value_or(0);
  rec.sink = [&cols, max_rows](const ModelSample& s) {
    if (static_cast<double>(cols[0].size() + 1) > max_rows)
      throw UsageError(
          "trajectory=True: the recording exceeds the limit of 2147483648 bytes; thin the rows "
          "with every (seconds between rows)");
    std::size_t i = 0;
    cols[i++].push_back(s.t);
    for (double x : s.x) cols[i++].push_back(x);
    for (double y : s.outputs) cols[i++].push_back(y);
  };
  ModelRunResult r;
  {
    py::gil_scoped_release release;
    r = c->Simulate(o, trajectory ? &rec : nullptr);
  }
  if (!r.note.empty()) notes.push_back(r.note);
  const nlohmann::json j = reports::ModelRunJson(*c, o, r);
  py::object traj = py::none();
  if (trajectory) {
    py::dict d;
    std::size_t i = 0;
    d["t"] = Adopt(std::move(cols[i++]));
    for (const StateInfo& s : m->states)
      d[py::str(std::string(s.name))] = Adopt(std::move(cols[i++]));
    for (std::string_view y : m->outputs) d[py::str(std::string(y))] = Adopt(std::move(cols[i++]));
    traj = std::move(d);
  }
  return py::make_tuple(ToPython(j), traj, NotesList(notes));
}

}  // namespace

void AddModelBindings(py::module_& m) {
  m.def("simulate_model", &SimulateModel, py::arg("model"), py::arg("params"), py::arg("options"),
        py::arg("trajectory"), py::arg("every"));
}

}  // namespace obsverify::python
