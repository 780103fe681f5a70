// The one solver registry. Solvers are chosen by name from a plain options struct (Drake's
// IntegratorConfig pattern); the name is parsed here, once, into a SolverId with its kind and
// capabilities, and every dispatcher (SimulateSystem, SystemAdvancer, rig replay) switches on
// the id. No other file compares solver names.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace obsverify {

enum class SolverId {
  kEuler,
  kOdeintEuler,
  kRk4,
  kDopri5,
  kCashKarp54,
  kRosenbrock4,
  kCvodeBdf,
  kCvodeAdams,
  kSampled,
};

enum class SolverKind {
  kFixedStep,  // a grid of --dt (docs/model.md §2, Euler at h and the other fixed-step ones)
  kAdaptive,   // error-controlled steps, metrics as quadratures
  kSampled,    // controller at --dt, plant by an advance solver
};

struct SolverInfo {
  std::string_view name;
  SolverId id;
  SolverKind kind;
  bool fixed_step = false;       // needs --dt
  bool uses_tolerances = false;  // reads --rtol/--atol
  // Integrates an arbitrary odeint-signature system over an interval (SystemAdvancer): a
  // plant solver of `sampled` and a replay solver.
  bool advances_intervals = false;
  // One fixed step per interval, whatever its length (replay's "the rig's update").
  bool one_step_per_interval = false;
  std::string_view description;
};

std::span<const SolverInfo> Solvers();
const SolverInfo* FindSolver(std::string_view name);
std::optional<SolverId> ParseSolver(std::string_view name);
const SolverInfo& Info(SolverId id);
inline std::string_view SolverName(SolverId id) { return Info(id).name; }

// The solvers with advances_intervals, default plant solver first (the order of messages).
std::span<const SolverId> AdvanceSolvers();
// Their names as "a, b, c", for messages.
std::string AdvanceSolverNames();
bool IsAdvanceSolver(std::string_view name);

}  // namespace obsverify
