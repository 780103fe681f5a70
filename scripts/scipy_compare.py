#!/usr/bin/env python3
"""scipy.integrate.solve_ivp on the I&I closed loop against obsverify's cvode-bdf, at matched error.

Not run by the tests (python3-scipy is not a dependency). The loop is written here from the
equations of docs/model.md §1.1-1.6 (as tests/independent/plain_closed_loop.h states them), with
ISE and ISC appended as two quadrature states. The error of each run is |ISE - ISE_ref| / ISE_ref,
ISE_ref from `obsverify simulate --solver cvode-bdf --rtol 1e-12` (started without a shell). For
each method the loosest rtol of the ladder that reaches the target error is reported, with its
CPU time, right-hand-side and Jacobian evaluations; a run that exceeds --budget seconds of CPU is
stopped and reported with the time it reached.

  python3 scripts/scipy_compare.py --binary build/obsverify [--target 1e-6] [--T 60]
"""
import argparse
import json
import math
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

J, TH1, TH2, MLG, VT, UMAX = 0.7013, 5.317, 11.6403, 14.11, 330.0, 200.0
KP, KV, K1, G1, G2 = 1600.0, 1100.0, 1.0, 0.03, 1.0


def lncosh(z):
    a = abs(z)
    return a + math.log1p(math.exp(-2.0 * a)) - math.log(2.0)


def reference(t):
    e = math.exp(-2.0 * t ** 3)
    s, c = math.sin(7.0 * t), math.cos(7.0 * t)
    xd = 0.3 * (1.0 - e * s)
    dxd = -0.3 * e * (7.0 * c - 6.0 * t * t * s)
    ddxd = -0.3 * e * ((36.0 * t ** 4 - 12.0 * t - 49.0) * s - 84.0 * t * t * c)
    return xd, dxd, ddxd


class Budget(Exception):
    pass


def make_rhs(budget, reached):
    start = time.process_time()

    def rhs(t, y):
        if time.process_time() - start > budget:
            raise Budget()
        reached[0] = t
        x1, x2, x2i, thi1, thi2 = y[:5]
        xh2 = x2i + K1 / J * x1
        thh1 = thi1 - G1 * (x2i * x1 + K1 * x1 * x1 / (2.0 * J))
        thh2 = thi2 - G2 * J / (K1 * VT) * (lncosh(VT * xh2) - lncosh(VT * x2i))
        xd, dxd, ddxd = reference(t)
        e1 = x1 - xd
        u = thh1 * xh2 + thh2 * math.tanh(VT * xh2) + MLG * math.sin(x1) + J * (
            ddxd - KP * e1 - KV * (xh2 - dxd))
        u = min(max(u, -UMAX), UMAX)
        dx2 = (u - TH1 * x2 - TH2 * math.tanh(VT * x2) - MLG * math.sin(x1)) / J
        dx2i = (u - thh1 * xh2 - thh2 * math.tanh(VT * xh2) - MLG * math.sin(x1)) / J - K1 / J * xh2
        dthi1 = G1 * xh2 * xh2 + G1 * x1 * dx2i
        dthi2 = G2 * math.tanh(VT * xh2) * xh2 + G2 * (J / K1) * (
            math.tanh(VT * xh2) - math.tanh(VT * x2i)) * dx2i
        return [x2, dx2, dx2i, dthi1, dthi2, e1 * e1, u * u]

    return rhs


def cvode_reference(binary, T):
    argv = [binary, "simulate", "--scheme", "ii", "--kp", "1600", "--kv", "1100", "--solver",
            "cvode-bdf", "--rtol", "1e-12",
            "--atol", "1e-14", "--T", str(T), "--json"]
    out = subprocess.run(argv, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", default="build/obsverify")
    ap.add_argument("--target", type=float, default=1e-6)
    ap.add_argument("--T", type=float, default=60.0)
    ap.add_argument("--budget", type=float, default=60.0, help="CPU seconds per run")
    ap.add_argument("--methods", default="LSODA,BDF,Radau,RK45,DOP853")
    a = ap.parse_args()
    ref = cvode_reference(a.binary, a.T)
    ise_ref = ref["metrics"]["ise"] if "metrics" in ref else ref["ise"]
    # x2I(0) = -(k1/J) x1(0) = 0, thI(0) = thh(0) - beta(0, 0) = 0.
    y0 = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    print(f"ISE_ref = {ise_ref:.15g} (cvode-bdf rtol 1e-12), target error {a.target:g}, T = {a.T:g}")
    print(f"{'method':<8} {'rtol':>8} {'ise_err':>10} {'cpu_s':>9} {'nfev':>9} {'njev':>7} note")
    for m in a.methods.split(","):
        for rtol in [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]:
            reached = [0.0]
            t0 = time.process_time()
            try:
                sol = solve_ivp(make_rhs(a.budget, reached), (0.0, a.T), y0, method=m, rtol=rtol,
                                atol=rtol * 1e-2)
            except Budget:
                print(f"{m:<8} {rtol:>8.0e} {'-':>10} {time.process_time() - t0:>9.2f} {'-':>9} "
                      f"{'-':>7} stalled at t = {reached[0]:.4g} s")
                break
            cpu = time.process_time() - t0
            err = abs(sol.y[5, -1] - ise_ref) / ise_ref if sol.success else float("nan")
            print(f"{m:<8} {rtol:>8.0e} {err:>10.2e} {cpu:>9.2f} {sol.nfev:>9d} {sol.njev:>7d} "
                  f"{'' if sol.success else sol.message}")
            sys.stdout.flush()
            if sol.success and err <= a.target:
                break


if __name__ == "__main__":
    main()
