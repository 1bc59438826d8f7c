"""Controllers the simulator evaluates at the command rate on the delayed state.

The protocol is one method::

    command(t, x_hat) -> u

``t`` (M,) is each rollout's time (s since its start), ``x_hat`` (M, 15) its state as
the controller sees it — the true state ``state_delay_s`` ago (state-feedback delay,
linearly interpolated between integration steps). The result ``u`` (M, 3) is the raw
normalised command [aileron, elevator, rudder]; the simulator then saturates it to
[-1, 1] and rounds it to the plant's command lattice (eq. B.16), so controllers never
quantise themselves. As with wind fields, one controller object shared by several
rollouts is called with all their rows stacked in rollout order (terminated rollouts
included; their output is ignored), so a controller may keep per-row arrays.

A controller may keep internal state between calls: the governor, for instance,
will switch its active law every 0.10 s (every fifth 50 Hz call) inside ``command``.

Provided here:

- :class:`NeutralCommand` and :class:`ConstantCommand`;
- :class:`CommandSchedule`: a logged command sequence held between samples (replay, open loop);
- :class:`AffineFeedback`: the time-varying affine law ν = ν_ref(t) − K(t) (x̂ − x_ref(t))
  of the manoeuvre primitives, with its knots interpolated linearly in time.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from nausicaa.dynamics.state import N_STATES, state_difference


@runtime_checkable
class Controller(Protocol):
    def command(self, t: np.ndarray, x_hat: np.ndarray) -> np.ndarray: ...


class NeutralCommand:
    """All commands zero."""

    def command(self, t: np.ndarray, x_hat: np.ndarray) -> np.ndarray:
        return np.zeros((np.shape(t)[0], 3))


class ConstantCommand:
    """A fixed command, (3,) for every row or (M, 3) per row."""

    def __init__(self, command):
        self.value = np.asarray(command, dtype=float)
        if self.value.shape[-1:] != (3,):
            raise ValueError(f"ConstantCommand: expected 3 components per command; found shape {self.value.shape}")

    def command(self, t: np.ndarray, x_hat: np.ndarray) -> np.ndarray:
        return np.broadcast_to(self.value, (np.shape(t)[0], 3)).copy()


class CommandSchedule:
    """A logged command sequence, zero-order held: the command in force at t is the last one logged at or before t.

    ``times`` (K,) ascending, shared by every row, or (M, K) per row (pad short rows with +inf);
    ``commands`` (K, 3) or (M, K, 3). Before the first sample the first command holds.
    """

    def __init__(self, times, commands):
        self.times = np.asarray(times, dtype=float)
        self.commands = np.asarray(commands, dtype=float)
        if self.commands.shape[-1] != 3 or self.commands.shape[-2] != self.times.shape[-1]:
            raise ValueError(
                f"CommandSchedule: commands must be (..., K, 3) with K = len(times) = {self.times.shape[-1]}; "
                f"found {self.commands.shape}"
            )
        if np.any(np.diff(self.times, axis=-1) < 0):
            raise ValueError("CommandSchedule: times must be ascending")

    def command(self, t: np.ndarray, x_hat: np.ndarray) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        times = np.broadcast_to(self.times, (t.shape[0], self.times.shape[-1]))
        index = np.clip(np.sum(times <= t[:, None] + 1e-9, axis=1) - 1, 0, None)
        commands = np.broadcast_to(self.commands, (t.shape[0], *self.commands.shape[-2:]))
        return commands[np.arange(t.shape[0]), index]


class AffineFeedback:
    """ν = ν_ref(t) − K(t) (x̂ − x_ref(t)), knots linearly interpolated and held beyond the ends.

    ``times`` (K,) knot times relative to ``start_time`` (scalar or (M,)); ``nu_ref`` (K, 3) or
    (M, K, 3); ``x_ref`` (K, 15) or (M, K, 15); ``gains`` (K, 3, 15) or (M, K, 3, 15). Euler-angle
    differences are wrapped to [-π, π).
    """

    def __init__(self, times, nu_ref, x_ref, gains, start_time=0.0):
        self.times = np.asarray(times, dtype=float)
        self.nu_ref = np.asarray(nu_ref, dtype=float)
        self.x_ref = np.asarray(x_ref, dtype=float)
        self.gains = np.asarray(gains, dtype=float)
        self.start_time = np.asarray(start_time, dtype=float)
        k = self.times.shape[0]
        expected = {"nu_ref": (k, 3), "x_ref": (k, N_STATES), "gains": (k, 3, N_STATES)}
        for name, shape in expected.items():
            actual = getattr(self, name).shape
            if actual[-len(shape):] != shape or len(actual) > len(shape) + 1:
                raise ValueError(f"AffineFeedback: {name} must be {shape} or (M, *{shape}); found {actual}")
        if self.times.ndim != 1 or np.any(np.diff(self.times) <= 0):
            raise ValueError("AffineFeedback: times must be a strictly ascending 1-D array")

    def command(self, t: np.ndarray, x_hat: np.ndarray) -> np.ndarray:
        t = np.asarray(t, dtype=float) - self.start_time
        lower, weight = _bracket(self.times, t)
        nu_ref = _interpolate(self.nu_ref, 2, lower, weight)
        x_ref = _interpolate(self.x_ref, 2, lower, weight)
        gains = _interpolate(self.gains, 3, lower, weight)
        return nu_ref - np.einsum("mij,mj->mi", gains, state_difference(x_hat, x_ref))


def _bracket(times: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lower knot index and interpolation weight of each t, clamped to the knot range."""
    if times.shape[0] == 1:
        return np.zeros(t.shape, dtype=int), np.zeros(t.shape)
    lower = np.clip(np.searchsorted(times, t, side="right") - 1, 0, times.shape[0] - 2)
    weight = np.clip((t - times[lower]) / (times[lower + 1] - times[lower]), 0.0, 1.0)
    return lower, weight


def _interpolate(values: np.ndarray, knot_ndim: int, lower: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """values (K, ...) shared by every row, or (M, K, ...) per row, at each row's (lower, weight)."""
    upper = np.minimum(lower + 1, values.shape[-knot_ndim] - 1)
    if values.ndim > knot_ndim:
        rows = np.arange(lower.shape[0])
        a, b = values[rows, lower], values[rows, upper]
    else:
        a, b = values[lower], values[upper]
    return a + weight.reshape((-1,) + (1,) * (a.ndim - 1)) * (b - a)
