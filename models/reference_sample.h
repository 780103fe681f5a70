// One sample of a reference trajectory: xd and its first two derivatives (docs/model.md §1.2).
#pragma once

namespace obsverify {

struct ReferenceSample {
  double xd = 0;
  double xd_dot = 0;
  double xd_ddot = 0;
};

}  // namespace obsverify
