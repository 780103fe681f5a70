// No heap allocation per step: every solver's allocations are counted (global operator new of
// this test binary) for a run of T and of 2T; with twice the steps the count must not grow.
// What a run allocates once (the CVODE memory, rosenbrock4's ublas storage, the result's
// strings) is the same for both.
//
// The one exception is inside Boost: odeint's rosenbrock4 forms its matrix with ublas
// `m_jac += 1/(gamma h) I`, and ublas's matrix::operator+= builds a temporary matrix. That is
// exactly one allocation per step attempt (n^2 doubles), which the test pins down.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include "models/loop_config.h"
#include "solvers/loop/simulate.h"
#include "solvers/solver_registry.h"
#include "tests/solver_test_configs.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// GCC pairs the replaced operator delete's free() with the operator new it sees at a call site
// and warns (-Wmismatched-new-delete); here new is malloc, so free is the matching release.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace obsverify {
namespace {

struct Counted {
  long allocations;
  SolverStatistics stats;
};

Counted AllocationsOf(const LoopConfig& c, const SimulationOptions& o) {
  const long before = g_allocations.load();
  const SimulationResult r = Simulate(c, o);
  const long n = g_allocations.load() - before;
  EXPECT_TRUE(r.ok()) << o.solver << ": " << r.message;
  return {n, r.stats};
}

class Allocation : public ::testing::TestWithParam<std::string> {};

TEST_P(Allocation, DoesNotGrowWithTheNumberOfSteps) {
  // The smooth I&I loop, with its saturation events for CVODE.
  LoopConfig ii;
  ii.scheme = Scheme::kIi;
  ii.gains = {1600, 1100};
  SimulationOptions o;
  o.solver = GetParam();
  o.dt = 1e-3;
  o.T = 1;
  const Counted a = AllocationsOf(ii, o);
  o.T = 2;
  const Counted b = AllocationsOf(ii, o);
  EXPECT_GT(b.stats.steps, a.stats.steps);
  if (GetParam() == "rosenbrock4") {
    EXPECT_EQ(b.allocations - a.allocations, b.stats.jac_evals - a.stats.jac_evals);
  } else {
    EXPECT_EQ(a.allocations, b.allocations) << GetParam();
  }
}

INSTANTIATE_TEST_SUITE_P(Registered, Allocation,
                         ::testing::ValuesIn(testing::RegisteredSolverNames()),
                         testing::SolverParamName());

}  // namespace
}  // namespace obsverify
