// Analytic Jacobian of the closed loop in a held mode (models/switching_mode.h), derived by
// hand from the equations of docs/model.md §1 and checked against finite differences in the tests.
// rosenbrock4 uses it (with df/dt) and so does CVODE's Newton iteration.
//
// State x = (x1, x2, z), q = (x1, z) the arguments of the observer and of the control law.
//   Control law (eq. control), e1 = x1 - xd, est = (v, thh1, thh2)(x1, z):
//     u_raw = thh1 v + thh2 tanh(vt v) + mlg sin x1 + J (xd'' - kp e1 - kv (v - xd'))
//     du/dq_j = (thh1 + thh2 vt sech^2(vt v) - J kv) dv/dq_j + v dthh1/dq_j
//               + tanh(vt v) dthh2/dq_j + [j = x1] (mlg cos x1 - J kp),     du/dx2 = 0
//     du/dt   = J (xd''' + kp xd' + kv xd'')
//   In a saturated mode u = +-u_max: all of the above are 0.
//   Plant (eq. plant):  f1 = x2,  f2 = (u - th1 x2 - th2 tanh(vt x2) - mlg sin x1) / J
//     df2/dx1 = (du/dx1 - mlg cos x1) / J,  df2/dx2 = -(th1 + th2 vt sech^2(vt x2)) / J,
//     df2/dz = (du/dz) / J,  df2/dt = (du/dt) / J
//   Observer dz = g(q, u): dg/dx = dg/dq + dg/du du/dx, dg/dt = dg/du du/dt.
//   Sliding (sign STA on eo = 0, e2 = 0): the observer rows are copies of the plant rows,
//   exactly as in EvaluateInMode().
#pragma once

#include <cmath>
#include <span>

#include "models/closed_loop.h"
#include "models/exact_tails.h"
#include "models/linearization.h"
#include "models/observer_partials.h"

namespace obsverify {

template <class Observer>
void Linearize(const ClosedLoop<Observer>& loop, const SwitchingMode& mode, double t,
               const typename ClosedLoop<Observer>::State& x,
               Linearization<ClosedLoop<Observer>::kSize>* lin) {
  constexpr int K = Observer::kStates;
  constexpr int N = ClosedLoop<Observer>::kSize;
  const PlantParams& p = loop.plant();
  const ControlGains& g = loop.gains();
  const double x1 = x[0], x2 = x[1];
  const std::span<const double, K> z(x.data() + 2, K);
  const ReferenceSample r = loop.reference().At(t);
  const double sin_x1 = std::sin(x1), cos_x1 = std::cos(x1);
  const ObserverEstimate est = loop.observer().Estimate(x1, z);
  const LoopOutputs out = loop.EvaluateInMode(mode, t, x, nullptr);

  ObserverPartials<K> op;
  loop.observer().Partials(x1, sin_x1, cos_x1, out.u, z, est, &op);

  *lin = {};
  // u as a function of q = (x1, z) and t.
  std::array<double, 1 + K> du_dq{};
  double du_dt = 0;
  if (mode.saturation == 0) {
    const double tv = Tanh(p.vt * est.v);
    const double du_dv = est.thh1 + est.thh2 * p.vt * (1.0 - tv * tv) - p.J * g.kv;
    for (int j = 0; j <= K; ++j) {
      du_dq[j] = du_dv * op.dest[0][j] + est.v * op.dest[1][j] + tv * op.dest[2][j];
    }
    du_dq[0] += p.mlg * cos_x1 - p.J * g.kp;
    du_dt = p.J * (loop.reference().Jerk(t) + g.kp * r.xd_dot + g.kv * r.xd_ddot);
  }
  // Map q-indices to state indices: q_0 = x1 -> 0, q_j = z_{j-1} -> j + 1.
  auto state_index = [](int j) { return j == 0 ? 0 : j + 1; };
  for (int j = 0; j <= K; ++j) lin->dudx[state_index(j)] = du_dq[j];
  lin->dudt = du_dt;
  lin->de1dx[0] = 1.0;
  lin->de1dt = -r.xd_dot;

  // Plant rows.
  lin->dfdx[0][1] = 1.0;
  const double th = Tanh(p.vt * x2);
  for (int c = 0; c < N; ++c) lin->dfdx[1][c] = lin->dudx[c] / p.J;
  lin->dfdx[1][0] -= p.mlg * cos_x1 / p.J;
  lin->dfdx[1][1] = -(p.th1 + p.th2 * p.vt * (1.0 - th * th)) / p.J;
  lin->dfdt[1] = du_dt / p.J;

  if (mode.sliding && loop.HasSwitchingSurface()) {
    for (int i = 0; i < K; ++i) {
      lin->dfdx[2 + i] = lin->dfdx[i];
      lin->dfdt[2 + i] = lin->dfdt[i];
    }
    return;
  }
  // Observer rows.
  for (int i = 0; i < K; ++i) {
    for (int j = 0; j <= K; ++j) lin->dfdx[2 + i][state_index(j)] = op.dg[i][j];
    for (int c = 0; c < N; ++c) lin->dfdx[2 + i][c] += op.dg_du[i] * lin->dudx[c];
    lin->dfdt[2 + i] = op.dg_du[i] * du_dt;
  }
}

}  // namespace obsverify
