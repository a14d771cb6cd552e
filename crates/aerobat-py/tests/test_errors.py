"""Bad inputs raise typed exceptions with the Rust message; nothing crashes the interpreter."""

import math

import numpy as np
import pytest

import aerobat
from conftest import on_reference


def test_wrong_shapes_are_input_errors(vehicle, paper_reference):
    controller = aerobat.Controller(vehicle)
    sample = paper_reference.sample(1.0)
    for bad in (np.zeros(12), np.zeros(17), np.zeros((2, 13)), [1.0, 2.0]):
        with pytest.raises((aerobat.InputError, TypeError, ValueError)):
            controller.evaluate(1.0, bad, sample)
    with pytest.raises(aerobat.InputError, match="13 entries"):
        controller.evaluate(1.0, np.zeros(12), sample)
    with pytest.raises(aerobat.InputError, match=r"\(N, 13\)"):
        controller.evaluate_batch(1.0, np.zeros((3, 14)), sample)
    good = np.stack([on_reference(sample)] * 3)
    with pytest.raises(aerobat.InputError, match="samples"):
        controller.evaluate_batch(1.0, good, "not a sample")
    with pytest.raises(aerobat.InputError, match="expected 3 samples"):
        controller.evaluate_batch(1.0, good, paper_reference.sample(np.array([1.0, 2.0])))
    with pytest.raises(aerobat.InputError, match="t:"):
        controller.evaluate_batch(np.array([1.0, 2.0]), good, sample)
    with pytest.raises(aerobat.InputError):
        aerobat.Vehicle(0.8, np.eye(2))
    with pytest.raises(aerobat.InputError):
        aerobat.Trajectory.min_snap(np.zeros((3, 2)), durations=[1.0, 1.0])


def test_nan_states_are_input_errors(vehicle, paper_reference):
    sample = paper_reference.sample(1.0)
    x = on_reference(sample)
    x[4] = math.nan
    with pytest.raises(aerobat.InputError, match="not finite") as caught:
        aerobat.Controller(vehicle).evaluate(1.0, x, sample)
    assert caught.value.key == "state"
    assert isinstance(caught.value, ValueError)
    with pytest.raises(aerobat.InputError, match=r"states\[1\]"):
        aerobat.Controller(vehicle).evaluate_batch(1.0, np.stack([on_reference(sample), x]), sample)
    with pytest.raises(aerobat.InputError):
        aerobat.Controller(vehicle).evaluate(math.inf, on_reference(sample), sample)
    not_a_rotation = on_reference(sample)
    not_a_rotation[6:15] *= 2.0
    with pytest.raises(aerobat.InputError, match="not a rotation"):
        aerobat.Controller(vehicle).evaluate(1.0, not_a_rotation, sample)


def test_unknown_options_and_bad_poles_name_the_key(vehicle):
    with pytest.raises(aerobat.InputError, match="position_pols") as caught:
        aerobat.Controller(vehicle, position_pols=[-1.0] * 4)
    assert caught.value.key == "position_pols"
    with pytest.raises(aerobat.InputError) as caught:
        aerobat.Controller(vehicle, position_poles=[-1.0, -1.0, math.nan, -1.0])
    assert caught.value.key == "position_poles"
    with pytest.raises(aerobat.InputError) as caught:
        aerobat.Controller(vehicle, "quasi-static", delta_poles=[1.0, -1.0])
    assert caught.value.key == "delta_poles"
    with pytest.raises(aerobat.InputError, match="unknown controller"):
        aerobat.Controller(vehicle, "pid")
    with pytest.raises(aerobat.InputError) as caught:
        aerobat.Controller(vehicle, "euler", estimator={"kind": "both"})
    assert caught.value.key == "estimator"


def test_bad_parameters_are_plan_errors():
    with pytest.raises(aerobat.PlanError, match="mass"):
        aerobat.Vehicle(-1.0, np.eye(3) * 0.01)
    with pytest.raises(aerobat.PlanError):
        aerobat.Trajectory.circle([0, 0, 1], -1.0, 2.0)
    with pytest.raises(aerobat.PlanError):
        aerobat.Yaw.rest_to_rest(0.0, 1.0, 0.0, 0.0)
    with pytest.raises(aerobat.InputError):
        aerobat.Trajectory.hover([0, math.nan, 1])


def test_a_reference_in_free_fall_raises_with_time_and_margin():
    # Zero gravity and a hover: r̈ − g = 0.
    reference = aerobat.Reference(aerobat.Trajectory.hover([0, 0, 1]), aerobat.Heading.yaw(aerobat.Yaw.constant(0.0)),
                                  gravity=[0, 0, 0])
    with pytest.raises(aerobat.ReferenceError, match="free fall") as caught:
        reference.sample(2.0)
    assert caught.value.t == 2.0
    assert caught.value.margin == 0.0
    with pytest.raises(aerobat.ReferenceError):
        reference.sample(np.array([0.0, 1.0]))


def test_a_singular_configuration_carries_its_margin(vehicle, paper_reference):
    sample = paper_reference.sample(1.0)
    x = on_reference(sample)
    x[6:15] = (sample.world_from_reference @ np.diag([1.0, -1.0, -1.0])).reshape(9)
    with pytest.raises(aerobat.SingularConfigurationError, match="antipodal") as caught:
        aerobat.Controller(vehicle).evaluate(1.0, x, sample)
    assert caught.value.singularity == "antipodal-thrust"
    assert 0.0 <= caught.value.margin < 1e-6
    assert isinstance(caught.value, aerobat.ControlError)
    assert isinstance(caught.value, aerobat.AerobatError)
