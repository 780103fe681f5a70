"""The Python module against the CLI: same values bit for bit, arrays, errors, threads."""

import os
import threading

import numpy as np
import pytest

import obsverify

PANEL_B = dict(scheme="sta-bl", kp=1600, kv=1100, L=15, dt=1e-3)
PANEL_B_ARGS = ("--scheme", "sta-bl", "--kp", 1600, "--kv", 1100, "--L", 15, "--dt", 1e-3)


def test_simulate_matches_cli_bit_for_bit(cli):
    r = obsverify.simulate(**PANEL_B)
    expected = cli.json("simulate", *PANEL_B_ARGS)
    assert dict(r) == expected  # every key, floats compared exactly
    assert r["ise"] == r.ise and r.ok


@pytest.mark.parametrize("kw,args", [
    (dict(scheme="ii", kp=1600, kv=400, dt=1e-3, T=5, thh_0=(0.1, -0.2), gamma=[0.05, 2]),
     ("--scheme", "ii", "--kp", 1600, "--kv", 400, "--dt", 1e-3, "--T", 5, "--thh-0", "0.1,-0.2",
      "--gamma", "0.05,2")),
    (dict(scheme="sta-sign", kp=2500, kv=100, L=20, solver="cvode-bdf", T=2, t_from=0.5),
     ("--scheme", "sta-sign", "--kp", 2500, "--kv", 100, "--L", 20, "--solver", "cvode-bdf",
      "--T", 2, "--from", 0.5)),
])
def test_other_schemes_and_solvers_match_cli(cli, kw, args):
    assert dict(obsverify.simulate(**kw)) == cli.json("simulate", *args)


def test_trajectory_arrays(cli):
    r = obsverify.simulate(**PANEL_B, T=2, trajectory=True)
    n = r["steps"] + 1  # every grid point, t = 0 included
    for name in ("t", "x1", "x2", "xh", "u", "e1", "eo"):
        a = getattr(r, name)
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == (n,), name
        assert a is r.trajectory[name]
    assert r.t[0] == 0 and r.t[-1] == pytest.approx(2)
    # The recording is the run's own: the trapezoid of e1^2 on its grid is its ISE.
    assert np.trapz(r.e1**2, r.t) == pytest.approx(r["ise"], rel=1e-12)
    assert np.all(r.eo[0] == 0)  # STA started on eo = 0 (--eo-0 0)
    # Without trajectory=True nothing is recorded.
    assert obsverify.simulate(**PANEL_B, T=2).trajectory is None
    # I&I has no output error.
    assert np.isnan(obsverify.simulate(scheme="ii", kp=1600, kv=400, dt=1e-3, T=1,
                                       trajectory=True).eo).all()


def test_departure_from_the_invariant():
    sign = dict(scheme="sta-sign", kp=1600, kv=1100, L=15, dt=1e-3, T=5)
    # The exact start in the plain arithmetic stays on eo = 0.
    exact = obsverify.simulate(**sign)
    assert exact["started_on_invariant"] is True
    assert exact["departed_at"] is None and exact["eo_departed_at"] is None
    assert exact["time_off_invariant"] == 0
    # xh2(0) != x2(0): off xh = x from t = 0, so no departure time; eo leaves 0 at a step the
    # recording shows, and the time off is dt times the samples before the last with eo != 0.
    r = obsverify.simulate(**sign, xh2_0=1e-3, trajectory=True)
    assert r["started_on_invariant"] is False and r["departed_at"] is None
    off = r.eo != 0
    assert not off[0] and off.any()
    assert r["eo_departed_at"] == r.t[np.argmax(off)]
    assert r["time_off_invariant"] == pytest.approx(1e-3 * np.count_nonzero(off[:-1]), abs=1e-9)
    # eo(0) != 0: never on the invariant.
    kicked = obsverify.simulate(**sign, eo_0=1e-13)
    assert kicked["started_on_invariant"] is False
    assert kicked["departed_at"] is None and kicked["eo_departed_at"] is None
    assert kicked["time_off_invariant"] is None
    # The I&I has no eo: no departure keys.
    assert "departed_at" not in obsverify.simulate(scheme="ii", kp=1600, kv=400, dt=1e-3, T=1)


@pytest.mark.parametrize("kw,args", [
    (dict(scheme="bogus", kp=1, kv=1, dt=1e-3), ("--scheme", "bogus", "--kp", 1, "--kv", 1,
                                                 "--dt", 1e-3)),
    (dict(scheme="sta-bl", kp=1600, kv=1100, dt=1e-3), ("--scheme", "sta-bl", "--kp", 1600,
                                                        "--kv", 1100, "--dt", 1e-3)),
    (dict(PANEL_B, dt=-1), (*PANEL_B_ARGS[:-1], -1)),
    (dict(PANEL_B, solver="nope"), (*PANEL_B_ARGS, "--solver", "nope")),
    (dict(PANEL_B, prior=(1, 2, 3)), (*PANEL_B_ARGS, "--prior", "1.0,2.0,3.0")),
])
def test_bad_arguments_raise_the_cli_message(cli, kw, args):
    stderr = cli("simulate", *args, expect=2).stderr.strip().splitlines()[-1]
    assert stderr.startswith("obsverify: error: ")
    with pytest.raises(ValueError) as e:
        obsverify.simulate(**kw)
    assert str(e.value) == stderr[len("obsverify: error: "):]


def test_two_threads_give_the_results_of_one():
    configs = [dict(PANEL_B, T=10), dict(scheme="ii", kp=1600, kv=400, dt=1e-4, T=10)]
    serial = [dict(obsverify.simulate(**c)) for c in configs]
    out = [None, None]
    running = threading.Barrier(2)

    def work(i):
        running.wait()
        out[i] = dict(obsverify.simulate(**configs[i]))

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert out == serial


def test_gil_is_released_during_a_run():
    # A Python thread counting while a run is under way: with the GIL held for the whole run it
    # could not advance until the run returned.
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)

    t = threading.Thread(target=count)
    done = {}

    def run():
        done["before"] = len(ticks)
        obsverify.simulate(scheme="ii", kp=1600, kv=400, dt=1e-4, T=60)
        done["after"] = len(ticks)

    t.start()
    run()
    stop.set()
    t.join()
    assert done["after"] - done["before"] > 1000


def test_converge_matches_cli(cli):
    r = obsverify.converge(scheme="ii", kp=1600, kv=1100, dts=[2e-4, 1e-4, 5e-5], T=1)
    assert r == cli.json("converge", "--scheme", "ii", "--kp", 1600, "--kv", 1100, "--dts",
                         "2e-4,1e-4,5e-5", "--T", 1)
    with pytest.raises(ValueError, match="fixed-step"):
        obsverify.converge(scheme="ii", kp=1600, kv=1100, solver="dopri5")


def test_roundoff_matches_cli(cli):
    r = obsverify.roundoff(scheme="sta-sign", kp=2500, kv=100, L=20, dt=1e-3, T=2,
                           kicks="xh2,eo", magnitudes="ulp,1e-13")
    assert r == cli.json("roundoff", "--scheme", "sta-sign", "--kp", 2500, "--kv", 100, "--L", 20,
                         "--dt", 1e-3, "--T", 2, "--kicks", "xh2,eo", "--magnitudes", "ulp,1e-13")
    for run in r["runs"]:
        assert {"departed_at", "eo_departed_at", "time_off_invariant"} <= run.keys(), run
    with pytest.raises(ValueError, match="--kicks: unknown target 'x3'"):
        obsverify.roundoff(scheme="sta-sign", kp=2500, kv=100, L=20, dt=1e-3, kicks="x3")


def test_study_matches_cli(cli, tmp_path):
    path = os.path.join(os.environ["OBSVERIFY_SOURCE_DIR"], "data/studies/table2_kv_sweep.toml")
    assert obsverify.study(path) == cli.json("study", path)
    with pytest.raises(ValueError, match="missing.toml"):
        obsverify.study(str(tmp_path / "missing.toml"))


def test_solvers_lists_the_registry(cli):
    names = [s["name"] for s in obsverify.solvers()]
    assert names[0] == "euler" and "cvode-bdf" in names and "sampled" in names
    assert {s["kind"] for s in obsverify.solvers()} == {"fixed-step", "adaptive", "sampled"}


@pytest.fixture(scope="module")
def verification(cli):
    # ~15 s of CPU each: once for the module, and the CLI's once.
    return obsverify.verify(), cli.json("verify")


def test_verify_matches_cli(verification):
    ours, theirs = verification
    assert ours["summary"] == theirs["summary"]
    assert ours == theirs
    verdicts = [c["verdict"] for c in ours["claims"]]
    assert len(verdicts) == ours["summary"]["total"] > 0
