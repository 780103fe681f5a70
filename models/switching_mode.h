// Discrete mode of a closed loop with switching surfaces (Drake's witness functions, the
// "held branch" of hybrid-system integration).
//
// The free right-hand side f(t, x) of the loop is smooth except on a few surfaces: the
// saturation corners u_raw = +-u_max and, for the sign STA, eo = 0 where sign(eo) jumps.
// An event-locating solver integrates instead f_m(t, x), the right-hand side with every branch
// HELD at the mode m it had at the start of the interval: f_m is the smooth extension of one
// piece of f, so the solver's error control and Newton iteration see a smooth function. Witness
// functions g_m(t, x) tell the solver where the held mode stops being the right one; at a zero
// the solver stops, asks the model for the mode on the new side and restarts.
//
// Witness slots of ClosedLoop (fixed count, so a solver sets them up once):
//   0: u_raw - u_max            crossing up: saturation +1; down: back to 0
//   1: u_raw + u_max            crossing down: saturation -1; up: back to 0
//   2: eo (sign STA, not sliding)           crossing sets branch = direction
//      1 - sigma_eq (sign STA, sliding)     zero: leave sliding with branch +1
//   3: 1 (inactive, not sliding)
//      1 + sigma_eq (sign STA, sliding)     zero: leave sliding with branch -1
// Observers without a discontinuity (I&I, boundary-layer STA) have slots 2, 3 inactive (the
// I&I loop has no slot 2, 3 at all).
#pragma once

namespace obsverify {

struct SwitchingMode {
  int saturation = 0;    // -1: u = -u_max, 0: u = u_raw, +1: u = +u_max
  int branch = 0;        // held sign(eo) of the sign STA, +-1 (0 only while sliding)
  bool sliding = false;  // sign STA on its second-order sliding set eo = 0, eo' = 0 (Filippov)

  friend bool operator==(const SwitchingMode&, const SwitchingMode&) = default;
};

// Witness slot numbers (see the table above).
inline constexpr int kWitnessSaturationHigh = 0;
inline constexpr int kWitnessSaturationLow = 1;
inline constexpr int kWitnessSurface = 2;     // eo, or 1 - sigma_eq while sliding
inline constexpr int kWitnessSlidingLow = 3;  // 1 + sigma_eq while sliding

}  // namespace obsverify
