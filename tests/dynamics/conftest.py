"""Fixtures for the dynamics tests: the as-built plant (the thesis data fixture is in tests/conftest.py)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from nausicaa.airframe import plant_from_params
from nausicaa.dynamics import EffectParams, EffectTerm, PlantParams, register_effect, state_vector

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def plant() -> PlantParams:
    """The as-built glider (params/airframe.yaml) with the Tables F.9–F.12 calibration."""
    return plant_from_params(REPO / "params" / "airframe.yaml")


@pytest.fixture
def launch_state() -> np.ndarray:
    """A level launch in the middle of the launch gate at 6 m/s."""
    return state_vector(x=1.3, y=2.0, z=1.5, u=6.0, w=0.3)


# Effect types registered from outside the package, as the virtual arena will register its own.


@register_effect
class PitchMomentBias(EffectTerm):
    name = "test_pitch_moment_bias"
    description = "test only: a constant pitching moment"

    class Params(EffectParams):
        newton_metres: float

    def loads(self, p, air):
        out = np.zeros((air.t.shape[0], 6))
        out[:, 4] = p.newton_metres
        return out


@register_effect
class BlowUpAfter(EffectTerm):
    name = "test_blow_up_after"
    description = "test only: an absurd force from time t on, to force a numerical failure"

    class Params(EffectParams):
        t: float

    def loads(self, p, air):
        out = np.zeros((air.t.shape[0], 6))
        out[:, 2] = np.where(air.t >= p.t, 1e30, 0.0)
        return out
