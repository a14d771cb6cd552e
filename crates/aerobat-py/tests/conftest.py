"""Shared fixtures of the aerobat Python tests."""

import numpy as np
import pytest

import aerobat


@pytest.fixture
def vehicle():
    return aerobat.Vehicle.reference()


@pytest.fixture
def paper_reference():
    return aerobat.Reference(aerobat.Trajectory.paper(), aerobat.Heading.velocity())


def on_reference(sample, offset=(0.0, 0.0, 0.0)):
    """The 18-entry state on the reference sample, displaced by `offset` (m)."""
    return aerobat.state(
        np.asarray(sample.position) + np.asarray(offset),
        sample.velocity,
        sample.world_from_reference,
        sample.omega_derivatives[0],
    )
