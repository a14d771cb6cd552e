"""Controllers from Python: evaluate against closed forms and identities, the zero-order-hold
update, evaluate_batch equal to evaluate lane by lane."""

import numpy as np
import pytest

import aerobat
from conftest import on_reference

LAWS = ["dynamic", "quasi-static", "lee", "inertial", "euler", "mellinger", "brescianini"]


@pytest.mark.parametrize("law", LAWS)
def test_on_the_reference_every_law_commands_the_nominal_wrench(vehicle, paper_reference, law):
    # Identity: with zero error the command is the reference's nominal wrench f = m‖r̈ − g‖.
    controller = aerobat.Controller(vehicle, law)
    sample = paper_reference.sample(3.0)
    command = controller.evaluate(3.0, on_reference(sample), sample)
    assert command.thrust == pytest.approx(vehicle.mass * sample.specific_thrust[0], rel=1e-9)
    np.testing.assert_allclose(command.diagnostics["position_error_reference"], 0.0, atol=1e-12)
    # The rotor forces make the commanded wrench through the allocation matrix.
    wrench = vehicle.allocation_matrix @ command.rotor_forces
    np.testing.assert_allclose(wrench, [command.thrust, *command.torque_body], rtol=1e-12, atol=1e-12)
    assert command.saturation == 0.0


def test_quaternion_and_matrix_states_give_the_same_command(vehicle, paper_reference):
    sample = paper_reference.sample(1.0)
    x18 = on_reference(sample, offset=(0.1, -0.2, 0.05))
    rotation = x18[6:15].reshape(3, 3)
    # (w, x, y, z) of the rotation.
    w = np.sqrt(1.0 + np.trace(rotation)) / 2.0
    q = np.array([w, (rotation[2, 1] - rotation[1, 2]) / (4 * w), (rotation[0, 2] - rotation[2, 0]) / (4 * w),
                  (rotation[1, 0] - rotation[0, 1]) / (4 * w)])
    x13 = np.concatenate([x18[0:6], q, x18[15:18]])
    a = aerobat.Controller(vehicle).evaluate(1.0, x18, sample)
    b = aerobat.Controller(vehicle).evaluate(1.0, x13, sample)
    assert a.thrust == pytest.approx(b.thrust, rel=1e-12)
    np.testing.assert_allclose(a.torque_body, b.torque_body, rtol=1e-9, atol=1e-12)


def test_the_hold_update_is_exact_for_the_dynamic_feedback(vehicle, paper_reference):
    # The dynamic feedback's state ξ = (f/m, ḟ/m) is a chain of integrators driven by the held
    # ξ̈ = u: after a hold h the thrust is m(ξ₁ + hξ₂ + h²u/2), exactly quadratic in h. Its third
    # difference over equally spaced h vanishes to rounding and the second does not (an Euler
    # update z + h·ż would be linear in h).
    sample = paper_reference.sample(2.0)
    x = on_reference(sample, offset=(0.3, 0.0, -0.1))

    def thrust_after(h):
        controller = aerobat.Controller(vehicle)
        controller.evaluate(2.0, x, sample)
        controller.advance(h)
        return controller.evaluate(2.0, x, sample).thrust

    f = np.array([thrust_after(h) for h in (0.01, 0.02, 0.03, 0.04)])
    second = f[2] - 2 * f[1] + f[0]
    third = f[3] - 3 * f[2] + 3 * f[1] - f[0]
    assert abs(second) > 1e-6
    assert abs(third) < 1e-12 * abs(f).max()


def test_advance_needs_an_evaluation(vehicle):
    controller = aerobat.Controller(vehicle)
    with pytest.raises(aerobat.ControlError, match="evaluate first"):
        controller.advance(0.01)
    with pytest.raises(aerobat.InputError):
        controller.advance(float("nan"))


def test_integral_laws_report_their_states(vehicle, paper_reference):
    controller = aerobat.Controller(vehicle, "dynamic", position_poles=[-1.5] * 5,
                                    estimator={"kind": "both"})
    assert controller.has_integral_states
    assert controller.integral_state is None
    sample = paper_reference.sample(0.5)
    controller.evaluate(0.5, on_reference(sample), sample)
    state = controller.integral_state
    assert state["thrust_scale"] == 1.0
    np.testing.assert_array_equal(state["position_integral"], 0.0)
    assert [name for name in controller.poles] == ["position", "delta", "estimator"]


def test_evaluate_batch_equals_evaluate_lane_by_lane(vehicle, paper_reference):
    rng = np.random.default_rng(7)
    times = np.linspace(0.5, 9.5, 64)
    samples = paper_reference.sample(times)
    states = np.stack([on_reference(samples[i], rng.normal(scale=0.2, size=3)) for i in range(len(times))])
    batch_controller = aerobat.Controller(vehicle, "dynamic")
    batch = batch_controller.evaluate_batch(times, states, samples)
    batch_controller.advance_batch(0.01)
    batch2 = batch_controller.evaluate_batch(times, states, samples)
    for i in range(len(times)):
        single = aerobat.Controller(vehicle, "dynamic")
        c = single.evaluate(times[i], states[i], samples[i])
        assert batch.thrust[i] == c.thrust
        np.testing.assert_array_equal(batch.torque_body[i], c.torque_body)
        np.testing.assert_array_equal(batch.rotor_forces[i], c.rotor_forces)
        single.advance(0.01)
        assert batch2.thrust[i] == single.evaluate(times[i], states[i], samples[i]).thrust
    assert batch.diagnostics["tilt_angle"].shape == (64,)
    assert batch.diagnostics["position_error_reference"].shape == (64, 3)
    with pytest.raises(aerobat.InputError, match="reset_batch"):
        batch_controller.evaluate_batch(times[:3], states[:3], samples[0])
    batch_controller.reset_batch()
    assert len(batch_controller.evaluate_batch(times[:3], states[:3], samples[0])) == 3


def test_a_failing_lane_names_its_index(vehicle, paper_reference):
    sample = paper_reference.sample(1.0)
    states = np.stack([on_reference(sample)] * 4)
    # Lane 2 upside down: antipodal to the reference thrust axis.
    flipped = states[2].copy()
    flipped[6:15] = (sample.world_from_reference @ np.diag([1.0, -1.0, -1.0])).reshape(9)
    states[2] = flipped
    with pytest.raises(aerobat.SingularConfigurationError) as caught:
        aerobat.Controller(vehicle).evaluate_batch(1.0, states, sample)
    assert caught.value.index == 2
    assert caught.value.singularity == "antipodal-thrust"
    assert caught.value.margin < 1e-6


def test_evaluate_batch_reads_any_array_layout(vehicle, paper_reference):
    rng = np.random.default_rng(11)
    times = np.linspace(0.5, 9.5, 40)
    samples = paper_reference.sample(times)
    states = np.stack([on_reference(samples[i], rng.normal(scale=0.2, size=3)) for i in range(len(times))])
    contiguous = aerobat.Controller(vehicle).evaluate_batch(times, states, samples)
    wide = np.zeros((len(times), 36))
    wide[:, ::2] = states
    strided_times = np.repeat(times, 2)[::2]
    for layout, ts in ((np.asfortranarray(states), times), (wide[:, ::2], strided_times)):
        assert not layout.flags.c_contiguous
        other = aerobat.Controller(vehicle).evaluate_batch(ts, layout, samples)
        np.testing.assert_array_equal(other.thrust, contiguous.thrust)
        np.testing.assert_array_equal(other.torque_body, contiguous.torque_body)
        np.testing.assert_array_equal(other.rotor_forces, contiguous.rotor_forces)


def test_evaluate_batch_raises_for_the_lowest_failing_lane(vehicle, paper_reference):
    sample = paper_reference.sample(1.0)
    good = np.stack([on_reference(sample)] * 5000)
    bad = good.copy()
    bad[4000, 2] = np.nan
    bad[1234, 6:15] *= 1.01
    bad[3000, 6:15] = -bad[3000, 6:15]
    controller = aerobat.Controller(vehicle)
    # On the first call (which starts the lanes) and on started lanes alike.
    with pytest.raises(aerobat.InputError, match=r"states\[1234\].*not a rotation") as caught:
        controller.evaluate_batch(1.0, bad, sample)
    assert caught.value.key == "states[1234]"
    controller.evaluate_batch(1.0, good, sample)
    controller.advance_batch(0.01)
    with pytest.raises(aerobat.InputError, match=r"states\[1234\].*not a rotation"):
        controller.evaluate_batch(1.0, bad, sample)
    # The failed lanes hold no command: advancing would hold a stale one.
    with pytest.raises(aerobat.ControlError, match="evaluate_batch first"):
        controller.advance_batch(0.01)
    reflected = good.copy()
    reflected[3000] = bad[3000]
    reflected[4000] = bad[4000]
    with pytest.raises(aerobat.InputError, match=r"states\[3000\].*det -1\.000"):
        controller.evaluate_batch(1.0, reflected, sample)
    huge = good.copy()
    huge[7, 6:15] = 1e200
    with pytest.raises(aerobat.InputError, match=r"states\[7\].*not a rotation"):
        controller.evaluate_batch(1.0, huge, sample)
    controller.evaluate_batch(1.0, good, sample)
    controller.advance_batch(0.01)
