"""The wind field protocol the simulator samples, and three simple fields.

A wind field is any object with::

    velocity(points, t) -> array of the same shape as points

``points`` are arena-frame positions (x along the mission, y lateral, z up; m)
shaped (N, S, 3): N rollouts by S sample points (the strip centres, then the CG);
``t`` is the time of each rollout, shaped (N,), in seconds since its start. The
result is the air velocity at each point in the arena frame (m/s, z up: a rising
updraft has a positive z component).

When several rollouts share one field object, the simulator calls it once per
RK4 stage with all their points stacked in rollout order (row k is the k-th
rollout using that field), including rollouts that have already terminated. A
field whose parameters differ per rollout can therefore keep per-row arrays.

Optional attribute ``steady_uniform = True`` declares the velocity the same at every
point and time; the simulator then samples it once and holds it (a fast path).
Updraft surrogates (``nausicaa.updraft``) and the virtual arena's truth field
implement the same protocol.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class WindField(Protocol):
    def velocity(self, points: np.ndarray, t: np.ndarray) -> np.ndarray: ...


class StillAir:
    """No air motion anywhere (Table F.15, still-air field)."""

    steady_uniform = True

    def velocity(self, points: np.ndarray, t: np.ndarray) -> np.ndarray:
        return np.zeros_like(np.asarray(points, dtype=float))

    def __repr__(self) -> str:
        return "StillAir()"


class UniformWind:
    """The same air velocity everywhere and always (arena frame, m/s)."""

    steady_uniform = True

    def __init__(self, velocity_mps: tuple[float, float, float] | np.ndarray):
        self.velocity_mps = np.asarray(velocity_mps, dtype=float)
        if self.velocity_mps.shape != (3,):
            raise ValueError(f"UniformWind: velocity_mps must have 3 components; found shape {self.velocity_mps.shape}")

    def velocity(self, points: np.ndarray, t: np.ndarray) -> np.ndarray:
        return np.broadcast_to(self.velocity_mps, np.shape(points)).copy()

    def __repr__(self) -> str:
        return f"UniformWind({self.velocity_mps.tolist()})"


class GaussianUpdraft:
    """A vertical jet with a Gaussian horizontal profile: w = peak exp(-r² / 2 radius²), uniform in height.

    ``centre_xy`` (2,) or (N, 2) and ``peak_mps`` scalar or (N,) broadcast over the rows of
    the points, so one object can describe a different updraft for every rollout.
    """

    steady_uniform = False

    def __init__(self, centre_xy=(4.2, 2.4), peak_mps=1.5, radius_m: float = 0.4):
        self.centre_xy = np.asarray(centre_xy, dtype=float)
        self.peak_mps = np.asarray(peak_mps, dtype=float)
        if radius_m <= 0.0:
            raise ValueError(f"GaussianUpdraft: radius_m must be positive; found {radius_m}")
        self.radius_m = float(radius_m)

    def velocity(self, points: np.ndarray, t: np.ndarray) -> np.ndarray:
        p = np.asarray(points, dtype=float)
        centre = self.centre_xy if self.centre_xy.ndim == 1 else self.centre_xy[:, None, :]
        peak = self.peak_mps if self.peak_mps.ndim == 0 else self.peak_mps[:, None]
        r2 = np.sum((p[..., :2] - centre) ** 2, axis=-1)
        out = np.zeros_like(p)
        out[..., 2] = peak * np.exp(-0.5 * r2 / self.radius_m**2)
        return out

    def __repr__(self) -> str:
        return f"GaussianUpdraft(centre_xy={self.centre_xy.tolist()}, peak_mps={self.peak_mps.tolist()}, radius_m={self.radius_m})"
