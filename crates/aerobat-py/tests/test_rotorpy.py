"""RotorPy flies aerobat: RotorPy's Environment with its aerodynamic Multirotor
(control_abstraction="cmd_motor_speeds", aero=True: rotor drag, parasitic drag, motor lag) and
the adapter (the dynamic and the quasi-static law, each with its defaults), beside RotorPy's own
SE3Control on the same course. aerobat completes every case and its tracking RMS after the
transient is no worse than SE3Control's. The numbers are printed
(pytest -s) and recorded in docs/verification.md."""

import os

import numpy as np
import pytest

import aerobat
from aerobat.rotorpy import MovingFrameController

rotorpy = pytest.importorskip("rotorpy")
from rotorpy.controllers.quadrotor_control import SE3Control  # noqa: E402
from rotorpy.environments import Environment  # noqa: E402
from rotorpy.trajectories.circular_traj import ThreeDCircularTraj  # noqa: E402
from rotorpy.trajectories.minsnap import MinSnap  # noqa: E402
from rotorpy.vehicles.crazyflie_params import quad_params as crazyflie  # noqa: E402
from rotorpy.vehicles.hummingbird_params import quad_params as hummingbird  # noqa: E402
from rotorpy.vehicles.multirotor import Multirotor  # noqa: E402


class AerobatTrajectory:
    """An aerobat trajectory as RotorPy flat outputs with a constant yaw: the inverted vertical
    loop in the x–z plane, flown with the nose along +y (yaw π/2) so that the heading stays
    defined (yaw 0 puts the horizontal heading direction in the loop's plane, where the thrust
    axis passes through it: both controllers' heading constructions are singular there)."""

    def __init__(self, trajectory, yaw=np.pi / 2):
        self.trajectory = trajectory
        self.yaw = yaw

    def update(self, t):
        jet = self.trajectory.position_jet(t)
        keys = ("x", "x_dot", "x_ddot", "x_dddot", "x_ddddot")
        flat = {k: jet[i] for i, k in enumerate(keys)}
        flat.update(yaw=self.yaw, yaw_dot=0.0, yaw_ddot=0.0)
        return flat


def initial_state(position, velocity=(0.0, 0.0, 0.0)):
    return {
        "x": np.asarray(position, dtype=float),
        "v": np.asarray(velocity, dtype=float),
        "q": np.array([0.0, 0.0, 0.0, 1.0]),
        "w": np.zeros(3),
        "wind": np.zeros(3),
        "rotor_speeds": np.zeros(4),
    }


def fly(params, controller, trajectory, t_final):
    """Flies from the reference's start (position and velocity, level, hover rotor speeds)."""
    flat = trajectory.update(0.0)
    vehicle = Multirotor(params, initial_state=initial_state(flat["x"], flat["x_dot"]),
                         control_abstraction="cmd_motor_speeds", aero=True)
    # Hover speeds at the start, as RotorPy's examples do.
    vehicle.initial_state["rotor_speeds"] = np.full(4, np.sqrt(params["mass"] * 9.81 / (4 * params["k_eta"])))
    env = Environment(vehicle=vehicle, controller=controller, trajectory=trajectory, sim_rate=100)
    result = env.run(t_final=t_final, terminate=False, plot=False, animate_bool=False, verbose=False)
    return result


def tracking(result, after):
    t = result["time"]
    error = np.linalg.norm(result["state"]["x"] - result["flat"]["x"], axis=1)
    late = t >= after
    return {
        "completed": bool(np.all(np.isfinite(result["state"]["x"]))),
        "t_end": float(t[-1]),
        "rms": float(np.sqrt(np.mean(error[late] ** 2))),
        "max": float(np.max(error[late])),
    }


LOOP = aerobat.Trajectory.vertical_loop(center=[0.0, 0.0, 2.0], radius=1.0, centripetal_acceleration=1.5 * 9.81)

CASES = {
    "circle with sinusoidal yaw (Crazyflie)": (crazyflie, lambda: ThreeDCircularTraj(center=np.array([0, 0, 1.0]), radius=np.array([1.0, 1.0, 0.0]), yaw_bool=True), 10.0, 2.0),
    "min-snap course (Crazyflie)": (
        crazyflie,
        lambda: MinSnap(points=np.array([[0, 0, 1.0], [1, 0, 1.5], [1, 1, 1.0], [0, 1, 1.5], [0, 0, 1.0]]),
                        v_avg=0.8, verbose=False),
        9.0, 1.0,
    ),
    "inverted vertical loop (Hummingbird)": (
        hummingbird, lambda: AerobatTrajectory(LOOP), 6.0, 1.0,
    ),
}


@pytest.mark.filterwarnings("ignore:quad_params")
@pytest.mark.parametrize("name", list(CASES))
def test_rotorpy_flies_aerobat_no_worse_than_se3control(name):
    params, make_trajectory, t_final, after = CASES[name]
    theirs = tracking(fly(params, SE3Control(params), make_trajectory(), t_final), after)
    print(f"\n{name}: SE3Control {theirs}")
    # The quasi-static law with RotorPy's flat outputs as they are: r⁽⁵⁾ = r⁽⁶⁾ = ψ⁽³⁾ = ψ⁽⁴⁾ = 0.
    for law in ("dynamic", "quasi-static"):
        ours = tracking(fly(params, MovingFrameController(params, law), make_trajectory(), t_final), after)
        print(f"{name}: aerobat {law} {ours}")
        assert ours["completed"] and ours["t_end"] >= t_final - 0.011
        assert ours["rms"] <= theirs["rms"]


def test_the_adapter_handles_first_call_time_going_back_and_nan():
    params = crazyflie
    # RotorPy's Crazyflie inertia is not a rigid body's (Izz > Ixx + Iyy): the model is projected.
    with pytest.warns(UserWarning, match="triangle inequality"):
        controller = MovingFrameController(params)
    assert controller.vehicle.inertia[2, 2] == pytest.approx(params["Ixx"] + params["Iyy"])
    assert MovingFrameController(hummingbird).vehicle.inertia[2, 2] == hummingbird["Izz"]
    trajectory = ThreeDCircularTraj(center=np.array([0, 0, 1.0]), radius=np.array([1.0, 1.0, 0.0]))
    # Near the reference (0.05 m off): the rotors stay inside their limits.
    start = trajectory.update(0.0)
    state = initial_state(start["x"] + np.array([0.05, 0.0, 0.0]), start["x_dot"])
    first = controller.update(0.0, state, trajectory.update(0.0))
    assert set(first) >= {"cmd_motor_speeds", "cmd_motor_thrusts", "cmd_thrust", "cmd_moment", "cmd_q", "cmd_w", "cmd_acc"}
    # The motor thrusts make the thrust and moment through RotorPy's own allocation matrix.
    k = params["k_m"] / params["k_eta"]
    f_to_tm = np.vstack([np.ones(4),
                         np.array([np.cross(params["rotor_pos"][key], [0, 0, 1])[:2] for key in params["rotor_pos"]]).T,
                         k * params["rotor_directions"]])
    np.testing.assert_allclose(f_to_tm @ first["cmd_motor_thrusts"], [first["cmd_thrust"], *first["cmd_moment"]],
                               rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(params["k_eta"] * first["cmd_motor_speeds"] ** 2, first["cmd_motor_thrusts"], rtol=1e-12)
    later = controller.update(0.01, state, trajectory.update(0.01))
    assert later["cmd_thrust"] != first["cmd_thrust"]
    # Time going back: a new run, the first command again, bit for bit.
    again = controller.update(0.0, state, trajectory.update(0.0))
    assert again["cmd_thrust"] == first["cmd_thrust"]
    np.testing.assert_array_equal(again["cmd_motor_speeds"], first["cmd_motor_speeds"])
    bad = dict(state, v=np.array([np.nan, 0.0, 0.0]))
    with pytest.raises(aerobat.InputError, match="not finite"):
        controller.update(0.02, bad, trajectory.update(0.02))


@pytest.mark.filterwarnings("ignore:quad_params")
def test_the_commands_mean_what_rotorpy_control_abstractions_read():
    from scipy.spatial.transform import Rotation

    for params in (crazyflie, hummingbird):
        controller = MovingFrameController(params)
        trajectory = ThreeDCircularTraj(center=np.array([0, 0, 1.0]), radius=np.array([1.0, 1.0, 0.0]), yaw_bool=True)
        flat = trajectory.update(0.7)
        sample = aerobat.Sample.from_flat_outputs(
            0.7, np.array([flat[k] for k in ("x", "x_dot", "x_ddot", "x_dddot", "x_ddddot")]),
            np.array([flat["yaw"], flat["yaw_dot"], flat["yaw_ddot"]]), np.array([0, 0, -params.get("g", 9.81)]))
        # On the reference (position, velocity, attitude R_R, rate ω̄_R): RotorPy's quaternion order.
        q_wxyz = Rotation.from_matrix(sample.world_from_reference).as_quat()
        on_reference = {"x": flat["x"], "v": flat["x_dot"], "q": q_wxyz, "w": sample.omega_derivatives[0]}
        command = controller.update(0.7, on_reference, flat)
        # cmd_ctatt: RotorPy reads cmd_q with scipy's Rotation.from_quat as the desired attitude.
        np.testing.assert_allclose(Rotation.from_quat(command["cmd_q"]).as_matrix(), sample.world_from_reference,
                                   atol=1e-12)
        # cmd_acc: the mass-normalized thrust vector, r̈_R − g on the reference, and RotorPy's thrust
        # m·cmd_acc·b₃ is the law's thrust there.
        np.testing.assert_allclose(command["cmd_acc"], flat["x_ddot"] + np.array([0, 0, params.get("g", 9.81)]), rtol=1e-9)
        b3 = Rotation.from_quat(on_reference["q"]).as_matrix()[:, 2]
        assert params["mass"] * command["cmd_acc"] @ b3 == pytest.approx(command["cmd_thrust"], rel=1e-12)
        # Off the reference, cmd_ctbr: RotorPy's moment Θ k_w (cmd_w − ω), with RotorPy's own Θ, is
        # the law's torque (the Crazyflie's Θ differs from the adapter's projected model).
        off = dict(on_reference, x=flat["x"] + np.array([0.03, -0.02, 0.01]), w=on_reference["w"] + 0.1)
        command = controller.update(0.71, off, trajectory.update(0.71))
        inertia = np.array([[params["Ixx"], params["Ixy"], params["Ixz"]],
                            [params["Ixy"], params["Iyy"], params["Iyz"]],
                            [params["Ixz"], params["Iyz"], params["Izz"]]])
        k_w = params.get("k_w", 1)
        np.testing.assert_allclose(inertia @ (k_w * (command["cmd_w"] - off["w"])), command["cmd_moment"],
                                   rtol=1e-10, atol=1e-15)


@pytest.mark.filterwarnings("ignore:quad_params")
def test_the_quasi_static_law_takes_higher_derivatives_from_the_flat_output_or_a_callable():
    trajectory = ThreeDCircularTraj(center=np.array([0, 0, 1.0]), radius=np.array([1.0, 1.0, 0.0]))
    w = trajectory.omega[0]

    def higher(t):  # the circle's r⁽⁵⁾, r⁽⁶⁾ in closed form; its yaw is 0
        return {"x_dddddot": np.array([-w**5 * np.sin(w * t), w**5 * np.cos(w * t), 0.0]),
                "x_ddddddot": np.array([-w**6 * np.cos(w * t), -w**6 * np.sin(w * t), 0.0])}

    start = trajectory.update(0.0)
    state = initial_state(start["x"] + np.array([0.05, 0.0, 0.02]), start["x_dot"])

    def command(controller, with_keys=False):
        flat = trajectory.update(0.0)
        if with_keys:
            flat.update(higher(0.0))
        return controller.update(0.0, state, flat)["cmd_moment"]

    zero = command(MovingFrameController(crazyflie, "quasi-static"))
    by_callable = command(MovingFrameController(crazyflie, "quasi-static", higher_derivatives=higher))
    by_keys = command(MovingFrameController(crazyflie, "quasi-static"), with_keys=True)
    np.testing.assert_array_equal(by_callable, by_keys)
    assert not np.array_equal(by_callable, zero)  # off the reference they enter the command
    # The adapter's command is the law's on the full sample of the closed form.
    full = np.array([start[k] for k in ("x", "x_dot", "x_ddot", "x_dddot", "x_ddddot")]
                    + [higher(0.0)["x_dddddot"], higher(0.0)["x_ddddddot"]])
    exact = aerobat.Sample.from_flat_outputs(0.0, full, np.zeros(5), np.array([0, 0, -9.81]))
    law = MovingFrameController(crazyflie, "quasi-static").controller
    x = np.concatenate([state["x"], state["v"], [1.0, 0.0, 0.0, 0.0], state["w"]])
    np.testing.assert_array_equal(law.evaluate(0.0, x, exact).torque_body, by_callable)
    # The dynamic law reads only the snap: the higher derivatives change nothing.
    np.testing.assert_array_equal(command(MovingFrameController(crazyflie, higher_derivatives=higher)),
                                  command(MovingFrameController(crazyflie)))
    with pytest.raises(aerobat.InputError, match="higher_derivatives"):
        MovingFrameController(crazyflie, "quasi-static", higher_derivatives=[0.0])
    for bad in ({"x_dddddot": np.array([np.nan, 0.0, 0.0])}, {"x_ddddddot": np.zeros(2)}, {"yaw_dddot": np.inf}):
        controller = MovingFrameController(crazyflie, "quasi-static", higher_derivatives=lambda t, bad=bad: bad)
        with pytest.raises(aerobat.InputError, match=next(iter(bad))):
            controller.update(0.0, state, trajectory.update(0.0))


def circle_higher_derivatives(trajectory):
    """r⁽⁵⁾, r⁽⁶⁾, ψ⁽³⁾, ψ⁽⁴⁾ of RotorPy's ThreeDCircularTraj with yaw_bool=True in closed form
    (its yaw is 0.8·π/2·sin 2.5t; its yaw_ddot has the opposite sign of that yaw's, RotorPy's
    own, which these do not correct)."""
    radius, omega, amplitude = trajectory.radius, trajectory.omega, 0.8 * np.pi / 2

    def derivatives(t):
        def order(n):
            return np.array([radius[0] * omega[0]**n * np.cos(omega[0] * t + n * np.pi / 2),
                             radius[1] * omega[1]**n * np.sin(omega[1] * t + n * np.pi / 2),
                             radius[2] * omega[2]**n * np.sin(omega[2] * t + n * np.pi / 2)])
        return {"x_dddddot": order(5), "x_ddddddot": order(6),
                "yaw_dddot": -amplitude * 2.5**3 * np.cos(2.5 * t), "yaw_ddddot": amplitude * 2.5**4 * np.sin(2.5 * t)}
    return derivatives


def min_snap_higher_derivatives(trajectory):
    """r⁽⁵⁾, r⁽⁶⁾, ψ⁽³⁾, ψ⁽⁴⁾ of a RotorPy MinSnap from its segment polynomials (the segment
    lookup of MinSnap.update)."""
    def derivatives(t):
        t = np.clip(t, trajectory.t_keyframes[0], trajectory.t_keyframes[-1])
        for i in range(trajectory.t_keyframes.size - 1):
            if trajectory.t_keyframes[i] + trajectory.delta_t[i] >= t:
                break
        s = t - trajectory.t_keyframes[i]
        position = {key: np.array([np.polyval(np.polyder(trajectory.x_poly[i, j, :], m=m), s) for j in range(3)])
                    for key, m in (("x_dddddot", 5), ("x_ddddddot", 6))}
        yaw = {key: np.polyval(np.polyder(trajectory.yaw_poly[i, 0, :], m=m), s)
               for key, m in (("yaw_dddot", 3), ("yaw_ddddot", 4))}
        return {**position, **yaw}
    return derivatives


def loop_higher_derivatives(trajectory):
    """r⁽⁵⁾, r⁽⁶⁾ of aerobat's own loop (exact jets); its yaw is constant."""
    return lambda t: dict(zip(("x_dddddot", "x_ddddddot"), trajectory.trajectory.position_jet(t)[5:7]))


HIGHER_DERIVATIVES = dict(zip(CASES, (circle_higher_derivatives, min_snap_higher_derivatives, loop_higher_derivatives)))


@pytest.mark.skipif(not os.environ.get("AEROBAT_ROTORPY_STUDY"), reason="a study: AEROBAT_ROTORPY_STUDY=1 runs it")
@pytest.mark.filterwarnings("ignore:quad_params")
@pytest.mark.parametrize("name", list(CASES))
def test_zero_higher_derivatives_cost_the_quasi_static_law_little(name):
    """The quasi-static law with RotorPy's flat outputs as they are (r⁽⁵⁾ = r⁽⁶⁾ = ψ⁽³⁾ = ψ⁽⁴⁾ = 0)
    against the same flight with them exact; and with the estimator of the dynamic defaults."""
    params, make_trajectory, t_final, after = CASES[name]
    zero = tracking(fly(params, MovingFrameController(params, "quasi-static"), make_trajectory(), t_final), after)
    trajectory = make_trajectory()
    exact_controller = MovingFrameController(params, "quasi-static",
                                             higher_derivatives=HIGHER_DERIVATIVES[name](trajectory))
    exact = tracking(fly(params, exact_controller, trajectory, t_final), after)
    print(f"\n{name}: quasi-static, zero higher derivatives {zero}\n{name}: quasi-static, exact {exact}")
    for higher in (False, True):
        trajectory = make_trajectory()
        options = {"higher_derivatives": HIGHER_DERIVATIVES[name](trajectory)} if higher else {}
        controller = MovingFrameController(params, "quasi-static", estimator={"kind": "both", "poles": [-10.0, -10.0]},
                                           **options)
        try:
            result = tracking(fly(params, controller, trajectory, t_final), after)
        except aerobat.SingularConfigurationError as failure:
            result = f"{failure} at t = {controller._t_last:.2f} s"
        print(f"{name}: quasi-static with the estimator, {'exact' if higher else 'zero'} higher derivatives {result}")
    assert zero["completed"] and exact["completed"]
    assert abs(zero["rms"] - exact["rms"]) <= 2e-3
