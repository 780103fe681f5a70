"""trajectory=True is bounded like simulate --trajectory (docs/cli.md §6.5): a recording whose
arrays would exceed 2 GiB is refused before the run, and one that grows past it (an adaptive
solver, whose rows are unknown in advance) stops there."""

import pytest

import obsverify

LOOP = dict(scheme="sta-sign", kp=1600, kv=1100, L=20)


def test_a_recording_too_big_for_memory_is_refused_before_the_run():
    # 2e9 rows of 7 doubles: about 104 GiB.
    with pytest.raises(ValueError, match=r"^trajectory=True: the recording would take about "
                                         r"104 GiB, over the limit of 2147483648 bytes \(2 GiB\); "
                                         r"thin the rows with every"):
        obsverify.simulate(**LOOP, dt=1e-3, T=2e6, trajectory=True)


def test_thinned_rows_fit_under_the_limit():
    r = obsverify.simulate(**LOOP, dt=1e-3, T=20, trajectory=True, every=1)
    assert r.t.shape == (21,)
