// A loaded model file (models/model_file.h) as a System of the solvers
// (solvers/integrators/system_concepts.h): SimulableSystem, HybridSystem, SlidingSystem and
// LinearizableHybrid, for a file of N states (docs/model_files.md, "Running a model file").
//
// Everything that does not depend on N lives in FileSystemCore (solvers/systems/file_system.cc),
// over plain pointers; FileSystem<N> only adapts it to std::array states, so that the per-size
// translation units (solvers/file_model_run_<N>.cc) instantiate the solvers and nothing else.
//
// The evaluation runs the file's ExpressionProgram on a scratch slot buffer owned by the system
// (sized once at construction, so an evaluation allocates nothing). A system object is used by
// one run on one thread: the buffer is mutable state of a const evaluation.
//
// Modes (models/switching_mode.h): every switch site reachable from the equations (a
// "dynamics" site) is held on one side while CVODE integrates a smooth piece. Witness slots:
//   0, 1                 unused (1.0)
//   2                    the sliding surface s (not sliding), 1 - sigma_eq (sliding)
//   3                    1 (not sliding), 1 + sigma_eq (sliding)
//   4, 5, ...            each other dynamics site in order: its witness (sat: a - 1, a + 1)
// The sign sites of the declared sliding surface are held through Mode::branch, the others
// through Mode::side (indexed by dynamics site). Sites outside the dynamics (in an output or a
// metric only) are never held: in a held evaluation they take their free side.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "models/linearization.h"
#include "models/model_file.h"
#include "models/switching_mode.h"
#include "solvers/integrators/integrand.h"

namespace obsverify {

struct FileMode {
  std::array<std::int8_t, kMaxSwitchSites> side{};  // per dynamics site (SwitchHold's side)
  int branch = 0;        // held sign(s) on the sliding surface, +-1 (0 only while sliding)
  bool sliding = false;  // on s = 0 with Filippov's equivalent value
  friend bool operator==(const FileMode&, const FileMode&) = default;
};

// What the integrand and the tap read at one instant. The outputs for a recording are not
// copied here (up to kMaxModelOutputs of them): the tap re-evaluates at its samples, in the
// mode kept here, so that every evaluation copies only the metric integrands.
struct FileOutputs {
  std::array<double, kMaxModelMetrics> metric{};  // the integrands; unused rows 0
  bool on_invariant = false;                      // lhs == rhs bit for bit
  bool held = false;                              // evaluated in `mode` (else free)
  FileMode mode{};
};

class FileSystemCore {
 public:
  static constexpr int kNumWitnesses = 4 + 2 * kMaxSwitchSites;

  // parameters: one value per file parameter, in file order; n: the state count.
  FileSystemCore(const ModelFile* file, std::span<const double> parameters,
                 ExpressionRealisation realisation, int n);

  const ModelFile& file() const { return *file_; }
  int state_count() const { return n_; }
  bool has_surface() const { return file_->sliding.has_value(); }

  // mode == nullptr: the free right-hand side (sign(0) = 0). dxdt may be null.
  FileOutputs Eval(const FileMode* mode, double t, const double* x, double* dxdt) const;
  // The file's outputs at a sample, evaluated as `y` was (parallel to ModelFile::outputs).
  void OutputsAt(const FileOutputs& y, double t, const double* x, double* outputs) const;

  void Witnesses(const FileMode& mode, double t, const double* x, double* g) const;
  FileMode ModeAt(double t, const double* x) const;
  FileMode AfterWitness(FileMode mode, int slot, int direction) const;
  bool Holds(const FileMode& mode, double t, const double* x) const;

  double Residual(const double* x) const;
  bool Admissible(double t, const double* x) const;
  double Sigma(double t, const double* x) const;
  double Scale(const double* x) const;
  void Project(double* x) const;

  // dfdx[i * n + j] = d f_i / d x_j and dfdt[i] of the held piece (mode == nullptr: free).
  void Jacobian(const FileMode* mode, double t, const double* x, double* dfdx, double* dfdt) const;
  // dgdx[k * n + j], dgdt[k] of the metric integrands, evaluated as `y` was.
  void MetricJacobian(const FileOutputs& y, double t, const double* x, double* dgdx,
                      double* dgdt) const;

 private:
  struct Slopes {
    double plus = 0, minus = 0;  // ds/dt along f+ and f-
  };
  void Load(double t, const double* x) const;
  // The full per-site hold of `mode` (the non-dynamics sites at their last free side).
  SwitchHold HoldOf(const FileMode& mode, double override_value) const;
  // mode == nullptr: free. Held: `override_value` is sigma_eq when sliding; settle: bring the
  // non-dynamics sites to their free side (what the outputs and metrics need).
  void Run(const FileMode* mode, double t, const double* x, double override_value,
           bool settle) const;
  double SigmaOf(const FileMode& mode, double t, const double* x) const;
  // Run(settle) in `mode`, with sigma_eq as the override when it slides.
  void RunSettled(const FileMode* mode, double t, const double* x) const;
  FileMode FreeSides(double t, const double* x) const;
  void RunDual(const SwitchHold* hold, double t, const double* x) const;
  // Re-runs a held evaluation until every non-dynamics site is on its free side.
  void SettleFreeSites(const SwitchHold& hold) const;
  // The rate of the witness of slot `slot` along the field just evaluated by RunDual.
  double Rate(int slot) const;
  Slopes SurfaceSlopes(const FileMode& mode, double t, const double* x) const;

  const ModelFile* file_;
  ExpressionRealisation realisation_;
  int n_, width_;
  std::vector<int> dynamics_;       // site index of each dynamics site (FileMode::side order)
  std::vector<int> witness_;        // per dynamics site: its first witness slot, -1 on the surface
  std::vector<int> witness_owner_;  // per witness slot: dynamics site index, -1 unused
  std::vector<char> surface_site_;  // per site: a sign site of the sliding surface
  std::vector<char> free_site_;     // per site: not a dynamics site
  bool has_free_sites_ = false;
  mutable std::vector<double> slots_, grads_;
  mutable std::vector<std::int8_t> side_;  // per site, the hold being evaluated
  mutable double last_t_ = 0;              // the t of SlidingResidual, SurfaceScale, Project
};

// The first dynamics site that makes the right-hand side itself jump (sign, a comparison, an if
// condition; abs, min, max and sat only bend it), or nullptr.
const SwitchSite* FirstJumpSite(const ModelFile& file);

template <int N>
class FileSystem {
 public:
  static constexpr int kSize = N;
  using State = std::array<double, N>;
  using Mode = FileMode;
  static constexpr int kNumWitnesses = FileSystemCore::kNumWitnesses;

  FileSystem(const ModelFile* file, std::span<const double> parameters,
             ExpressionRealisation realisation, const State& x0)
      : core_(file, parameters, realisation, N), x0_(x0) {}

  const FileSystemCore& core() const { return core_; }
  const State& initial_state() const { return x0_; }

  FileOutputs Evaluate(double t, const State& x, State* dxdt) const {
    return core_.Eval(nullptr, t, x.data(), dxdt != nullptr ? dxdt->data() : nullptr);
  }
  FileOutputs EvaluateInMode(const Mode& m, double t, const State& x, State* dxdt) const {
    return core_.Eval(&m, t, x.data(), dxdt != nullptr ? dxdt->data() : nullptr);
  }
  void CalcWitnesses(const Mode& m, double t, const State& x,
                     std::span<double, kNumWitnesses> g) const {
    core_.Witnesses(m, t, x.data(), g.data());
  }
  Mode ModeAt(double t, const State& x) const { return core_.ModeAt(t, x.data()); }
  Mode ModeAfterWitness(Mode m, int slot, int direction) const {
    return core_.AfterWitness(m, slot, direction);
  }
  bool ModeHolds(const Mode& m, double t, const State& x) const {
    return core_.Holds(m, t, x.data());
  }

  bool HasSwitchingSurface() const { return core_.has_surface(); }
  double SlidingResidual(const State& x) const { return core_.Residual(x.data()); }
  bool SlidingAdmissible(double t, const State& x) const { return core_.Admissible(t, x.data()); }
  double EquivalentSigma(double t, const State& x) const { return core_.Sigma(t, x.data()); }
  double NextExcursion(double t, const State& x) const {
    return SlidingAdmissible(t, x) ? 0.0 : std::numeric_limits<double>::infinity();
  }
  double SurfaceScale(const State& x) const { return core_.Scale(x.data()); }
  void ProjectOntoSlidingSet(State* x) const { core_.Project(x->data()); }

 private:
  FileSystemCore core_;
  State x0_;
};

// The Jacobian of the held piece (docs/model_files.md, "Running a model file"): forward-mode
// derivatives of the same instructions, width N + 1 (the states, then t).
template <int N>
void Linearize(const FileSystem<N>& s, const FileMode& mode, double t,
               const typename FileSystem<N>::State& x, Linearization<N>* lin) {
  *lin = {};
  std::array<double, N * N> dfdx;
  s.core().Jacobian(&mode, t, x.data(), dfdx.data(), lin->dfdt.data());
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) lin->dfdx[i][j] = dfdx[i * N + j];
}

// The file's metrics as the run's integrand: q' = the metric slots (unused rows 0), with their
// forward-mode gradients for rosenbrock4's quadrature rows.
template <int N>
struct FileIntegrand {
  static constexpr int kSize = kMaxModelMetrics;
  const FileSystem<N>* system = nullptr;

  std::array<double, kSize> operator()(double /*t*/, const FileOutputs& y) const {
    return y.metric;
  }
  template <class State, int kN>
  void Linearize(double t, const State& x, const FileOutputs& y, const Linearization<kN>& /*lin*/,
                 IntegrandJacobian<kSize, kN>* jac) const {
    std::array<double, kSize * kN> dgdx;
    system->core().MetricJacobian(y, t, x.data(), dgdx.data(), jac->dgdt.data());
    for (int k = 0; k < kSize; ++k)
      for (int j = 0; j < kN; ++j) jac->dgdx[k][j] = dgdx[k * kN + j];
  }
};

}  // namespace obsverify
