// The solver names SystemAdvancer (solvers/system_advancer.h) accepts, without its heavy
// includes, for option validation.
#pragma once

#include <algorithm>
#include <array>
#include <string_view>

namespace obsverify {

inline constexpr std::array<std::string_view, 4> kAdvanceSolvers{"cvode-bdf", "cvode-adams",
                                                                 "dopri5", "cash-karp54"};
inline bool IsAdvanceSolver(std::string_view name) {
  return std::find(kAdvanceSolvers.begin(), kAdvanceSolvers.end(), name) != kAdvanceSolvers.end();
}

}  // namespace obsverify
