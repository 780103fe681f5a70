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
                           reference=None)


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
    dict(solver=None), dict(max_steps=1.5), dict(max_steps=True), dict(max_steps="10"),
    dict(prior=("1", 2)), dict(prior=(True, 1.0)), dict(gamma={0.1, 1}), dict(thh_0=object()),
    dict(trajectory="no"), dict(every="0.1"), dict(plant=None),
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
                             reference=None)
    assert dts == obsverify.converge(scheme="ii", kp=1600, kv=1100, dts="2e-4,1e-4,5e-5", T=0.2,
                                     reference=None)


def test_every_argument_the_docs_name_exists():
    # docs/extending.md §3 lists each function with its keyword arguments.
    path = os.path.join(os.environ["OBSVERIFY_SOURCE_DIR"], "docs/extending.md")
    with open(path, encoding="utf-8") as f:
        section = f.read().split("## 3. Python", 1)[1]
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


# --- Ctrl-C between jobs ---------------------------------------------------------------------

def test_ctrl_c_stops_a_long_call_between_its_jobs():
    main = threading.get_ident()
    armed = threading.Event()

    def on_sigint(signum, frame):
        if armed.is_set():
            raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, on_sigint)
    timer = threading.Timer(1.0, signal.pthread_kill, (main, signal.SIGINT))
    try:
        armed.set()
        start = time.monotonic()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            obsverify.verify(threads=1)
        elapsed = time.monotonic() - start
    finally:
        armed.clear()
        timer.cancel()
        timer.join()
        signal.signal(signal.SIGINT, previous)
    # A liveness bound, not a performance figure: the whole run takes ~15 s of CPU on one
    # thread, stopping at the next job a small part of that; 10 s is generous on a busy machine.
    assert elapsed < 10
    # The workers are gone and nothing is left half-set: the next call runs normally.
    assert obsverify.simulate(**PANEL_B, T=0.05).ok
