"""What a call owns and refuses: its notes, its arguments' types, Ctrl-C between jobs."""

import inspect
import os
import re
import signal
import threading
import time
import warnings

import numpy as np
import pytest

import obsverify

PANEL_B = dict(scheme="sta-bl", kp=1600, kv=1100, L=15, dt=1e-3)
PANEL_B_ARGS = ("--scheme", "sta-bl", "--kp", 1600, "--kv", 1100, "--L", 15, "--dt", 1e-3)
# Two calls that leave different notes: --nu outside sta-bl, --L outside the STA schemes.
NU_NOTE = "--nu is used by --scheme sta-bl only"
L_NOTE = "--L is used by the STA schemes only"
WITH_NU_NOTE = dict(scheme="sta-sign", kp=1600, kv=1100, L=15, nu=3, dt=1e-3, T=0.05)
WITH_L_NOTE = dict(scheme="ii", kp=1600, kv=400, L=15, dt=1e-3, T=0.05)


def cli_error(cli, *args):
    line = cli(*args, expect=2).stderr.strip().splitlines()[-1]
    assert line.startswith("obsverify: error: ")
    return line[len("obsverify: error: "):]


def cli_notes(cli, *args):
    lines = cli(*args).stderr.splitlines()
    return [n[len("obsverify: note: "):] for n in lines if n.startswith("obsverify: note: ")]


# --- notes belong to the call -------------------------------------------------------------

def test_notes_are_the_cli_notes_and_come_as_warnings(cli):
    with pytest.warns(obsverify.Note) as caught:
        r = obsverify.simulate(**WITH_NU_NOTE)
    assert r.notes == [NU_NOTE]
    assert r.notes == cli_notes(cli, "simulate", "--scheme", "sta-sign", "--kp", 1600, "--kv",
                                1100, "--L", 15, "--nu", 3, "--dt", 1e-3, "--T", 0.05)
    assert [str(w.message) for w in caught] == [NU_NOTE]
    assert "notes" not in r  # the dict stays the CLI's JSON
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a call without notes issues none
        assert obsverify.simulate(**PANEL_B, T=0.05).notes == []
    with pytest.warns(obsverify.Note, match="--L is used by the STA schemes only"):
        obsverify.converge(scheme="ii", kp=1600, kv=400, L=15, dts=[2e-4, 1e-4, 5e-5], T=0.2,
                           reference_solver=None)


def test_a_failed_call_leaves_no_note_for_the_next():
    with pytest.raises(ValueError):
        obsverify.simulate(**dict(WITH_NU_NOTE, dt=-1))
    assert obsverify.simulate(**PANEL_B, T=0.05).notes == []


@pytest.mark.filterwarnings("ignore::obsverify.Note")
def test_threads_each_get_their_own_notes():
    # Eight threads at once, each call with its own options' notes: every result must carry
    # exactly the notes of its own call (and the interpreter must survive).
    calls, threads = 300, 8
    bad = []
    start = threading.Barrier(threads)

    def work(k):
        kw, note = (WITH_NU_NOTE, NU_NOTE) if k % 2 == 0 else (WITH_L_NOTE, L_NOTE)
        start.wait()
        for _ in range(calls):
            r = obsverify.simulate(**kw)
            if r.notes != [note]:
                bad.append(r.notes)

    pool = [threading.Thread(target=work, args=(k,)) for k in range(threads)]
    for t in pool:
        t.start()
    for t in pool:
        t.join()
    assert bad == []


# --- every: what the CLI refuses -----------------------------------------------------------

@pytest.mark.parametrize("every", [-1.0, 0.0, float("nan"), float("inf"), -float("inf")])
def test_every_is_refused_as_the_cli_refuses_it(cli, tmp_path, every):
    expected = cli_error(cli, "simulate", *PANEL_B_ARGS, "--T", 0.1, "--trajectory",
                         tmp_path / "t.csv", "--every=-1")
    with pytest.raises(ValueError) as e:
        obsverify.simulate(**PANEL_B, T=0.1, trajectory=True, every=every)
    assert str(e.value) == expected


def test_every_without_trajectory_is_noted_as_by_the_cli(cli):
    with pytest.warns(obsverify.Note):
        r = obsverify.simulate(**PANEL_B, T=0.05, every=0.01)
    assert r.notes == cli_notes(cli, "simulate", *PANEL_B_ARGS, "--T", 0.05, "--every", 0.01)
    assert r.notes == ["--every is used with --trajectory only"]
    r = obsverify.simulate(**PANEL_B, T=0.1, trajectory=True, every=0.01)
    assert r.t.shape == (11,)


# --- types: TypeError for a wrong type, ValueError for a bad value -------------------------

@pytest.mark.parametrize("kw", [
    dict(dt="1e-3"), dict(kp="1600"), dict(kv=b"1100"), dict(kp=True), dict(dt=False),
    dict(L=np.bool_(True)), dict(T="60"), dict(nu=[3]), dict(scheme=None), dict(scheme=3),
    dict(max_steps=1.5), dict(max_steps=True), dict(max_steps="10"),
    dict(prior=("1", 2)), dict(prior=(True, 1.0)), dict(gamma={0.1, 1}), dict(thh_0=object()),
    dict(trajectory="no"), dict(every="0.1"), dict(solver=3), dict(arithmetic=["plain"]),
])
def test_wrong_types_raise_type_error(kw):
    with pytest.raises(TypeError):
        obsverify.simulate(**dict(PANEL_B, T=0.05, **kw))


@pytest.mark.parametrize("call", [
    lambda: obsverify.converge(scheme="ii", kp=1600, kv=400, dts=("1e-3", 5e-4)),
    lambda: obsverify.converge(scheme="ii", kp=1600, kv=400, threads=1.0),
    lambda: obsverify.roundoff(**PANEL_B, kicks=("eo", 2)),
    lambda: obsverify.roundoff(**PANEL_B, magnitudes=("ulp", True)),
    lambda: obsverify.roundoff(**PANEL_B, scale="1"),
    lambda: obsverify.roundoff(**PANEL_B, match=("ise", 0.03)),
    lambda: obsverify.roundoff(**PANEL_B, threads=True),
    lambda: obsverify.study(3),
    lambda: obsverify.verify(data=3),
    lambda: obsverify.verify(threads="2"),
])
def test_wrong_types_raise_type_error_in_every_function(call):
    with pytest.raises(TypeError):
        call()


def test_bad_values_raise_value_error():
    with pytest.raises(ValueError, match="out of range"):
        obsverify.simulate(**PANEL_B, max_steps=2**63)
    with pytest.raises(ValueError, match="not a finite number"):
        obsverify.simulate(scheme="ii", kp=1600, kv=400, dt=1e-3, thh_0=(0.1, float("nan")))
    with pytest.raises(ValueError, match="--threads must be >= 0"):
        obsverify.verify(threads=-1)


def test_numbers_of_every_kind_are_the_same_number(cli):
    base = dict(obsverify.simulate(**PANEL_B, T=0.5, max_steps=1000))
    assert dict(obsverify.simulate(scheme="sta-bl", kp=np.float64(1600), kv=np.int64(1100),
                                   L=np.int16(15), dt=np.float64(1e-3), T=0.5,
                                   max_steps=np.int32(1000))) == base


def test_lists_and_tuples_are_the_cli_lists(cli):
    text = dict(obsverify.simulate(scheme="ii", kp=1600, kv=400, dt=1e-3, T=0.5,
                                   thh_0="0.1,-0.2", gamma="0.05,2"))
    for thh_0, gamma in [((0.1, -0.2), (0.05, 2)), ([0.1, -0.2], [0.05, 2]),
                         (np.array([0.1, -0.2]), np.array([0.05, 2.0]))]:
        assert dict(obsverify.simulate(scheme="ii", kp=1600, kv=400, dt=1e-3, T=0.5,
                                       thh_0=thh_0, gamma=gamma)) == text
    args = dict(scheme="sta-sign", kp=2500, kv=100, L=20, dt=1e-3, T=0.5)
    expected = cli.json("roundoff", "--scheme", "sta-sign", "--kp", 2500, "--kv", 100, "--L", 20,
                        "--dt", 1e-3, "--T", 0.5, "--realisations", "plain,order-b", "--kicks",
                        "xh2,eo", "--magnitudes", "ulp,1e-13", "--match", "ise=0.5")
    for seq in (tuple, list):
        assert obsverify.roundoff(**args, realisations=seq(["plain", "order-b"]),
                                  kicks=seq(["xh2", "eo"]), magnitudes=seq(["ulp", 1e-13]),
                                  match={"ise": 0.5}) == expected
    dts = obsverify.converge(scheme="ii", kp=1600, kv=1100, dts=(2e-4, 1e-4, 5e-5), T=0.2,
                             reference_solver=None)
    assert dts == obsverify.converge(scheme="ii", kp=1600, kv=1100, dts="2e-4,1e-4,5e-5", T=0.2,
                                     reference_solver=None)


def test_every_argument_the_docs_name_exists():
    # docs/extending.md §7 lists each function with its keyword arguments.
    path = os.path.join(os.environ["OBSVERIFY_SOURCE_DIR"], "docs/extending.md")
    with open(path, encoding="utf-8") as f:
        section = f.read().split("## 7. Python", 1)[1]
    named = 0
    for name, args in re.findall(r"`(\w+)\(([^`]*)\)`", section):
        fn = getattr(obsverify, name, None)
        if fn is None:
            continue
        params = inspect.signature(fn).parameters
        for arg in re.findall(r"(\w+)=", args):
            assert arg in params, f"{name}({arg}=...) is documented but does not exist"
            named += 1
    assert named > 15


# --- the keyword arguments are the parameter tables' rows ------------------------------------

LOOP_ROWS = [r for r in obsverify.parameters("pendulum") + obsverify.parameters("solver options")
             if r["flag"]]


def test_the_keyword_arguments_are_the_rows():
    for fn in (obsverify.simulate, obsverify.roundoff, obsverify.converge):
        params = inspect.signature(fn).parameters
        for r in LOOP_ROWS:
            if fn is obsverify.converge and r["name"] in ("dt", "reference"):
                assert r["name"] not in params
                continue
            assert r["name"] in params, (fn.__name__, r["name"])
            required = params[r["name"]].default is inspect.Parameter.empty
            assert required == r["required"], (fn.__name__, r["name"])
        assert "The loop's parameters" in fn.__doc__
    assert "trajectory_kind" in inspect.signature(obsverify.converge).parameters


def test_converge_names_its_reference_solver_reference_solver():
    with pytest.raises(TypeError, match="reference_solver"):
        obsverify.converge(scheme="ii", kp=1600, kv=1100, reference="cvode-bdf")
    assert inspect.signature(obsverify.converge).parameters["reference_solver"].default == \
        "cvode-bdf"


def test_a_row_keyword_is_its_option(cli):
    assert dict(obsverify.simulate(**PANEL_B, T=0.05, arithmetic="order-b")) == cli.json(
        "simulate", *PANEL_B_ARGS, "--T", 0.05, "--arith", "order-b")
    # None is the row's default, a string row's included.
    assert dict(obsverify.simulate(**PANEL_B, T=0.05, solver=None, plant=None)) == cli.json(
        "simulate", *PANEL_B_ARGS, "--T", 0.05)


def test_parameters_and_models_are_the_registry():
    rows = obsverify.parameters()
    assert [r["name"] for r in rows][:3] == ["scheme", "plant", "reference"]
    nu = next(r for r in rows if r["name"] == "nu")
    assert (nu["flag"], nu["schemes"], nu["default"], nu["axis"]) == ("nu", "sta-bl", "5", True)
    assert [r["name"] for r in obsverify.parameters("solver options")][0] == "solver"
    models = obsverify.models()
    assert models[0]["name"] == "pendulum"
    assert models[0]["schemes"][0] == "sta-sign"
    assert models[0]["parameters"] == rows
    with pytest.raises(ValueError, match="unknown model 'nope'"):
        obsverify.parameters("nope")


# --- work limits: the CLI's, raised by max_runs and max_total_steps --------------------------

TINY_ROUNDOFF = dict(scheme="sta-sign", kp=1600, kv=1100, L=20, dt=1e-3, T=0.2,
                     realisations="plain", kicks="eo", magnitudes="ulp,1e-13")
TINY_ROUNDOFF_ARGS = ("--scheme", "sta-sign", "--kp", 1600, "--kv", 1100, "--L", 20, "--dt", 1e-3,
                      "--T", 0.2, "--realisations", "plain", "--kicks", "eo", "--magnitudes",
                      "ulp,1e-13")
TINY_STUDY = """[study]
id = "tiny"
[defaults]
kp = 1600
kv = 1100
dt = 1e-3
T = 0.2
L = 20
[[run]]
id = "a"
scheme = "ii"
[[run]]
id = "b"
scheme = "ii"
kv = 600
[[derived]]
id = "z"
formula = "poles.zeta"
args = { kp = 1600, kv = 1100 }
"""
TINY_CLAIMS = """[[claim]]
id = "z"
where = "Section 3"
quantity = "zeta"
published = "13.7"
ref = "tiny/z"
expect = "reproduce"
reason = "test"
"""


def as_python(message):
    # The CLI's message with its options named as the Python arguments.
    return message.replace("--max-runs", "max_runs").replace("--max-total-steps",
                                                             "max_total_steps")


def tiny_data(tmp_path):
    (tmp_path / "studies").mkdir(parents=True)
    (tmp_path / "studies" / "tiny.toml").write_text(TINY_STUDY)
    (tmp_path / "claims.toml").write_text(TINY_CLAIMS)
    return tmp_path


def test_work_beyond_the_default_limit_names_the_argument_that_raises_it(cli):
    # 53 runs (two realisations of 16, and the plain run's 20 departure members) of 1e9 steps:
    # refused before anything runs, by the CLI and here alike.
    huge = dict(scheme="sta-sign", kp=1600, kv=1100, L=20, dt=1e-8, T=10,
                realisations="plain,order-b")
    with pytest.raises(ValueError) as e:
        obsverify.roundoff(**huge)
    assert str(e.value) == ("the ensemble needs 5.3e+10 steps in all (T / dt summed over the "
                            "simulations), more than the limit of 20000000000 (max_total_steps "
                            "raises it)")
    assert str(e.value) == as_python(cli_error(
        cli, "roundoff", "--scheme", "sta-sign", "--kp", 1600, "--kv", 1100, "--L", 20, "--dt",
        1e-8, "--T", 10, "--realisations", "plain,order-b"))


def test_max_runs_refuses_a_roundoff_beyond_it_and_lets_it_run_within(cli):
    # Counted as the exact run, a member per size and sign, and the 20 departure members.
    with pytest.raises(ValueError) as e:
        obsverify.roundoff(**TINY_ROUNDOFF, max_runs=3)
    assert str(e.value) == ("the ensemble needs 24 simulations, more than the limit of 3 "
                            "(max_runs raises it)")
    assert str(e.value) == as_python(cli_error(cli, "roundoff", *TINY_ROUNDOFF_ARGS,
                                               "--max-runs", 3))
    r = obsverify.roundoff(**TINY_ROUNDOFF, max_runs=24)
    assert r["runs"]
    assert r == cli.json("roundoff", *TINY_ROUNDOFF_ARGS, "--max-runs", 24)
    # 24 x 200 steps.
    with pytest.raises(ValueError, match=r"^the ensemble needs 4.8e\+03 steps in all .* more than the "
                                         r"limit of 4799 \(max_total_steps raises it\)$"):
        obsverify.roundoff(**TINY_ROUNDOFF, max_total_steps=4799)
    assert obsverify.roundoff(**TINY_ROUNDOFF, max_total_steps=4800) == r


def test_max_runs_and_max_total_steps_bound_a_study(cli, tmp_path):
    path = tmp_path / "tiny.toml"
    path.write_text(TINY_STUDY)
    with pytest.raises(ValueError) as e:
        obsverify.study(path, max_runs=1)
    assert str(e.value) == f"{path}: the study's runs need 2 simulations, more than the limit " \
                           "of 1 (max_runs raises it)"
    assert str(e.value) == as_python(cli_error(cli, "study", path, "--max-runs", 1))
    with pytest.raises(ValueError, match=r"\(max_total_steps raises it\)$"):
        obsverify.study(path, max_total_steps=399)
    expected = cli.json("study", path)
    assert obsverify.study(path, max_runs=2, max_total_steps=400) == expected


def test_max_runs_and_max_total_steps_bound_a_verification(tmp_path):
    data = tiny_data(tmp_path)
    with pytest.raises(ValueError, match=r"the study's runs need 2 simulations, more than the "
                                         r"limit of 1 \(max_runs raises it\)$"):
        obsverify.verify(data=data, max_runs=1)
    with pytest.raises(ValueError, match=r"\(max_total_steps raises it\)$"):
        obsverify.verify(data=data, max_total_steps=399)
    assert obsverify.verify(data=data, max_runs=2, max_total_steps=400) == \
        obsverify.verify(data=data)


@pytest.mark.parametrize("value", [1.5, True, "10", 2.0])
@pytest.mark.parametrize("name", ["max_runs", "max_total_steps"])
def test_work_limits_of_a_wrong_type_raise_type_error(tmp_path, name, value):
    for call in (lambda: obsverify.roundoff(**TINY_ROUNDOFF, **{name: value}),
                 lambda: obsverify.study(tmp_path / "none.toml", **{name: value}),
                 lambda: obsverify.verify(data=tmp_path, **{name: value})):
        with pytest.raises(TypeError, match=f"^{name} must be an integer"):
            call()


@pytest.mark.parametrize("value", [0, -1])
@pytest.mark.parametrize("name,option", [("max_runs", "--max-runs"),
                                         ("max_total_steps", "--max-total-steps")])
def test_work_limits_below_one_are_refused_as_the_cli_refuses_them(cli, tmp_path, name, option,
                                                                   value):
    expected = as_python(cli_error(cli, "roundoff", *TINY_ROUNDOFF_ARGS, f"{option}={value}"))
    assert expected == f"{name} = {value}: must be >= 1"
    path = tmp_path / "tiny.toml"
    path.write_text(TINY_STUDY)
    for call in (lambda: obsverify.roundoff(**TINY_ROUNDOFF, **{name: value}),
                 lambda: obsverify.study(path, **{name: value}),
                 lambda: obsverify.verify(data=tiny_data(tmp_path / "data"), **{name: value})):
        with pytest.raises(ValueError) as e:
            call()
        assert str(e.value) == expected
    with pytest.raises(ValueError, match="out of range"):
        obsverify.roundoff(**TINY_ROUNDOFF, **{name: 2**63})


# --- Ctrl-C between jobs ---------------------------------------------------------------------

def interrupted(call, after=1.0):
    """Runs call() with a Ctrl-C sent to this (the main) thread `after` seconds in; returns the
    seconds until KeyboardInterrupt came out of it."""
    main = threading.get_ident()
    armed = threading.Event()

    def on_sigint(signum, frame):
        if armed.is_set():
            raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, on_sigint)
    timer = threading.Timer(after, signal.pthread_kill, (main, signal.SIGINT))
    try:
        armed.set()
        start = time.monotonic()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            call()
        return time.monotonic() - start
    finally:
        armed.clear()
        timer.cancel()
        timer.join()
        signal.signal(signal.SIGINT, previous)


def test_ctrl_c_stops_a_long_call_between_its_jobs():
    elapsed = interrupted(lambda: obsverify.verify(threads=1))
    # A liveness bound, not a performance figure: the whole run takes ~15 s of CPU on one
    # thread, stopping at the next job a small part of that; 10 s is generous on a busy machine.
    assert elapsed < 10
    # The workers are gone and nothing is left half-set: the next call runs normally.
    assert obsverify.simulate(**PANEL_B, T=0.05).ok


# The default ensemble (the exact run and 64 members, in batches of at most 8) and a six-step
# ladder without a reference, each long enough on one thread to be interrupted part way.
LONG_ROUNDOFF = dict(scheme="sta-sign", kp=1600, kv=1100, L=20, dt=1e-4, T=400, threads=1)
LONG_LADDER = dict(scheme="sta-sign", kp=1600, kv=1100, L=20, T=1000, threads=1,
                   reference_solver=None,
                   dts=(1e-4, 8e-5, 5e-5, 4e-5, 2.5e-5, 2e-5))


def test_ctrl_c_stops_a_roundoff_between_its_batches():
    elapsed = interrupted(lambda: obsverify.roundoff(**LONG_ROUNDOFF))
    # A liveness bound, not a performance figure: the whole ensemble takes ~20 s on one thread,
    # and stopping waits for the running batch only (~2 s); 10 s is generous on a busy machine.
    assert elapsed < 10
    assert obsverify.simulate(**PANEL_B, T=0.05).ok


def test_ctrl_c_stops_a_convergence_ladder_between_its_runs():
    elapsed = interrupted(lambda: obsverify.converge(**LONG_LADDER))
    # A liveness bound, not a performance figure: the ladder takes ~12 s on one thread, and
    # stopping waits for the running step size only (~1 s); 10 s is generous on a busy machine.
    assert elapsed < 10
    assert obsverify.simulate(**PANEL_B, T=0.05).ok
