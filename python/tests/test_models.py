"""obsverify.models() and simulate(model=...): the registry from Python, against the CLI."""

import math
import os

import pytest

import obsverify


def _relay():
    for m in obsverify.models():
        if m["name"] == "relay":
            return m
    raise AssertionError("relay is not registered")


def test_models_list_the_relay_with_its_parameters():
    relay = _relay()
    assert relay["schemes"] == ["sign", "bl", "implicit"]
    assert relay["states"] == ["x"]
    assert relay["invariant"] == "x = 0"
    params = {p["name"]: p for p in relay["parameters"]}
    assert set(params) == {"scheme", "k", "x0", "nu", "d_amp", "d_freq"}
    assert params["k"]["default"] == "1" and params["k"]["unit"] == "1/s"
    assert params["nu"]["schemes"] == "bl"
    assert params["scheme"]["choices"] == "sign,bl,implicit"
    assert all(params[n]["axis"] for n in ("k", "x0", "nu", "d_amp", "d_freq"))


def test_simulate_relay_is_the_cli_json(cli):
    r = obsverify.simulate(model="relay", scheme="implicit", k=1, x0=1, dt=0.03, T=1.98)
    j = cli.json("simulate", "--model", "relay", "--scheme", "implicit", "--k", "1", "--x0", "1",
                 "--dt", "0.03", "--T", "1.98")
    assert dict(r) == j
    assert r.metrics["zero_step"] == math.ceil(1 / 0.03)
    assert r.on_invariant


def test_simulate_relay_trajectory_has_the_states_and_outputs():
    r = obsverify.simulate(model="relay", scheme="implicit", k=2, x0=-0.5, dt=0.01, T=1,
                           d_amp=0.5, trajectory=True)
    assert set(r.trajectory) == {"t", "x", "u", "d"}
    assert len(r.t) == 101
    n = math.ceil(0.5 / (2 * 0.01))
    assert r.x[n - 1] != 0 and all(x == 0 for x in r.x[n:])
    assert r.d[10] == pytest.approx(0.5 * math.sin(r.t[10]), rel=0, abs=0)


def test_simulate_relay_refuses_what_the_model_does_not_have():
    with pytest.raises(ValueError, match="kp is not a parameter of model 'relay'"):
        obsverify.simulate(model="relay", kp=3, dt=0.01, T=1)
    with pytest.raises(ValueError, match="k = 0: must be > 0"):
        obsverify.simulate(model="relay", k=0, dt=0.01, T=1)
    with pytest.raises(ValueError, match="unknown scheme 'tanh'"):
        obsverify.simulate(model="relay", scheme="tanh", dt=0.01, T=1)
    with pytest.raises(ValueError, match="unknown model 'foo'"):
        obsverify.simulate(model="foo")
    with pytest.raises(ValueError, match="^dt: the boundary layer needs the step"):
        obsverify.simulate(model="relay", scheme="bl", solver="cvode-bdf", T=1)
    with pytest.raises(TypeError):
        obsverify.simulate(model="relay", k="1", dt=0.01, T=1)


def test_a_row_of_another_scheme_is_a_note():
    with pytest.warns(obsverify.Note, match="nu is used by scheme bl only"):
        r = obsverify.simulate(model="relay", scheme="sign", nu=3, dt=0.01, T=1)
    assert r.ok and "nu" not in r.parameters


def test_the_pendulum_is_still_the_default(cli):
    r = obsverify.simulate("sta-bl", 1600, 1100, dt=1e-3, L=15, T=1)
    assert dict(r) == cli.json("simulate", "--scheme", "sta-bl", "--kp", "1600", "--kv", "1100",
                               "--dt", "1e-3", "--L", "15", "--T", "1")


_CART = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "own_model", "cart.toml")


def test_a_model_file_by_path_is_the_cli_json(cli):
    params = {p["name"] for p in obsverify.parameters(_CART)}
    assert {"Fc", "kp", "x1_0", "xh2_0"} <= params
    assert any(m["name"] == "cart" for m in obsverify.models())  # loaded, so listed
    r = obsverify.simulate(model=_CART, Fc=0.4, solver="euler", dt=1e-3, T=1)
    j = cli.json("simulate", "--model", _CART, "--Fc", "0.4", "--solver", "euler", "--dt",
                 "1e-3", "--T", "1")
    assert dict(r) == j
    assert math.isfinite(r.metrics["ise"])


def test_a_model_file_that_does_not_load_is_one_line_naming_it():
    with pytest.raises(ValueError, match=r"^model: absent_model\.toml"):
        obsverify.simulate(model="absent_model.toml", dt=1e-3)
    with pytest.raises(Exception, match=r"^absent_model\.toml"):
        obsverify.parameters("absent_model.toml")
