"""Replaying launch records in simulation (6.2.3): from the measured launch state, under the logged commands.

Many (plant, record) pairs fly as one batch of the shared rollout, so a whole
finite-difference Jacobian of the replay objective costs one call.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from nausicaa.dynamics.controllers import CommandSchedule
from nausicaa.dynamics.plant import PlantParams
from nausicaa.dynamics.rollout import Faces, rollout
from nausicaa.dynamics.state import wrap_angle
from nausicaa.dynamics.wind import WindField
from nausicaa.flight.records import ThrowRecord

# The physical coordinates of eq. F.16, in state-vector order.
CHANNELS = ("x", "y", "z", "phi", "theta", "psi")
LONGITUDINAL = (0, 2, 4)  # x, z, theta
LATERAL = (1, 3, 5)  # y, phi, psi
NEVER_S = 1e9  # padding time of a command slot that never comes (finite: inf - inf would be NaN)


@dataclass(frozen=True)
class Replay:
    """One record replayed: simulated states at the record's own sample times."""

    record: ThrowRecord
    states: np.ndarray  # (K, 15), NaN where the simulation had ended (numerical failure)

    @property
    def errors(self) -> np.ndarray:
        """(K, 6) sim - flight in x, y, z, phi, theta, psi (eq. F.16); angles wrapped."""
        error = self.states[:, :6] - self.record.states[:, :6]
        error[:, 3:] = wrap_angle(error[:, 3:])
        return error


def replay(
    records: Sequence[ThrowRecord],
    plants: PlantParams | Sequence[PlantParams],
    wind: WindField | Sequence[WindField] | None = None,
    dt: float = 1.0 / 200.0,
) -> list[Replay]:
    """Replay each record with its plant (one plant for all, or one per record)."""
    if not records:
        return []
    plant_list = [plants] * len(records) if isinstance(plants, PlantParams) else list(plants)
    if len(plant_list) != len(records):
        raise ValueError(f"replay: {len(plant_list)} plants for {len(records)} records")
    x0 = np.stack([record.launch for record in records])
    duration = max(record.duration_s for record in records) + dt
    result = rollout(plant_list, x0, logged_commands(records), wind, duration=duration, dt=dt,
                     faces=Faces.unbounded(), record_every=1)
    return [Replay(record, _at_times(result.t, result.states[n], record.t_s)) for n, record in enumerate(records)]


def logged_commands(records: Sequence[ThrowRecord]) -> CommandSchedule:
    """The records' logged commands as one schedule, short rows padded with never-reached times."""
    length = max(1, max(len(r.command_t_s) for r in records))
    times = np.full((len(records), length + 1), NEVER_S)
    commands = np.zeros((len(records), length + 1, 3))
    for n, record in enumerate(records):
        k = len(record.command_t_s)
        times[n, 0] = min(0.0, record.command_t_s[0]) if k else 0.0  # neutral until the first logged command
        times[n, 1 : k + 1] = record.command_t_s
        commands[n, 1 : k + 1] = record.commands
        commands[n, k + 1 :] = record.commands[-1] if k else 0.0
    return CommandSchedule(times, commands)


def _at_times(t: np.ndarray, states: np.ndarray, sample_t: np.ndarray) -> np.ndarray:
    """Linear interpolation of a recorded trajectory (angles unwrapped first) at the record's times."""
    unwrapped = states.copy()
    finite = np.isfinite(unwrapped[:, 0])
    unwrapped[finite, 3:6] = np.unwrap(unwrapped[finite, 3:6], axis=0)
    out = np.column_stack([np.interp(sample_t, t[finite], unwrapped[finite, j], right=np.nan) for j in range(15)])
    out[:, 3:6] = wrap_angle(out[:, 3:6])
    return out
