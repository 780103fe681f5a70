"""obsverify from Python: the command line's runs as functions (docs/extending.md, section 3).

Every function takes the CLI's options as keyword arguments with the CLI's defaults (docs/cli.md)
and returns what ``obsverify <command> --json`` prints, as plain dicts and lists (ready for
``pandas.DataFrame``). Bad arguments raise ValueError with the CLI's message. The runs release
the GIL, so Python threads can run several at once.
"""

from numbers import Real

from . import _core

__all__ = ["simulate", "converge", "roundoff", "study", "verify", "solvers", "Result"]

_TRAJECTORY = ("t", "x1", "x2", "xh", "u", "e1", "eo")


class Result(dict):
    """A simulate() result: the CLI's JSON keys (ise, itae, isc, steps, status, config, ...) by
    item or attribute, and with trajectory=True the NumPy arrays t, x1, x2, xh, u, e1, eo
    (attributes, and all of them as the dict ``trajectory``)."""

    def __init__(self, values, trajectory):
        super().__init__(values)
        self.trajectory = trajectory

    def __getattr__(self, name):
        if self.trajectory is not None and name in self.trajectory:
            return self.trajectory[name]
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    @property
    def ok(self):
        return self["status"] == "ok"


def _list(value):
    # The CLI's "a,b" text; repr() is the shortest exact decimal, so the C++ side parses back the
    # same double the caller gave.
    if value is None or isinstance(value, str):
        return value
    if isinstance(value, Real):
        value = [value]
    return ",".join(repr(float(v)) for v in value)


def _loop(scheme, kp, kv, dt, L, nu, T, t_from, xh2_0, eo_0, prior, thh_0, k1, gamma, solver,
          rtol, atol, plant_solver, max_steps, plant, reference):
    return {
        "scheme": scheme, "kp": float(kp), "kv": float(kv), "dt": dt, "L": L, "nu": nu,
        "T": float(T), "t_from": float(t_from), "xh2_0": float(xh2_0), "eo_0": eo_0,
        "prior": _list(prior), "thh_0": _list(thh_0), "k1": k1,
        "gamma": _list(gamma), "solver": solver, "rtol": rtol, "atol": atol,
        "plant_solver": plant_solver, "max_steps": max_steps, "plant": plant,
        "reference": reference,
    }


def simulate(scheme, kp, kv, *, dt=None, L=None, nu=None, T=60.0, t_from=0.0, xh2_0=0.0,
             eo_0=None, prior=None, thh_0=None, k1=None, gamma=None, solver="euler", rtol=None,
             atol=None, plant_solver=None, max_steps=None, plant="pendulum", reference=None,
             trajectory=False, every=0.0):
    """One closed loop: ``obsverify simulate --json`` (docs/cli.md). None means the CLI's
    default (prior: the true friction, thh_0 0,0, gamma 0.03,1, nu 5, k1 1, rtol/atol
    1e-8/1e-10). trajectory=True records every step (or every ``every`` seconds)."""
    kw = _loop(scheme, kp, kv, dt, L, nu, T, t_from, xh2_0, eo_0, prior, thh_0, k1, gamma,
               solver, rtol, atol, plant_solver, max_steps, plant, reference)
    values, traj = _core.simulate(kw, bool(trajectory), float(every))
    return Result(values, traj)


def converge(scheme, kp, kv, *, dts=(1e-3, 5e-4, 2.5e-4, 1.25e-4), reference="cvode-bdf",
             threads=0, L=None, nu=None, T=60.0, t_from=0.0, xh2_0=0.0, eo_0=None, prior=None,
             thh_0=None, k1=None, gamma=None, solver="euler", rtol=None, atol=None,
             plant_solver=None, max_steps=None, plant="pendulum", trajectory_kind=None):
    """Step convergence: ``obsverify converge --json`` (rows, observed order, Richardson, GCI,
    reference). reference=None or "none": no reference run. trajectory_kind is the CLI's
    --trajectory (paper | multisine)."""
    kw = _loop(scheme, kp, kv, None, L, nu, T, t_from, xh2_0, eo_0, prior, thh_0, k1, gamma,
               solver, rtol, atol, plant_solver, max_steps, plant, trajectory_kind)
    return _core.converge(kw, _list(dts), reference or "none", int(threads))


def roundoff(scheme, kp, kv, *, realisations="plain,fused,order-b,order-c", kicks="eo,x2,xh2",
             magnitudes="ulp,1e-15,1e-14,1e-13,1e-12", scale=1.0, match="", threads=0,
             dt=None, L=None, nu=None,
             T=60.0, t_from=0.0, xh2_0=0.0, eo_0=None, prior=None, thh_0=None, k1=None,
             gamma=None, solver="euler", rtol=None, atol=None, plant_solver=None,
             max_steps=None, plant="pendulum", reference=None):
    """Round-off ensemble: ``obsverify roundoff --json``."""
    kw = _loop(scheme, kp, kv, dt, L, nu, T, t_from, xh2_0, eo_0, prior, thh_0, k1, gamma,
               solver, rtol, atol, plant_solver, max_steps, plant, reference)
    return _core.roundoff(kw, str(realisations), str(kicks), str(magnitudes), float(scale),
                          str(match), int(threads))


def study(*paths, threads=0):
    """Study files (TOML, docs/study_format.md): ``obsverify study --json``."""
    if len(paths) == 1 and not isinstance(paths[0], str):
        paths = tuple(paths[0])
    return _core.study([str(p) for p in paths], int(threads))


def verify(*, data=None, threads=0):
    """Every claim of the paper with its verdict: ``obsverify verify --json``; data is the
    folder with claims.toml and studies/ ($OBSVERIFY_DATA, else the source's data/)."""
    return _core.verify(str(data) if data is not None else "", int(threads))


def solvers():
    """The registered solvers and what they can do, as in the README's solver table."""
    return _core.solvers()
