// The paper's rig (docs/model.md §1.7, §5): the identified tanh model of the Pololu 37D drive
// and the tracking law and observer gains of its experiments. Every default that means "the
// paper's rig" (PlantParams::Rig, RigPlantParams, the rig-log synthesiser, replay, and the help
// texts that quote them) reads it from here, so the numbers are written once.
#pragma once

#include <array>

namespace obsverify {

struct RigParameters {
  // J q'' + b q' + c tanh(vt q') = u, u = duty in [-u_max, u_max] (paper section
  // "Experimental validation").
  double J = 0.0287;
  double b = 0.1102;
  double c = 0.1584;
  double vt = 20;
  double u_max = 1;
  // Tracking law and observers of the hardware experiments (paper Table 7).
  double kp = 400;
  double kv = 40;
  double L = 40;
  double nu = 5;
  double k1 = 1;
  std::array<double, 2> gamma{0.03, 1.0};
  std::array<double, 2> thh_0{0.0, 0.0};
};

inline constexpr RigParameters kPaperRig{};

}  // namespace obsverify
