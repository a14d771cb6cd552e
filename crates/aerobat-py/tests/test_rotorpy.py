"""RotorPy flies aerobat: RotorPy's Environment with its aerodynamic Multirotor
(control_abstraction="cmd_motor_speeds", aero=True: rotor drag, parasitic drag, motor lag) and
the adapter, beside RotorPy's own SE3Control on the same course. aerobat completes every case and
its tracking RMS after the transient is no worse than SE3Control's. The numbers are printed
(pytest -s) and recorded in docs/verification.md."""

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
    ours = tracking(fly(params, MovingFrameController(params), make_trajectory(), t_final), after)
    theirs = tracking(fly(params, SE3Control(params), make_trajectory(), t_final), after)
    print(f"\n{name}: aerobat {ours}, SE3Control {theirs}")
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
