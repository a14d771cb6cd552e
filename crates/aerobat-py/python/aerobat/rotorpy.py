"""aerobat's controllers inside RotorPy: :class:`MovingFrameController` implements RotorPy 3's
controller interface ``update(t, state, flat_output)`` and can replace its ``SE3Control``.

The reference is the (position, yaw) reference of RotorPy's flat outputs (``x`` ... ``x_ddddot``,
``yaw``, ``yaw_dot``, ``yaw_ddot``) mapped through the yaw heading; RotorPy's state dict (``x``,
``v``, ``q`` as [i, j, k, w], ``w`` in body coordinates) is aerobat's rigid-body state; the
vehicle parameters (mass, inertia, rotor positions and directions, ``k_eta``, ``k_m``, rotor
speed limits) are aerobat's allocation: rotor i at ``rotor_pos['r<i>']`` with reaction-torque
factor ``rotor_directions[i] * k_m / k_eta`` and force limits ``k_eta * rotor_speed_{min,max}**2``.

RotorPy calls ``update`` once per simulation step; the controller state is advanced between
two calls by the law's exact zero-order-hold update over the elapsed time. A call at an earlier
time than the previous one starts a new run (the controller state is reset); a call at the same
time evaluates again without advancing.

RotorPy is an optional dependency (``pip install aerobat[rotorpy]``): this module imports
nothing from it, it only reads the dicts RotorPy passes.
"""

import math
import warnings

import numpy as np

from ._aerobat import Controller, Sample, Vehicle
from ._errors import InputError

#: The adapter's default options per law: chosen on RotorPy's bundled vehicles (Crazyflie,
#: Hummingbird) with their motor lag and aerodynamics on (docs/verification.md, "RotorPy").
DEFAULT_OPTIONS = {
    "dynamic": {
        "position_poles": [-8.0] * 5,
        "delta_poles": [-16.0] * 3,
        "estimator": {"kind": "both", "poles": [-10.0, -10.0]},
    },
    # Integral action without the estimator: with the disturbance estimate (kinds "both" and
    # "disturbance") the quasi-static law loses the inverted loop at the Hummingbird's parameters
    # (its D_zz reaches 0), although it tracks the Crazyflie courses closer with it.
    "quasi-static": {
        "along_poles": [-8.0] * 3,
        "lateral_poles": [-8.0] * 5,
        "delta_poles": [-16.0] * 3,
    },
}

_FLAT_KEYS = ("x", "x_dot", "x_ddot", "x_dddot", "x_ddddot")


def _rotorpy_inertia(quad_params):
    """The inertia matrix RotorPy's ``Multirotor`` builds from ``quad_params``, kg m^2."""
    return np.array(
        [
            [quad_params["Ixx"], quad_params["Ixy"], quad_params["Ixz"]],
            [quad_params["Ixy"], quad_params["Iyy"], quad_params["Iyz"]],
            [quad_params["Ixz"], quad_params["Iyz"], quad_params["Izz"]],
        ],
        dtype=float,
    )


def vehicle_from_rotorpy(quad_params):
    """aerobat's :class:`~aerobat.Vehicle` of a RotorPy ``quad_params`` dict (four rotors)."""
    try:
        mass = float(quad_params["mass"])
        inertia = _rotorpy_inertia(quad_params)
        rotor_pos = quad_params["rotor_pos"]
        directions = np.asarray(quad_params["rotor_directions"], dtype=float)
        k_eta = float(quad_params["k_eta"])
        k_m = float(quad_params["k_m"])
        speed_min = float(quad_params.get("rotor_speed_min", 0.0))
        speed_max = float(quad_params.get("rotor_speed_max", math.inf))
    except KeyError as missing:
        raise InputError(f"quad_params: missing key {missing}") from None
    if quad_params.get("num_rotors", 4) != 4 or len(rotor_pos) != 4 or directions.shape != (4,):
        raise InputError("quad_params: aerobat's allocation has exactly four rotors")
    if not (k_eta > 0.0 and k_m > 0.0):
        raise InputError(f"quad_params: k_eta and k_m must be positive, got {k_eta}, {k_m}")
    positions = np.array([rotor_pos[key] for key in rotor_pos], dtype=float)
    inertia = _physical_inertia(inertia)
    return Vehicle.from_rotors(
        mass,
        inertia,
        positions,
        directions * (k_m / k_eta),
        rotor_force_min=k_eta * speed_min**2,
        rotor_force_max=k_eta * speed_max**2,
    )


def _physical_inertia(inertia):
    """``inertia`` with its largest principal moment lowered to the sum of the other two when
    it exceeds it (no rigid body has such moments, and aerobat refuses them): RotorPy's
    Crazyflie has Izz = 2.89e-5 > Ixx + Iyy = 2.86e-5 kg m^2. The controller's model then
    differs from RotorPy's plant by that excess (1 % for the Crazyflie), which the law's
    feedback absorbs; a warning says so."""
    symmetric = 0.5 * (inertia + inertia.T)
    moments, axes = np.linalg.eigh(symmetric)
    if not moments[0] > 0.0 or moments[2] <= moments[0] + moments[1]:
        return inertia
    warnings.warn(
        f"quad_params: principal moments {moments.tolist()} violate the triangle inequality; "
        f"the controller's model uses {moments[2]:.4g} -> {moments[0] + moments[1]:.4g} kg m^2",
        stacklevel=3,
    )
    moments[2] = moments[0] + moments[1]
    return axes @ np.diag(moments) @ axes.T


def _quaternion_ijkw(matrix):
    """The unit quaternion [i, j, k, w] of a rotation matrix (Shepperd's method, w >= 0)."""
    m = matrix
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(1.0 + trace)
        w, x, y, z = 0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        w, x, y, z = (m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        w, x, y, z = (m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        w, x, y, z = (m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s
    if w < 0.0:
        w, x, y, z = -w, -x, -y, -z
    return np.array([x, y, z, w])


class MovingFrameController:
    """An aerobat law as a RotorPy controller.

    ``quad_params`` is a RotorPy vehicle dict (e.g. ``rotorpy.vehicles.crazyflie_params``);
    ``law`` any controller kind of :class:`aerobat.Controller` ("dynamic" by default, the
    moving-frame dynamic feedback); ``poles_and_options`` are its keyword options (the keys of
    a scenario's ``[controller]`` table), which replace the adapter's defaults for the moving-frame
    laws (:data:`DEFAULT_OPTIONS`: integral action on, and for the dynamic law the estimator of
    thrust scale and disturbance, poles chosen with RotorPy's motor lag and drag in mind). Pass
    ``estimator=None`` to fly without the estimator, or an estimator table to add one.

    ``update`` returns every command RotorPy's control abstractions read (``Multirotor``'s
    ``control_abstraction``), each meaning what RotorPy's ``Multirotor.get_cmd_motor_speeds``
    does with it:

    - ``cmd_motor_speeds`` (rad/s; ``"cmd_motor_speeds"``, taken as they are, then RotorPy's
      motor lag): the law's wrench through aerobat's allocation inside the rotor limits, with the
      lead on the motor lag below;
    - ``cmd_motor_thrusts`` (N; ``"cmd_motor_thrusts"``, RotorPy takes sqrt(F / k_eta)):
      k_eta times the squared ``cmd_motor_speeds``, so both abstractions command the same speeds;
    - ``cmd_thrust`` (N) and ``cmd_moment`` (N·m, body coordinates; ``"cmd_ctbm"``, through
      RotorPy's own allocation, without rotor limits): the law's wrench;
    - ``cmd_w`` (rad/s, body; ``"cmd_ctbr"``, where RotorPy applies the moment
      Θ·k_w·(``cmd_w`` − ω) with its own inertia Θ and gain k_w): ω + Θ⁻¹τ / k_w with RotorPy's
      Θ (not the adapter's projected model), so that moment is exactly the law's torque τ;
    - ``cmd_q`` ([i, j, k, w], scalar last as scipy's ``Rotation.from_quat`` reads it;
      ``"cmd_ctatt"``, the desired world_from_body attitude RotorPy's attitude PD steers to, with
      ``cmd_thrust`` applied along the current body z): the reference attitude R_R, the
      attitude of the vehicle on the reference with the reference's heading;
    - ``cmd_acc`` (m/s², world; ``"cmd_acc"``, RotorPy's "mass normalized thrust vector": it
      applies the thrust m·``cmd_acc``·b₃ along the current body axis b₃ and steers b₃ to
      ``cmd_acc``'s direction, its heading from world x, ignoring yaw): the commanded specific
      thrust f/m along the reference thrust axis ē_z (r̈_R − g on the reference, [0, 0, g] in
      hover).

    Through ``cmd_ctatt`` and ``cmd_acc`` RotorPy's attitude loop replaces the law's attitude
    dynamics, so the law is exact only through the motor, thrust-and-moment and rate
    abstractions.

    The quasi-static law reads the reference to r⁽⁶⁾ and ψ⁽⁴⁾; RotorPy's flat outputs end at
    the snap and ψ̈. The adapter takes the higher derivatives from the flat output's keys
    ``x_dddddot`` (r⁽⁵⁾), ``x_ddddddot`` (r⁽⁶⁾), ``yaw_dddot`` and ``yaw_ddddot`` when the
    trajectory provides them, else from ``higher_derivatives(t)``, a callable returning a mapping
    with any of those keys; a derivative given by neither is zero. Zero higher derivatives leave
    the law's feedforward of ω̄̈ and ω̄⃛ short (docs/verification.md, "RotorPy", measures what
    that costs); the dynamic law reads only the snap and ψ̈ and needs none.
    """

    def __init__(self, quad_params, law="dynamic", motor_lag_compensation=True, higher_derivatives=None,
                 **poles_and_options):
        self.vehicle = vehicle_from_rotorpy(quad_params)
        self.motor_time_constant = float(quad_params.get("tau_m", 0.0)) if motor_lag_compensation else 0.0
        self._speeds_last = None
        options = dict(DEFAULT_OPTIONS.get(law, {}))
        options.update(poles_and_options)
        options = {k: v for k, v in options.items() if v is not None}
        self.options = options
        self.controller = Controller(self.vehicle, law, **options)
        self.gravity = np.array([0.0, 0.0, -float(quad_params.get("g", 9.81))])
        self._k_eta = float(quad_params["k_eta"])
        self._k_w = float(quad_params.get("k_w", 1.0))
        # RotorPy's rate loop multiplies by its own inertia, not the adapter's projected model.
        self._rotorpy_inertia_inverse = np.linalg.inv(_rotorpy_inertia(quad_params))
        self._full = self.controller.reference_order == "full"
        if higher_derivatives is not None and not callable(higher_derivatives):
            raise InputError("higher_derivatives: expected a callable t -> mapping, or None")
        self.higher_derivatives = higher_derivatives
        self._t_last = None
        self._state = np.empty(13)
        self._flat = np.zeros((7 if self._full else 5, 3))
        self._yaw = np.zeros(5 if self._full else 3)

    def reset(self):
        """Forgets the controller state: the next ``update`` starts a new run."""
        self.controller.reset()
        self._t_last = None

    def _read_higher_derivatives(self, t, flat_output):
        """r⁽⁵⁾, r⁽⁶⁾, ψ⁽³⁾, ψ⁽⁴⁾ into the full sample's rows: the flat output's, else the
        callable's, else zero."""
        extra = self.higher_derivatives(t) if self.higher_derivatives is not None else {}
        for target, row, key, shape in (
            (self._flat, 5, "x_dddddot", (3,)),
            (self._flat, 6, "x_ddddddot", (3,)),
            (self._yaw, 3, "yaw_dddot", ()),
            (self._yaw, 4, "yaw_ddddot", ()),
        ):
            value = flat_output.get(key, extra.get(key))
            if value is None:
                target[row] = 0.0
                continue
            value = np.asarray(value, dtype=float)
            if value.shape != shape or not np.all(np.isfinite(value)):
                raise InputError(f"{key} at t = {t} s: expected a finite array of shape {shape}, got {value!r}")
            target[row] = value

    def update(self, t, state, flat_output):
        """The command dict at time ``t`` (s) for RotorPy's ``state`` and ``flat_output``."""
        t = float(t)
        if not math.isfinite(t):
            raise InputError(f"t: {t} is not finite")
        elapsed = None
        if self._t_last is None or t < self._t_last:
            self.controller.reset()
            self._speeds_last = None
        elif t > self._t_last:
            elapsed = t - self._t_last
            self.controller.advance(elapsed)
        x = self._state
        try:
            q = state["q"]
            x[0:3] = state["x"]
            x[3:6] = state["v"]
            x[6] = q[3]
            x[7:10] = q[0:3]
            x[10:13] = state["w"]
            for i, key in enumerate(_FLAT_KEYS):
                self._flat[i] = flat_output[key]
            self._yaw[0] = flat_output["yaw"]
            self._yaw[1] = flat_output.get("yaw_dot", 0.0)
            self._yaw[2] = flat_output.get("yaw_ddot", 0.0)
            if self._full:
                self._read_higher_derivatives(t, flat_output)
        except KeyError as missing:
            raise InputError(f"RotorPy state or flat output: missing key {missing}") from None
        if not np.all(np.isfinite(x)):
            raise InputError(f"state: not finite at t = {t} s: {state}")
        norm = math.sqrt(x[6] ** 2 + x[7] ** 2 + x[8] ** 2 + x[9] ** 2)
        x[6:10] /= norm
        sample = Sample.from_flat_outputs(t, self._flat, self._yaw, self.gravity)
        command = self.controller.evaluate(t, x, sample)
        self._t_last = t

        thrust = command.thrust
        torque = command.torque_body
        forces = command.rotor_forces
        speeds = np.sqrt(np.maximum(forces, 0.0) / self._k_eta)
        commanded = speeds
        if self.motor_time_constant > 0.0:
            # RotorPy's motors follow their command with a first-order lag, tau ω' = u − ω: the
            # command u = ω_d + tau·ω_d' (ω_d' by the difference over the last step) makes the
            # rotor speeds follow the law's ω_d instead of lagging behind it.
            if elapsed is not None and self._speeds_last is not None:
                commanded = speeds + self.motor_time_constant * (speeds - self._speeds_last) / elapsed
            self._speeds_last = speeds
        reference_attitude = sample.world_from_reference
        omega = x[10:13]
        return {
            "cmd_motor_speeds": commanded,
            "cmd_motor_thrusts": self._k_eta * commanded**2,
            "cmd_thrust": thrust,
            "cmd_moment": torque,
            "cmd_w": omega + self._rotorpy_inertia_inverse @ torque / self._k_w,
            "cmd_q": _quaternion_ijkw(reference_attitude),
            "cmd_acc": (thrust / self.vehicle.mass) * reference_attitude[:, 2],
        }
