// Shared by the solver tests: every registered solver as a test parameter, and the paper's
// Panel B sign-STA configuration (the run that leaves and re-enters its sliding set).
#pragma once

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "models/loop_config.h"
#include "solvers/solver_registry.h"

namespace obsverify::testing {

inline std::vector<std::string> RegisteredSolverNames() {
  std::vector<std::string> names;
  for (const SolverInfo& s : Solvers()) names.emplace_back(s.name);
  return names;
}

// GoogleTest parameter names allow [A-Za-z0-9_] only.
struct SolverParamName {
  template <class Info>
  std::string operator()(const Info& info) const {
    std::string n = info.param;
    std::replace(n.begin(), n.end(), '-', '_');
    return n;
  }
};

// Paper Panel B, STA + sign: kp = 6400, kv = 160, L = 40, wrong start xh2(0) = 2 rad/s and
// prior (0.01, 0.01).
inline LoopConfig PanelBSign() {
  LoopConfig c;
  c.scheme = Scheme::kStaSign;
  c.gains = {6400, 160};
  c.L = 40;
  c.xh2_0 = 2;
  c.prior = std::array<double, 2>{0.01, 0.01};
  return c;
}

}  // namespace obsverify::testing
