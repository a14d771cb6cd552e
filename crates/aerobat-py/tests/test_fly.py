"""Whole flights from Python: the same trace as the CLI, the exactness claim, scenario errors."""

import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest

import aerobat

ROOT = pathlib.Path(__file__).resolve().parents[3]


def cli():
    """The `aerobat` CLI binary: $AEROBAT_CLI, or the workspace's release or debug build."""
    explicit = os.environ.get("AEROBAT_CLI")
    if explicit:
        return explicit
    for profile in ("release", "debug"):
        candidate = ROOT / "target" / profile / "aerobat"
        if candidate.is_file():
            return str(candidate)
    message = "no aerobat CLI binary: build it (cargo build -p aerobat) or set AEROBAT_CLI"
    if os.environ.get("CI"):
        pytest.fail(message)
    pytest.skip(message)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, values = rows[0], np.array(rows[1:], dtype=float)
    return {name: values[:, i] for i, name in enumerate(header)}


@pytest.mark.parametrize("name", ["paper", "paper-integral"])
def test_the_trace_is_the_clis_trace_csv(tmp_path, name):
    out = tmp_path / name
    subprocess.run([cli(), "fly", name, "--out", str(out), "--no-plots"], check=True, capture_output=True)
    expected = read_csv(out / "trace.csv")
    flight = aerobat.fly(name)
    assert list(flight.trace) == list(expected)
    for column, values in expected.items():
        np.testing.assert_allclose(flight.trace[column], values, rtol=0, atol=1e-12, err_msg=column)
    import json

    with open(out / "summary.json") as f:
        summary = json.load(f)
    for key in ("status", "steps", "max_position_error", "final_position_error", "poles", "controller"):
        assert flight.summary[key] == summary[key], key
    assert flight.failure is None and flight.completed


def fit_residual(t, y, pole, order):
    """Max |y − fit| of the least-squares fit y ≈ Σ_k c_k t^k e^{pole·t}, k < order."""
    basis = np.stack([t**k * np.exp(pole * t) for k in range(order)], axis=1)
    coefficients, *_ = np.linalg.lstsq(basis, y, rcond=None)
    return np.max(np.abs(basis @ coefficients - y))


def test_the_error_of_a_nominal_flight_is_the_designed_ode():
    # Dynamic feedback, every pole at -1.5: each world axis of d is (c0 + c1 t + c2 t² + c3 t³)e^{-1.5t}
    # (a quadruple pole), δ is (c0 + c1 t)e^{-1.5t}. The fit residual is the deviation from the
    # designed ODE (docs/verification.md measures 1.3e-13 m with the closed form).
    trace = aerobat.fly("paper").trace
    t = trace["t"]
    for axis in ("dx", "dy", "dz"):
        assert fit_residual(t, trace[axis], -1.5, 4) < 1e-9, axis
    assert fit_residual(t, trace["delta"], -1.5, 2) < 1e-9
    assert np.max(np.abs(trace["dx"])) > 0.5  # the error is large: the check is not vacuous
    # The quasi-static feedback: d̄ᶻ 2nd order, d̄ˣ, d̄ʸ 4th order.
    trace = aerobat.fly("paper", controller="quasi-static").trace
    t = trace["t"]
    assert fit_residual(t, trace["dbar_z"], -1.5, 2) < 1e-9
    for axis in ("dbar_x", "dbar_y"):
        assert fit_residual(t, trace[axis], -1.5, 4) < 1e-9, axis
    # A wrong pole does not fit: the test can fail.
    assert fit_residual(t, trace["dbar_x"], -1.4, 4) > 1e-4


def test_overrides_and_dict_scenarios():
    short = aerobat.fly("hover", controller="lee", dt=2e-3, duration=0.5)
    assert short.summary["controller"] == "lee"
    assert short.summary["steps"] == 250
    assert short.trace["t"][-1] == pytest.approx(0.5)
    paper = aerobat.fly("paper", duration=1.0)
    import tomllib

    builtin = ROOT / "crates" / "aerobat-scenario" / "scenarios" / "paper.toml"
    if not builtin.exists():
        builtin = ROOT / "crates" / "aerobat" / "scenarios" / "paper.toml"
    with open(builtin, "rb") as f:
        table = tomllib.load(f)
    from_dict = aerobat.fly(table, duration=1.0)
    np.testing.assert_array_equal(from_dict.trace["x"], paper.trace["x"])
    from_path = aerobat.fly(builtin, duration=1.0)
    np.testing.assert_array_equal(from_path.trace["x"], paper.trace["x"])


def test_scenario_errors_name_the_key():
    with pytest.raises(aerobat.ScenarioError) as caught:
        aerobat.fly({"name": "x", "vehicle": {"mas": 1.0}})
    assert "mas" in str(caught.value)
    assert caught.value.key is not None and "mas" in caught.value.key
    with pytest.raises(aerobat.ScenarioError):
        aerobat.fly("no-such-scenario")
    with pytest.raises(aerobat.InputError, match="unknown controller"):
        aerobat.fly("paper", controller="pid")


def test_a_failing_flight_reports_its_typed_cause():
    # The loop flown by the inertial-frame baseline reaches its singular set (thrust axis horizontal).
    flight = aerobat.fly("loop", controller="inertial")
    assert flight.summary["status"] == "failed"
    assert flight.failure["kind"] in {"singular-configuration", "singular-crossing"}
    assert flight.failure["t"] is not None and flight.failure["t"] < flight.summary["duration"]
    assert flight.failure["message"]
    assert not flight.completed
