"""Type stubs of the extension module aerobat._aerobat (the classes `aerobat` re-exports)."""

from typing import Any, Literal, Mapping, Sequence, overload

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]
LawName = Literal["dynamic", "quasi-static", "lee", "inertial", "euler", "mellinger", "brescianini"]
Pole = float | Mapping[str, float]

class Vehicle:
    """A quadrotor: mass (kg), inertia (kg m^2, body), four rotors and per-rotor force limits (N)."""

    def __init__(
        self,
        mass: float,
        inertia: ArrayLike,
        layout: Literal["plus", "x"] = "plus",
        arm_length: float = 0.17,
        torque_coefficient: float = 0.016,
        rotor_force_min: float = ...,
        rotor_force_max: float = ...,
    ) -> None: ...
    @staticmethod
    def reference() -> Vehicle:
        """The reference vehicle of docs/conventions.md (0.8 kg, "+" layout, unlimited rotors)."""
    @staticmethod
    def from_rotors(
        mass: float,
        inertia: ArrayLike,
        rotor_positions: ArrayLike,
        torque_factors: ArrayLike,
        rotor_force_min: float = ...,
        rotor_force_max: float = ...,
    ) -> Vehicle:
        """Any four rotors: positions (4, 3) in body coordinates, reaction-torque factors (4,) in m."""
    @property
    def mass(self) -> float: ...
    @property
    def inertia(self) -> Array: ...
    @property
    def rotor_positions(self) -> Array: ...
    @property
    def torque_factors(self) -> Array: ...
    @property
    def allocation_matrix(self) -> Array:
        """A with [f, tau_x, tau_y, tau_z] = A @ F, (4, 4)."""
    @property
    def rotor_force_limits(self) -> tuple[float, float]: ...

class Trajectory:
    """A position trajectory with exact derivatives to order 6."""

    @staticmethod
    def hover(position: ArrayLike) -> Trajectory: ...
    @staticmethod
    def line(start: ArrayLike, end: ArrayLike, duration: float, t_start: float = 0.0) -> Trajectory: ...
    @staticmethod
    def circle(center: ArrayLike, radius: float, speed: float, normal: ArrayLike | None = None) -> Trajectory: ...
    @staticmethod
    def vertical_loop(
        center: ArrayLike | None = None, radius: float = 1.5, centripetal_acceleration: float = 19.62
    ) -> Trajectory: ...
    @staticmethod
    def barrel_roll() -> Trajectory: ...
    @staticmethod
    def figure_eight(center: ArrayLike | None = None, half_width: float = 2.0, period: float = 8.0) -> Trajectory: ...
    @staticmethod
    def paper() -> Trajectory:
        """The paper's section 5 trajectory."""
    @staticmethod
    def min_snap(
        waypoints: ArrayLike,
        durations: ArrayLike | None = None,
        max_speed: float | None = None,
        max_acceleration: float | None = None,
        closed: bool = False,
        start_time: float = 0.0,
    ) -> Trajectory:
        """Minimum snap through waypoints (N, 3)."""
    def position_jet(self, t: float) -> Array:
        """r, r', ..., r^(6) at t, (7, 3)."""
    @property
    def time_span(self) -> tuple[float, float]: ...

class Yaw:
    """A yaw trajectory psi(t) with exact derivatives to order 4."""

    @staticmethod
    def constant(yaw: float) -> Yaw: ...
    @staticmethod
    def rate(yaw_at_zero: float, rate: float) -> Yaw: ...
    @staticmethod
    def sinusoid(mean: float, amplitude: float, angular_frequency: float, phase: float = 0.0) -> Yaw: ...
    @staticmethod
    def rest_to_rest(start_yaw: float, end_yaw: float, start: float, duration: float) -> Yaw: ...
    def jet(self, t: float) -> Array:
        """psi, psi', ..., psi^(4) at t, (5,)."""

class Heading:
    """How the reference heading is chosen around the thrust axis."""

    @staticmethod
    def velocity() -> Heading: ...
    @staticmethod
    def fixed(direction: ArrayLike) -> Heading: ...
    @staticmethod
    def minimal_rotation(initial_direction: ArrayLike | None = None) -> Heading: ...
    @staticmethod
    def yaw(yaw: Yaw) -> Heading: ...

class Sample:
    """One reference sample."""

    @staticmethod
    def from_flat_outputs(
        t: float, position_derivatives: ArrayLike, yaw_derivatives: ArrayLike, gravity: ArrayLike | None = None
    ) -> Sample:
        """(5, 3) with 3 yaw derivatives (a "snap" sample) or (7, 3) with 5 (a "full" one)."""
    @property
    def t(self) -> float: ...
    @property
    def position(self) -> Array: ...
    @property
    def velocity(self) -> Array: ...
    @property
    def acceleration(self) -> Array: ...
    @property
    def position_derivatives(self) -> Array: ...
    @property
    def world_from_reference(self) -> Array: ...
    @property
    def omega_derivatives(self) -> Array: ...
    @property
    def specific_thrust(self) -> Array: ...
    @property
    def order(self) -> Literal["full", "snap"]: ...

class Samples:
    """N reference samples: the fields of Sample with a leading axis of length N."""

    def __len__(self) -> int: ...
    def __getitem__(self, index: int) -> Sample: ...
    @property
    def t(self) -> Array: ...
    @property
    def position(self) -> Array: ...
    @property
    def velocity(self) -> Array: ...
    @property
    def acceleration(self) -> Array: ...
    @property
    def position_derivatives(self) -> Array: ...
    @property
    def world_from_reference(self) -> Array: ...
    @property
    def omega_derivatives(self) -> Array: ...
    @property
    def specific_thrust(self) -> Array: ...

class Reference:
    """A position trajectory with its heading, in gravity `gravity` (default (0, 0, -9.81))."""

    def __init__(
        self, trajectory: Trajectory, heading: Heading | None = None, gravity: ArrayLike | None = None
    ) -> None: ...
    @overload
    def sample(self, t: float, order: Literal["full", "snap"] = "full") -> Sample: ...
    @overload
    def sample(self, t: ArrayLike, order: Literal["full", "snap"] = "full") -> Samples: ...

class Command:
    """One evaluation: thrust (N), body torque (N m), rotor forces (N), diagnostics."""

    @property
    def thrust(self) -> float: ...
    @property
    def torque_body(self) -> Array: ...
    @property
    def rotor_forces(self) -> Array: ...
    @property
    def saturation(self) -> float: ...
    @property
    def diagnostics(self) -> dict[str, Any]: ...

class CommandBatch:
    """N evaluations as arrays."""

    def __len__(self) -> int: ...
    @property
    def thrust(self) -> Array: ...
    @property
    def torque_body(self) -> Array: ...
    @property
    def rotor_forces(self) -> Array: ...
    @property
    def saturation(self) -> Array: ...
    @property
    def diagnostics(self) -> dict[str, Array]: ...

class Controller:
    """A control law designed for a vehicle, with its controller state."""

    def __init__(
        self,
        vehicle: Vehicle,
        law: LawName = "dynamic",
        *,
        position_poles: Sequence[Pole] = ...,
        delta_poles: Sequence[Pole] = ...,
        along_poles: Sequence[Pole] = ...,
        lateral_poles: Sequence[Pole] = ...,
        translation_poles: Sequence[Pole] = ...,
        attitude_poles: Sequence[Pole] = ...,
        estimator: Mapping[str, Any] | None = ...,
    ) -> None: ...
    @property
    def law(self) -> LawName: ...
    @property
    def has_integral_states(self) -> bool: ...
    @property
    def reference_order(self) -> Literal["full", "snap"]: ...
    @property
    def vehicle(self) -> Vehicle: ...
    @property
    def poles(self) -> dict[str, list[float | complex]]: ...
    @property
    def singularity_margin_meaning(self) -> str: ...
    @property
    def integral_state(self) -> dict[str, Any] | None: ...
    def evaluate(self, t: float, state: ArrayLike, sample: Sample) -> Command:
        """The command at t for a 13- or 18-entry state; the first call starts the controller state."""
    def advance(self, h: float) -> None:
        """The exact zero-order-hold update of the controller state over h with the last command held."""
    def reset(self) -> None: ...
    def evaluate_batch(self, t: float | ArrayLike, states: ArrayLike, samples: Samples | Sample) -> CommandBatch:
        """N lanes at once, in parallel without the GIL; each lane has its own controller state.

        Every lane is evaluated; if any fails, the one with the lowest index raises (its ``index``
        attribute), and a failed lane has no command for ``advance_batch`` to hold."""
    def advance_batch(self, h: float) -> None: ...
    def reset_batch(self) -> None: ...
