// Named arithmetic of the paper, computed by the project's own study code (pole analysis,
// gain-ratio check, Levant–Moreno gains), so an arithmetic claim tests that code rather than
// a retyped formula. A formula is "family.field" with named numeric arguments:
//
//   poles.{p1, p2, p1_abs, p1_abs_re, zeta, omega_n, spread, ise_nom, ise_nom_modal,
//          ise_dominant, euler_h_max_p1, euler_h_max_p2, friction_stiffness,
//          euler_h_max_friction}                       args kp, kv [, e0, de0]
//   poles.kv_for_slow_pole    kv at which s^2 + kv s + kp has its slow root at -a;  args kp, a
//   gains.{implied_L, required_kp, ratio, excess}      args alpha1, alpha2
//   gains.levant_ratio        1.5 / sqrt(1.1)                                       no args
//   sta.{kps, kis}            Levant–Moreno gains 1.5 sqrt(L), 1.1 L               args L
//   ii.pole                   -(th1 + k1) / J, the damping pole of eq. (iierr)     args [k1]
//   ii.kp_eff                 kp + kv k1 / J (section 4's hypothesis)             args kp, kv [,
//   k1]
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace obsverify {

using FormulaArgs = std::map<std::string, double, std::less<>>;

// Checks the name and the argument names (used when a file is loaded).
bool CheckFormula(std::string_view name, const FormulaArgs& args, std::string* error);

std::optional<double> EvaluateFormula(std::string_view name, const FormulaArgs& args,
                                      std::string* error);

}  // namespace obsverify
