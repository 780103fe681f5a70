// The loop's analytic Jacobian comes with the loop (models/closed_loop.h): a file that includes
// the loop and its observers, and not models/closed_loop_jacobian.h, still sees Linearize(), so
// every solver template instantiated for a closed loop is the same code in every translation
// unit. Before, a benchmark file that instantiated the CVODE solver without that header made
// CVODE run difference quotients for the whole obsverify-bench binary under jacobian =
// analytic: two instantiations of one function that differ, of which the linker keeps one.
// This file must not include models/closed_loop_jacobian.h or solvers/simulate*.h.
#include <gtest/gtest.h>

#include "models/closed_loop.h"
#include "models/ii_observer.h"
#include "models/loop_config.h"
#include "models/sta_implicit_observer.h"
#include "models/sta_observer.h"
#include "solvers/integrators/system_concepts.h"

namespace obsverify {
namespace {

static_assert(LinearizableSystem<ClosedLoop<IiObserver>>,
              "the I&I loop's Jacobian must be visible wherever the loop is");
static_assert(LinearizableSystem<ClosedLoop<StaObserver>>,
              "the STA loop's Jacobian must be visible wherever the loop is");
static_assert(LinearizableHybrid<ClosedLoop<StaObserver>>,
              "the STA loop is linearised in its held mode");

TEST(JacobianVisibility, ComesWithTheLoop) {
  // The checks are the static_asserts above; this evaluates one Jacobian through the name the
  // solvers use, so the file is also a link-time user of it.
  LoopConfig c;
  c.scheme = Scheme::kIi;
  const ClosedLoop<IiObserver> loop = MakeIiLoop(c);
  Linearization<ClosedLoop<IiObserver>::kSize> lin{};
  LinearizeFree(loop, 0.0, loop.initial_state(), &lin);
  EXPECT_NE(lin.dfdx[0][1], 0.0);  // dx1'/dx2 = 1
}

}  // namespace
}  // namespace obsverify
