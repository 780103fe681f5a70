// Operation orders of the observer's model acceleration (docs/model.md §4, realisations). The
// observer evaluates the right-hand side of (M2),
//   f = (u - a1 q' - a2 tanh(vt q') - mlg sin q) / J,
// with its own friction pair. Every order below is the same expression up to associativity
// and distributivity; they differ only in rounding. The plant order is the default and calls
// the plant's own Acceleration(), which is what makes eo = 0 an exact invariant of the
// discrete sign STA (§1.4); the other orders break that invariant by round-off, as an
// implementation whose observer is written down independently of its plant would.
//
// An order is a type (a template parameter of the observers), chosen once per run, so the
// hot loop has no branch on it and the default type is the code as it always was.
#pragma once

#include "models/plant.h"

namespace obsverify {

// "plain": the plant's order, bit for bit.
struct PlantOrder {
  static double Acceleration(const PlantParams& p, double sin_q, double qdot, double tanh_vt_qdot,
                             double u, double a1, double a2) {
    return obsverify::Acceleration(p, sin_q, qdot, tanh_vt_qdot, u, a1, a2);
  }
};

// "order-b": the input divided on its own, the friction and gravity torques summed first.
//   f = u/J - (a1 q' + a2 tanh(vt q') + mlg sin q)/J
struct ObserverOrderB {
  static double Acceleration(const PlantParams& p, double sin_q, double qdot, double tanh_vt_qdot,
                             double u, double a1, double a2) {
    return u / p.J - (a1 * qdot + a2 * tanh_vt_qdot + p.mlg * sin_q) / p.J;
  }
};

// "order-c": gravity taken off the input first, the two friction terms summed in reverse.
//   f = ((u - mlg sin q) - (a2 tanh(vt q') + a1 q')) / J
struct ObserverOrderC {
  static double Acceleration(const PlantParams& p, double sin_q, double qdot, double tanh_vt_qdot,
                             double u, double a1, double a2) {
    return ((u - p.mlg * sin_q) - (a2 * tanh_vt_qdot + a1 * qdot)) / p.J;
  }
};

}  // namespace obsverify
