// What a tracking log says about the controller that ran: the reference at every sample and
// ISE, ITAE, ISC of the recorded (counts -> rad, duty) sequence, by the trapezoidal rule on the
// recorded time grid, e1 = q - ref, u = duty, ITAE weighted by absolute t (docs/model.md §2).
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include "models/reference.h"
#include "replay/rig_log.h"
#include "solvers/simulation_result.h"

namespace obsverify {

// xd, xd', xd'' at each sample: xd from the ref column when there is one, else from the
// reference named in the metadata; the derivatives analytically when the metadata names the
// reference, else by smoothed differentiation of the ref column. nullopt when the log has
// neither (an identification log).
std::optional<std::vector<ReferenceSample>> LogReference(const RigLog& log);

// Over the samples with t >= t_from (default: the whole log). nullopt without a reference.
std::optional<Metrics> LogTrackingMetrics(const RigLog& log,
                                          double t_from = -std::numeric_limits<double>::infinity());

}  // namespace obsverify
