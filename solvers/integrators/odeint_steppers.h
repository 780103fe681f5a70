// The one place that includes Boost.Odeint's steppers.
//
// Odeint's generic Runge–Kutta steppers keep scratch std::arrays (m_F, m_x_tmp) that are
// default-initialised, i.e. indeterminate until the first step writes them; constructing a
// controlled stepper copies such a fresh stepper, and GCC's middle-end then reports
// -W(maybe-)uninitialized at that copy, inside the Boost header, after inlining it into our
// code. The copied scratch values are never read before being written, so the warning is
// silenced for these headers only (diagnostic state is looked up at the warning's location).
#pragma once

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/euler.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_cash_karp54.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#pragma GCC diagnostic pop
