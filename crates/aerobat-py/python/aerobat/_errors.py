"""The exceptions aerobat raises. Every one is an ``AerobatError``; those caused by a bad
argument are also ``ValueError``. The message is the Rust library's; the attributes carry its
typed fields (``key`` of a scenario or option error, ``margin`` of a singular configuration)."""


class AerobatError(Exception):
    """Base class of every aerobat exception."""


class InputError(AerobatError, ValueError):
    """An argument has the wrong shape, a NaN or infinite entry, or an unknown option.

    ``key`` names the option or argument when there is one (else ``None``)."""

    key = None


class ScenarioError(AerobatError, ValueError):
    """A scenario cannot be loaded or composed; ``key`` is the key path (e.g.
    ``"controller.position_poles"``) when the error has one."""

    key = None


class PlanError(AerobatError, ValueError):
    """A trajectory, heading or vehicle cannot be built from its parameters."""


class ReferenceError(AerobatError):
    """A reference cannot be sampled at a time (free fall, undefined heading); ``t`` is the time
    and ``margin`` the distance to the singular set, where known."""

    t = None
    margin = None


class ControlError(AerobatError):
    """A controller could not produce a command. ``index`` is the lane of a batch evaluation."""

    index = None


class SingularConfigurationError(ControlError):
    """The state is on (or within the threshold of) a singular set of the law: ``singularity``
    names it (``"free-fall"``, ``"antipodal-thrust"``, ...) and ``margin`` is the distance in the
    law's own measure."""

    singularity = None
    margin = None


class SimulationError(AerobatError):
    """A run could not start (a flight that fails on the way is a ``Flight.failure``)."""
