"""References from Python: vectorized sampling equals scalar sampling, derivatives against
finite differences, the yaw heading, flat outputs."""

import numpy as np
import pytest

import aerobat


def test_vectorized_sampling_equals_scalar_sampling(paper_reference):
    times = np.linspace(0.0, 15.0, 101)
    samples = paper_reference.sample(times)
    assert len(samples) == 101
    assert samples.position_derivatives.shape == (101, 7, 3)
    assert samples.world_from_reference.shape == (101, 3, 3)
    assert samples.omega_derivatives.shape == (101, 4, 3)
    for i in (0, 37, 100):
        one = paper_reference.sample(float(times[i]))
        np.testing.assert_array_equal(samples.position[i], one.position)
        np.testing.assert_array_equal(samples.world_from_reference[i], one.world_from_reference)
        np.testing.assert_array_equal(samples[i].omega_derivatives, one.omega_derivatives)
    assert samples[-1].t == 15.0
    with pytest.raises(IndexError):
        samples[101]


def test_velocity_is_the_derivative_of_position(paper_reference):
    h = 1e-5
    for t in (1.0, 4.2, 8.8):
        p = paper_reference.sample(np.array([t - h, t + h])).position
        np.testing.assert_allclose((p[1] - p[0]) / (2 * h), paper_reference.sample(t).velocity, atol=1e-8)


def test_the_yaw_heading_points_the_reference_x_axis_along_the_yaw():
    yaw = aerobat.Yaw.sinusoid(0.3, 0.5, 1.2)
    circle = aerobat.Trajectory.circle([0, 0, 1], 1.0, 2.0)
    reference = aerobat.Reference(circle, aerobat.Heading.yaw(yaw))
    for t in (0.0, 0.7, 2.5):
        # ē_x lies in the plane of ē_z and h = (cos ψ, sin ψ, 0): ē_y ⟂ h, ē_x·h > 0.
        frame = reference.sample(t).world_from_reference
        psi = yaw.jet(t)[0]
        h = np.array([np.cos(psi), np.sin(psi), 0.0])
        assert abs(frame[:, 1] @ h) < 1e-14
        assert frame[:, 0] @ h > 0.9
    # Hovering, ω̄_R is ψ̇ about z.
    hover = aerobat.Reference(aerobat.Trajectory.hover([0, 0, 1]), aerobat.Heading.yaw(yaw))
    assert hover.sample(0.4).omega_derivatives[0][2] == pytest.approx(yaw.jet(0.4)[1], abs=1e-14)


def test_flat_outputs_give_the_sample_of_the_same_yaw_reference():
    yaw = aerobat.Yaw.rate(0.2, 0.4)
    circle = aerobat.Trajectory.circle([0, 0, 1], 1.5, 3.0)
    reference = aerobat.Reference(circle, aerobat.Heading.yaw(yaw))
    t = 1.3
    snap = aerobat.Sample.from_flat_outputs(t, circle.position_jet(t)[:5], yaw.jet(t)[:3])
    full = aerobat.Sample.from_flat_outputs(t, circle.position_jet(t), yaw.jet(t))
    assert snap.order == "snap" and full.order == "full"
    np.testing.assert_allclose(full.world_from_reference, reference.sample(t).world_from_reference, atol=1e-15)
    np.testing.assert_allclose(full.omega_derivatives, reference.sample(t).omega_derivatives, atol=1e-12)
    np.testing.assert_allclose(snap.omega_derivatives[:2], full.omega_derivatives[:2], atol=1e-12)


def test_min_snap_passes_through_its_waypoints():
    waypoints = np.array([[0, 0, 1], [1, 0, 1.5], [1, 1, 1], [0, 1, 1.2]], dtype=float)
    trajectory = aerobat.Trajectory.min_snap(waypoints, durations=[1.0, 1.5, 2.0])
    knots = np.cumsum([0.0, 1.0, 1.5, 2.0])
    for point, t in zip(waypoints, knots):
        np.testing.assert_allclose(trajectory.position_jet(t)[0], point, atol=1e-9)
    assert trajectory.time_span == pytest.approx((0.0, 4.5))
    timed = aerobat.Trajectory.min_snap(waypoints, max_speed=1.0, max_acceleration=2.0)
    assert timed.time_span[1] > 0.0
