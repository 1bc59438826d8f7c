"""Stationary random velocity fluctuations in space and time, by random Fourier modes.

A sum of M cosines with random wavevectors, frequencies and phases is a
zero-mean process whose covariance is the characteristic function of the
sampling distributions (Shinozuka's spectral method). Drawing wavevectors from
N(0, 1/ell^2) and frequencies from N(0, 1/tau^2) gives, as M grows, a
unit-variance field with Gaussian correlation exp(-d^2 / 2 ell^2) in space and
exp(-dt^2 / 2 tau^2) in time. It can be evaluated at any points and times, in
any order, without state: the twin's world is a pure function of (p, t), so a
batched simulator, an anemometer and a replay all see the same air.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import BaseModel, ConfigDict, Field


class ModeSpectrum(BaseModel):
    """How a fluctuating component is correlated: length and time scales, mode count."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    length_scale_m: float = Field(0.35, gt=0.0, description="spatial correlation length ell")
    correlation_time_s: float = Field(0.6, gt=0.0, description="correlation time tau")
    n_modes: int = Field(32, ge=4, le=1024, description="cosines per component; more is closer to Gaussian")


class RandomModes:
    """Unit-variance fluctuations n(p, t) with `components` independent channels.

    ``__call__(points, t)`` takes points (..., 3) and times broadcastable to
    points.shape[:-1], and returns (..., components).
    """

    def __init__(self, spectrum: ModeSpectrum, seed: int, components: int = 3):
        rng = np.random.default_rng(seed)
        shape = (components, spectrum.n_modes)
        # Stack [k_x, k_y, k_z, -omega] so one matrix product gives every phase.
        wavevectors = rng.normal(0.0, 1.0 / spectrum.length_scale_m, size=shape + (3,))
        frequencies = rng.normal(0.0, 1.0 / spectrum.correlation_time_s, size=shape + (1,))
        self._matrix = np.ascontiguousarray(np.concatenate([wavevectors, -frequencies], axis=-1).reshape(-1, 4))  # (C*M, 4)
        self._phase = rng.uniform(0.0, 2.0 * np.pi, size=components * spectrum.n_modes)
        self._components = components
        self._n_modes = spectrum.n_modes

    def __call__(self, points: np.ndarray, t: np.ndarray | float) -> np.ndarray:
        points = np.asarray(points, dtype=float)
        lead = points.shape[:-1]
        times = broadcast_times(t, lead)
        flat = np.ascontiguousarray(points.reshape(-1, 3))
        out = np.empty((flat.shape[0], self._components))
        _mode_sums(flat, np.ascontiguousarray(times.reshape(-1)), self._matrix, self._phase, self._n_modes, out)
        return (np.sqrt(2.0 / self._n_modes) * out).reshape(lead + (self._components,))


def broadcast_times(t: np.ndarray | float, lead: tuple[int, ...]) -> np.ndarray:
    """Times shaped like the leading dimensions of the points: (N,) with (N, S, 3) means one time per row."""
    times = np.asarray(t, dtype=float)
    if times.ndim > len(lead) or times.shape != lead[: times.ndim]:
        raise ValueError(f"times of shape {times.shape} do not match points of leading shape {lead}")
    return np.broadcast_to(times.reshape(times.shape + (1,) * (len(lead) - times.ndim)), lead)


@njit(cache=True)
def _mode_sums(points, times, matrix, phase, n_modes, out):
    """out[p, c] = sum over the modes of component c of cos(k . x_p - omega t_p + phase)."""
    for p in range(points.shape[0]):
        x, y, z, t = points[p, 0], points[p, 1], points[p, 2], times[p]
        for c in range(out.shape[1]):
            total = 0.0
            for m in range(c * n_modes, (c + 1) * n_modes):
                total += np.cos(matrix[m, 0] * x + matrix[m, 1] * y + matrix[m, 2] * z + matrix[m, 3] * t + phase[m])
            out[p, c] = total
