"""aerobat from Python: the moving-frame quadrotor tracking controllers of Konz & Rudolph (and
the baselines), references, vehicles and whole simulated flights, with numpy arrays in and out.

SI units and the conventions of aerobat's docs/conventions.md: world z up, gravity
(0, 0, -9.81) m/s^2, ``world_from_body`` R with the body axes as columns, ``omega_body`` in body
coordinates, quaternions (w, x, y, z). A rigid-body state is a flat array of 13 entries
(position, velocity, quaternion, omega_body) or 18 (a row-major rotation matrix instead of the
quaternion); :func:`state` builds one.

    >>> import aerobat
    >>> flight = aerobat.fly("paper")
    >>> flight.summary["status"]
    'completed'

``aerobat.rotorpy.MovingFrameController`` flies the laws inside RotorPy's simulator;
:func:`campaign` shards a Monte Carlo campaign over any ``concurrent.futures.Executor``.
"""

import numpy as _np

from ._aerobat import (
    Command,
    CommandBatch,
    Controller,
    Heading,
    Reference,
    Sample,
    Samples,
    Trajectory,
    Vehicle,
    Yaw,
    __version__,
)
from ._flight import Campaign, Flight, campaign, fly
from ._errors import (
    AerobatError,
    ControlError,
    InputError,
    PlanError,
    ReferenceError,
    ScenarioError,
    SimulationError,
    SingularConfigurationError,
)

__all__ = [
    "AerobatError",
    "Campaign",
    "Flight",
    "campaign",
    "fly",
    "Command",
    "CommandBatch",
    "ControlError",
    "Controller",
    "Heading",
    "InputError",
    "PlanError",
    "Reference",
    "ReferenceError",
    "Sample",
    "Samples",
    "ScenarioError",
    "SimulationError",
    "SingularConfigurationError",
    "Trajectory",
    "Vehicle",
    "Yaw",
    "__version__",
    "state",
]


def state(position, velocity=(0.0, 0.0, 0.0), attitude=None, omega_body=(0.0, 0.0, 0.0)):
    """A rigid-body state as the 18-entry array the controllers take.

    ``attitude`` is ``world_from_body``: a (3, 3) rotation matrix, a unit quaternion
    (w, x, y, z), or None for level flight along +x.
    """
    if attitude is None:
        rotation = _np.eye(3)
    else:
        attitude = _np.asarray(attitude, dtype=float)
        if attitude.shape == (3, 3):
            rotation = attitude
        elif attitude.shape == (4,):
            w, x, y, z = attitude / _np.linalg.norm(attitude)
            rotation = _np.array(
                [
                    [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                    [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                    [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
                ]
            )
        else:
            raise InputError(
                f"attitude: expected a (3, 3) matrix or a quaternion (w, x, y, z), got shape {attitude.shape}"
            )
    parts = [
        _np.asarray(position, dtype=float).reshape(3),
        _np.asarray(velocity, dtype=float).reshape(3),
        rotation.reshape(9),
        _np.asarray(omega_body, dtype=float).reshape(3),
    ]
    return _np.concatenate(parts)
