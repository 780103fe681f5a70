"""obsverify from Python: the command line's runs as functions (docs/extending.md, section 3).

Every function takes the CLI's options as keyword arguments with the CLI's defaults (docs/cli.md);
the loop's are generated from the parameter tables (parameters(), docs/parameters.md). Each returns
what ``obsverify <command> --json`` prints, as plain dicts and lists (ready for
``pandas.DataFrame``). A bad value raises ValueError with the CLI's message; an argument of the
wrong type (a string or a bool for a number, a float for an integer, None for a required string)
raises TypeError. The CLI's notes (an option that has no effect) are issued as ``Note`` warnings,
and simulate() also returns them as ``Result.notes``. The runs release the GIL, so Python threads
can run several at once; Ctrl-C stops a study(), verify(), roundoff() or converge() between its
jobs. study(), verify() and roundoff() refuse work beyond the CLI's limits (docs/cli.md §1)
before anything runs; max_runs and max_total_steps raise them, as --max-runs and
--max-total-steps do.
"""

import inspect
import os
import warnings
from numbers import Integral, Real

from . import _core

__all__ = ["simulate", "converge", "roundoff", "study", "verify", "solvers", "parameters", "models",
           "Result", "Note"]

_TRAJECTORY = ("t", "x1", "x2", "xh", "u", "e1", "eo")
_LONG = (-2**63, 2**63 - 1)
_INT = (-2**31, 2**31 - 1)


class Note(UserWarning):
    """A note of the CLI (``obsverify: note: ...`` on its stderr): an option that was given but
    has no effect on this run, such as ``nu`` with a scheme other than sta-bl."""


class Result(dict):
    """A simulate() result: the CLI's JSON keys (ise, itae, isc, steps, status, config, ...) by
    item or attribute, and with trajectory=True the NumPy arrays t, x1, x2, xh, u, e1, eo
    (attributes, and all of them as the dict ``trajectory``). ``notes`` is the list of this
    call's notes. An STA result also has the departure from the invariant eo = 0
    (docs/model.md §4): ``started_on_invariant`` (xh(0) == x(0) exactly), ``departed_at`` (the
    first time xh != x; None if it never started there or never left), ``eo_departed_at`` (the
    first time eo != 0; None if eo(0) != 0 or eo never left 0) and ``time_off_invariant`` (the
    time with eo != 0; None if eo(0) != 0). roundoff() gives the three times for every member in
    ``runs``."""

    def __init__(self, values, trajectory, notes=()):
        super().__init__(values)
        self.trajectory = trajectory
        self.notes = list(notes)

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


def _is_number(value):
    # bool is an int to Python, but True is no gain or step.
    return isinstance(value, Real) and not isinstance(value, bool)


def _type_error(name, what, value):
    return TypeError(f"{name} must be {what}, not {type(value).__name__}")


def _number(name, value, optional=False):
    if value is None and optional:
        return None
    if not _is_number(value):
        raise _type_error(name, "a number", value)
    return float(value)


def _integer(name, value, bounds, optional=False):
    if value is None and optional:
        return None
    if not isinstance(value, Integral) or isinstance(value, bool):
        raise _type_error(name, "an integer", value)
    if not bounds[0] <= int(value) <= bounds[1]:
        raise ValueError(f"{name} = {int(value)}: out of range [{bounds[0]}, {bounds[1]}]")
    return int(value)


def _text(name, value, optional=False):
    if value is None and optional:
        return None
    if not isinstance(value, str):
        raise _type_error(name, "a string", value)
    return value


def _is_sequence(value):
    # A list, a tuple or a one-dimensional NumPy array.
    return isinstance(value, (list, tuple)) or getattr(value, "ndim", None) == 1


def _list(name, value):
    # The CLI's "a,b" text; repr() is the shortest exact decimal, so the C++ side parses back the
    # same double the caller gave.
    if value is None or isinstance(value, str):
        return value
    if _is_number(value):
        return repr(float(value))
    if not _is_sequence(value):
        raise _type_error(name, "a number, a list or tuple of numbers or the CLI's 'a,b'", value)
    return ",".join(repr(_number(f"{name}[{i}]", v)) for i, v in enumerate(value))


def _words(name, value, numbers=False):
    # A list of names (and, where the option takes them, numbers) as the CLI's "a,b" text.
    if isinstance(value, str):
        return value
    if not _is_sequence(value):
        raise _type_error(name, "a string or a list or tuple of them", value)
    items = []
    for i, v in enumerate(value):
        if isinstance(v, str):
            items.append(v)
        elif numbers:
            items.append(repr(_number(f"{name}[{i}]", v)))
        else:
            raise _type_error(f"{name}[{i}]", "a string", v)
    return ",".join(items)


def _match(value):
    # {"ise": 0.02988, "isc": 3651} or the CLI's "ise=0.02988,isc=3651".
    if isinstance(value, str):
        return value
    if not isinstance(value, dict):
        raise _type_error("match", "a string or a dict of metric to number", value)
    return ",".join(f"{_text('match key', k)}={_number(f'match[{k!r}]', v)!r}"
                    for k, v in value.items())


def _path(name, value):
    try:
        return os.fsdecode(os.fspath(value))
    except TypeError:
        raise _type_error(name, "a path", value) from None


def _limits(max_runs, max_total_steps):
    # None: the CLI's default; the C++ side refuses a value below 1 with the CLI's message.
    return (_integer("max_runs", max_runs, _LONG, True),
            _integer("max_total_steps", max_total_steps, _LONG, True))


def _issue(notes):
    # With the GIL held, after the run: each call's own notes.
    for n in notes:
        warnings.warn(n, Note, stacklevel=3)


# --- the keyword arguments, generated from the parameter tables ------------------------------

def parameters(model="pendulum"):
    """The parameter table of a registered model (or of "solver options"), one dict per row:
    name (the keyword argument and the JSON key), key (study files), flag (the CLI), type (real,
    integer, bool, choice, pair), default, unit, help, schemes (the schemes it applies to, empty:
    all), choices, axis (a map axis) and required. docs/parameters.md prints the same tables."""
    return _core.parameters(_text("model", model))


def models():
    """The registered models: name, description, schemes (the default first), states, metrics,
    invariant and their parameters()."""
    return _core.models()


# Every row a loop call takes, in the tables' order: the pendulum's, then the solver options'
# (rows without a command-line flag are study-file keys only).
_LOOP_ROWS = tuple(r for r in _core.parameters("pendulum") + _core.parameters("solver options")
                   if r["flag"])


def _cli_text(row, value):
    # A keyword argument as the CLI's text of its row's type; repr() is the shortest exact
    # decimal, so the C++ side parses back the same double the caller gave.
    name, kind = row["name"], row["type"]
    if kind == "real":
        return repr(_number(name, value))
    if kind == "integer":
        return str(_integer(name, value, _LONG))
    if kind == "pair":
        return _list(name, value)
    if kind == "bool":
        if not isinstance(value, bool):
            raise _type_error(name, "a bool", value)
        return "true" if value else "false"
    return _text(name, value)


def _loop(rows, values):
    # The rows' keyword arguments as {name: CLI text}; None means the row's default (a required
    # row has none: None is then a wrong type).
    return {r["name"]: _cli_text(r, values[r["name"]]) for r in rows
            if values[r["name"]] is not None or r["required"]}


def _rows_doc(rows):
    lines = []
    for r in rows:
        default = "required" if r["required"] else r["default"] or "none"
        only = f" ({r['schemes'].replace(',', ', ')} only)" if r["schemes"] else ""
        unit = f", {r['unit']}" if r["unit"] else ""
        lines.append(f"    {r['name']}: {r['help']}{only} [{default}{unit}]")
    return "\n".join(lines)


def _generated(name, rows, before, after, doc, body):
    """A function whose signature is the required rows (positional or keyword), the keyword-only
    arguments `before`, every other row (default None: the row's default) and `after`; its
    docstring ends with the rows' table. `body(values)` gets every argument by name."""
    P = inspect.Parameter
    params = [P(r["name"], P.POSITIONAL_OR_KEYWORD) for r in rows if r["required"]]
    params += [P(n, P.KEYWORD_ONLY, default=d) for n, d in before]
    params += [P(r["name"], P.KEYWORD_ONLY, default=None) for r in rows if not r["required"]]
    params += [P(n, P.KEYWORD_ONLY, default=d) for n, d in after]
    signature = inspect.Signature(params)

    def call(*args, **kwargs):
        bound = signature.bind(*args, **kwargs)
        bound.apply_defaults()
        return body(bound.arguments)

    call.__name__ = call.__qualname__ = name
    call.__signature__ = signature
    call.__doc__ = (doc + "\n\n    The loop's parameters (docs/parameters.md; None: the default in "
                    "brackets):\n" + _rows_doc(rows))
    return call


def _simulate(v):
    if not isinstance(v["trajectory"], bool):
        raise _type_error("trajectory", "a bool", v["trajectory"])
    values, traj, notes = _core.simulate(
        _loop(_LOOP_ROWS, v), bool(v["trajectory"]), _number("every", v["every"], True),
        _number("max_trajectory_bytes", v["max_trajectory_bytes"], True))
    _issue(notes)
    return Result(values, traj, notes)


simulate = _generated(
    "simulate", _LOOP_ROWS, (),
    (("trajectory", False), ("every", None), ("max_trajectory_bytes", None)),
    """One closed loop: ``obsverify simulate --json`` (docs/cli.md). trajectory=True records every
    step, or every ``every`` seconds (> 0, as the CLI's --every). The arrays of a recording are
    limited to max_trajectory_bytes (> 0; None: 2 GiB, 7 doubles a row), checked before the run
    and, for a solver that picks its own steps, as it grows.""", _simulate)

# converge takes a ladder instead of a step, and names its reference solver reference_solver;
# its reference trajectory is trajectory_kind (the CLI's --reference, as in every command), since
# a `reference` keyword here once meant the solver.
_CONVERGE_ROWS = tuple(r for r in _LOOP_ROWS if r["name"] not in ("dt", "reference"))


def _converge(v):
    kw = _loop(_CONVERGE_ROWS, v)
    if v["trajectory_kind"] is not None:
        kw["reference"] = _text("trajectory_kind", v["trajectory_kind"])
    reference_solver = _text("reference_solver", v["reference_solver"], True) or "none"
    values, notes = _core.converge(kw, _list("dts", v["dts"]), reference_solver,
                                   _integer("threads", v["threads"], _INT))
    _issue(notes)
    return values


_converge_call = _generated(
    "converge", _CONVERGE_ROWS,
    (("dts", (1e-3, 5e-4, 2.5e-4, 1.25e-4)), ("reference_solver", "cvode-bdf"), ("threads", 0)),
    (("trajectory_kind", None),),
    """Step convergence: ``obsverify converge --json`` (rows, observed order, Richardson, GCI,
    reference). reference_solver=None or "none": no reference run. trajectory_kind is the CLI's
    --reference (paper | multisine).""", _converge)


def converge(*args, **kwargs):
    if "reference" in kwargs:
        raise TypeError("converge() has no argument 'reference': the reference solver is "
                        "reference_solver (the reference trajectory is trajectory_kind)")
    return _converge_call(*args, **kwargs)


converge.__signature__ = _converge_call.__signature__
converge.__doc__ = _converge_call.__doc__


def _roundoff(v):
    values, notes = _core.roundoff(
        _loop(_LOOP_ROWS, v), _words("realisations", v["realisations"]),
        _words("kicks", v["kicks"]), _words("magnitudes", v["magnitudes"], numbers=True),
        _number("scale", v["scale"]), _match(v["match"]), _integer("threads", v["threads"], _INT),
        *_limits(v["max_runs"], v["max_total_steps"]))
    _issue(notes)
    return values


roundoff = _generated(
    "roundoff", _LOOP_ROWS,
    (("realisations", "plain,fused,order-b,order-c"), ("kicks", "eo,x2,xh2"),
     ("magnitudes", "ulp,1e-15,1e-14,1e-13,1e-12"), ("scale", 1.0), ("match", ""),
     ("threads", 0)),
    (("max_runs", None), ("max_total_steps", None)),
    """Round-off ensemble: ``obsverify roundoff --json``. realisations, kicks and magnitudes
    are the CLI's "a,b" text or lists of names (magnitudes: numbers or "ulp"); match is the
    CLI's "ise=V,isc=V" or a dict such as {"ise": 0.02988}. max_runs and max_total_steps are
    the CLI's --max-runs and --max-total-steps (None: their defaults).""", _roundoff)


def study(*paths, threads=0, max_runs=None, max_total_steps=None):
    """Study files (TOML, docs/study_format.md): ``obsverify study --json``. max_runs and
    max_total_steps are the CLI's --max-runs and --max-total-steps (None: their defaults)."""
    if len(paths) == 1 and _is_sequence(paths[0]):
        paths = tuple(paths[0])
    return _core.study([_path("path", p) for p in paths], _integer("threads", threads, _INT),
                       *_limits(max_runs, max_total_steps))


def verify(*, data=None, threads=0, max_runs=None, max_total_steps=None):
    """Every claim of the paper with its verdict: ``obsverify verify --json``; data is the
    folder with claims.toml and studies/ ($OBSVERIFY_DATA, else the source's data/). max_runs
    and max_total_steps bound the studies' work as study()'s do."""
    return _core.verify(_path("data", data) if data is not None else "",
                        _integer("threads", threads, _INT), *_limits(max_runs, max_total_steps))


def solvers():
    """The registered solvers and what they can do, as in the README's solver table."""
    return _core.solvers()


# ----- Another registered model: simulate(..., model="relay") -----

_OPTION_NAMES = ("solver", "dt", "T", "t_from", "rtol", "atol", "max_steps")


def _simulate_model(model, trajectory=False, every=None, **kwargs):
    """One run of a registered model other than the pendulum: its parameters by name (see
    models()) and the solver options solver, dt, T, t_from, rtol, atol, max_steps. Returns
    ``obsverify simulate --model MODEL --json`` as a Result; with trajectory=True the arrays t,
    the states and the outputs by name."""
    options = {k: kwargs.pop(k) for k in _OPTION_NAMES if k in kwargs}
    for k in ("dt", "T", "t_from", "rtol", "atol"):
        if k in options:
            options[k] = _number(k, options[k], True)
    if "solver" in options:
        options["solver"] = _text("solver", options["solver"], True)
    if "max_steps" in options:
        options["max_steps"] = _integer("max_steps", options["max_steps"], _LONG, True)
    if not isinstance(trajectory, bool):
        raise _type_error("trajectory", "a bool", trajectory)
    values, traj, notes = _core.simulate_model(_text("model", model), kwargs, options,
                                               bool(trajectory), _number("every", every, True))
    _issue(notes)
    return Result(values, traj, notes)


_simulate_pendulum = simulate


def simulate(*args, model="pendulum", **kwargs):  # noqa: F811 (extends the pendulum's)
    """One run: ``obsverify simulate --json``. model="pendulum" (the default) is the paper's
    closed loop with the arguments of the pendulum's simulate(); any other registered model
    (models()) takes its parameters by name and the solver options, as
    ``simulate(model="relay", scheme="implicit", k=1, x0=1, dt=0.03, T=1.98)``."""
    if model == "pendulum":
        return _simulate_pendulum(*args, **kwargs)
    if args:
        raise TypeError("simulate(model=...) takes keyword arguments only")
    return _simulate_model(model, **kwargs)


simulate.__doc__ += "\n\nThe pendulum's arguments:\n" + (_simulate_pendulum.__doc__ or "")


def _signature():
    import inspect
    sig = inspect.signature(_simulate_pendulum)
    params = list(sig.parameters.values())
    params.append(inspect.Parameter("model", inspect.Parameter.KEYWORD_ONLY, default="pendulum"))
    params.append(inspect.Parameter("parameters", inspect.Parameter.VAR_KEYWORD))
    return sig.replace(parameters=params)


# What inspect and help() show: the pendulum's arguments, model, and another model's parameters.
simulate.__signature__ = _signature()
