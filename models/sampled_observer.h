// An observer as the rig runs it: a system in its own states z, driven by the measured position
// y and the applied input u, both held over one sample interval. One explicit Euler step of
// this system per sample is exactly the rig's 500 Hz update (docs/model.md §1.7); integrating it
// with an accurate solver instead shows what the Euler discretisation of the observer costs.
//
// The controller of the rig is the certainty-equivalent law of docs/model.md §1.3 on the observer's
// estimate at the sample, saturated to the duty limit (ControlAt). The synthesiser and the
// replay use these two pieces, so a replay of the observer a log was made with recomputes its
// duty column exactly.
#pragma once

#include <array>
#include <cmath>
#include <span>

#include "models/control_law.h"
#include "models/plant.h"
#include "models/reference.h"

namespace obsverify {

template <class Observer>
class SampledObserver {
 public:
  static constexpr int kSize = Observer::kStates;
  using State = std::array<double, kSize>;

  explicit SampledObserver(const Observer& observer) : observer_(observer) {}

  const Observer& observer() const { return observer_; }
  void set_inputs(double y, double u) {
    y_ = y;
    sin_y_ = std::sin(y);
    u_ = u;
  }

  ObserverEstimate Estimate(double y, const State& z) const {
    return observer_.Estimate(y, std::span<const double, kSize>(z));
  }

  void operator()(const State& z, State& dzdt, double /*t*/) const {
    const std::span<const double, kSize> zs(z);
    const ObserverEstimate est = observer_.Estimate(y_, zs);
    observer_.Derivatives(y_, sin_y_, u_, zs, est, std::span<double, kSize>(dzdt));
  }

 private:
  Observer observer_;
  double y_ = 0, sin_y_ = 0, u_ = 0;
};

// Duty the rig's controller sends at a sample: law on (y, estimate, reference), saturated.
inline double ControlAt(const PlantParams& model, const ControlGains& gains, double y,
                        const ObserverEstimate& est, const ReferenceSample& r) {
  return Saturate(CertaintyEquivalentControl(model, gains, y, std::sin(y), est, r), model.u_max);
}

}  // namespace obsverify
