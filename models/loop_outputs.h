// What the metrics and reports need from a simulated system at one instant.
#pragma once

namespace obsverify {

struct LoopOutputs {
  double e1 = 0;     // tracking error x1 - xd (the metrics' ISE/ITAE integrand)
  double u = 0;      // applied (saturated) input (the ISC integrand)
  double u_raw = 0;  // unsaturated law, the saturation witness
  double v = 0;      // velocity estimate used by the controller
};

}  // namespace obsverify
