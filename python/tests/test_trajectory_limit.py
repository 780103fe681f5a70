"""trajectory=True is bounded like simulate --trajectory (docs/cli.md §7): a recording whose
arrays would exceed the limit (2 GiB unless max_trajectory_bytes says otherwise) is refused
before the run, and one that grows past it (an adaptive solver, whose rows are unknown in
advance) stops there."""

import math

import pytest

import obsverify

LOOP = dict(scheme="sta-sign", kp=1600, kv=1100, L=20)
ROW = 7 * 8  # seven float64 arrays


def test_a_recording_too_big_for_memory_is_refused_before_the_run():
    # 2e9 rows of 7 doubles: about 104 GiB.
    with pytest.raises(ValueError, match=r"^trajectory=True: the recording would take about "
                                         r"104 GiB, over the limit of 2147483648 bytes \(2 GiB\); "
                                         r"raise it with max_trajectory_bytes, or thin the rows "
                                         r"with every \(seconds between rows\)$"):
        obsverify.simulate(**LOOP, dt=1e-3, T=2e6, trajectory=True)


def test_thinned_rows_fit_under_the_limit():
    r = obsverify.simulate(**LOOP, dt=1e-3, T=20, trajectory=True, every=1)
    assert r.t.shape == (21,)


def test_max_trajectory_bytes_lowers_and_raises_the_limit():
    # 21 rows: 1176 bytes.
    run = dict(LOOP, dt=1e-3, T=20, trajectory=True, every=1)
    with pytest.raises(ValueError) as e:
        obsverify.simulate(**run, max_trajectory_bytes=21 * ROW - 1)
    assert str(e.value) == ("trajectory=True: the recording would take about 1.15 KiB, over the "
                            "limit of 1175 bytes (1.15 KiB); raise it with max_trajectory_bytes, "
                            "or thin the rows with every (seconds between rows)")
    assert obsverify.simulate(**run, max_trajectory_bytes=21 * ROW).t.shape == (21,)
    # A limit above the default is the one checked: 2.5e8 rows (13 GiB) against 10 GB.
    big = dict(LOOP, dt=1e-3, T=2.5e5, trajectory=True)
    with pytest.raises(ValueError, match=r"13 GiB, over the limit of 10000000000 bytes "
                                         r"\(9.31 GiB\)"):
        obsverify.simulate(**big, max_trajectory_bytes=1e10)


def test_an_adaptive_run_stops_once_it_grows_past_max_trajectory_bytes():
    run = dict(LOOP, solver="dopri5", T=2, trajectory=True)
    rows = obsverify.simulate(**run).t.shape[0]
    with pytest.raises(ValueError, match=r"^trajectory=True: the recording grew past the limit "
                                         r"of 1000 bytes \(1000 bytes\); raise it with "
                                         r"max_trajectory_bytes"):
        obsverify.simulate(**run, max_trajectory_bytes=1000)
    assert obsverify.simulate(**run, max_trajectory_bytes=rows * ROW).t.shape == (rows,)


@pytest.mark.parametrize("value", [0, -1.0, math.nan, -math.inf])
def test_max_trajectory_bytes_must_be_positive(value):
    with pytest.raises(ValueError, match=r"^max_trajectory_bytes = .*: must be > 0$"):
        obsverify.simulate(**LOOP, dt=1e-3, T=1, trajectory=True, max_trajectory_bytes=value)


@pytest.mark.parametrize("value", ["1e9", True, [1e9]])
def test_max_trajectory_bytes_of_a_wrong_type_raises_type_error(value):
    with pytest.raises(TypeError, match="^max_trajectory_bytes must be a number"):
        obsverify.simulate(**LOOP, dt=1e-3, T=1, trajectory=True, max_trajectory_bytes=value)


def test_max_trajectory_bytes_without_a_trajectory_is_a_note():
    with pytest.warns(obsverify.Note):
        r = obsverify.simulate(**LOOP, dt=1e-3, T=0.1, max_trajectory_bytes=1e6)
    assert r.notes == ["max_trajectory_bytes is used with trajectory=True only"]
