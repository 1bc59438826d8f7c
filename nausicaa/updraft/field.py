"""The continuous updraft field the simulator samples: w(x, y, z), sigma(x, y, z), velocity(points, t).

Heights here are arena heights (z up from the floor); the surrogates work in
height above the fan outlet, z_fan = z - outlet_height.

- The parametric part (plume, annular or HAG) is evaluated analytically at every
  point from its parameters, which are tabulated over z_fan on a fine step
  (``PARAM_STEP_M``) from the height interpolant and interpolated linearly.
- The GP residual mean and standard deviation, and the empirical fluctuation
  level sigma_i, are tabulated on regular (x, y, z_fan) lattices and
  interpolated trilinearly; outside a lattice the nearest face value holds.

The loops are compiled with numba: a simulator asks for millions of points per
second (benchmarks/updraft_field.py measures the rate).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from nausicaa.updraft.annular import CENTRE_TOLERANCE_M, DELTA_BOUNDS_M, RING_RADIUS_MAX_M, RingModel
from nausicaa.updraft.height import HeightInterpolant

PARAM_STEP_M = 0.005  # z_fan step of the parameter table; linear interpolation error is negligible at this step


@dataclass(frozen=True)
class Lattice:
    """Values on a regular (x, y, z_fan) lattice: values[i, j, k] at origin + (i, j, k) * step."""

    origin: np.ndarray  # (3,)
    step: np.ndarray  # (3,)
    values: np.ndarray  # (nx, ny, nz), float32

    @classmethod
    def spanning(cls, lo, hi, step) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Origin, step and the node coordinates of a lattice from lo to hi (hi rounded up to a whole step)."""
        lo, hi, step = (np.asarray(v, dtype=float) for v in (lo, hi, step))
        counts = np.maximum(np.ceil((hi - lo) / step - 1e-9).astype(int) + 1, 2)
        axes = tuple(lo[d] + step[d] * np.arange(counts[d]) for d in range(3))
        return lo, step, axes

    def __call__(self, x: np.ndarray, y: np.ndarray, z_fan: np.ndarray) -> np.ndarray:
        out = np.empty(x.shape, dtype=float)
        _trilinear(x.ravel(), y.ravel(), z_fan.ravel(), self.origin, self.step, self.values, out.ravel())
        return out


@dataclass(frozen=True)
class UpdraftField:
    """Mean vertical velocity and fluctuation level of one fan layout and one surrogate.

    Implements the wind-field protocol: ``velocity(points, t)`` with points (..., 3)
    in the arena frame returns (..., 3) = (0, 0, w); t is accepted and unused (the
    surrogates are mean fields).
    """

    steady_uniform = False  # wind-field protocol: varies in space (nausicaa.dynamics.wind)

    centres: np.ndarray  # (F, 2)
    order: int
    outlet_height_m: float
    param_z0: float
    param_dz: float
    param_table: np.ndarray  # (Z, 1 + F * (3 + 2N)): w0, then per fan a0, r_ring, delta, a_1..a_N, b_1..b_N
    sigma_lattice: Lattice  # empirical sigma_i
    residual_mean: Lattice | None = None  # GP mu_res
    residual_std: Lattice | None = None  # GP sigma_res

    def w(self, x, y, z) -> np.ndarray:
        """Mean vertical velocity (m/s, positive up) at arena points, broadcast over x, y, z."""
        x, y, z_fan = self._flat(x, y, z)
        out = np.empty(x.shape, dtype=float)
        _ring_field(x.ravel(), y.ravel(), z_fan.ravel(), self.param_z0, self.param_dz, self.param_table, self.centres, self.order, out.ravel())
        if self.residual_mean is not None:
            out += self.residual_mean(x, y, z_fan)
        return out

    def sigma(self, x, y, z) -> np.ndarray:
        """Fluctuation level (m/s): sigma_i, and for the GP sqrt(sigma_i^2 + sigma_res^2) (eq. 4.21)."""
        x, y, z_fan = self._flat(x, y, z)
        sigma = self.sigma_lattice(x, y, z_fan)
        if self.residual_std is not None:
            sigma = np.sqrt(sigma**2 + self.residual_std(x, y, z_fan) ** 2)
        return sigma

    def velocity(self, points: np.ndarray, t=None) -> np.ndarray:
        points = np.asarray(points, dtype=float)
        out = np.zeros(points.shape, dtype=float)
        out[..., 2] = self.w(points[..., 0], points[..., 1], points[..., 2])
        return out

    def _flat(self, x, y, z):
        x, y, z = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x, y, z)))
        return np.ascontiguousarray(x), np.ascontiguousarray(y), np.ascontiguousarray(z - self.outlet_height_m)


# -- building the parameter table -------------------------------------------------------------


def full_parameters(model: RingModel, thetas: np.ndarray, order: int) -> np.ndarray:
    """Per-plane thetas (K, P) of any family member -> the field's common layout (K, 1 + F * (3 + 2 order))."""
    rows = []
    for theta in np.atleast_2d(thetas):
        p = model.unpack(theta)
        a = np.zeros((model.n_fans, order))
        b = np.zeros((model.n_fans, order))
        a[:, : model.order], b[:, : model.order] = p["a"], p["b"]
        blocks = np.column_stack([p["a0"], p["r_ring"], p["delta"], a, b])
        rows.append(np.concatenate([[float(p["w0"])], blocks.ravel()]))
    return np.asarray(rows)


def clamp_parameters(table: np.ndarray, n_fans: int, order: int) -> np.ndarray:
    """Hold interpolated and extrapolated parameters inside the fit bounds of eq. 4.11."""
    table = table.copy()
    block = 3 + 2 * order
    for f in range(n_fans):
        base = 1 + f * block
        table[:, base] = np.maximum(table[:, base], 0.0)
        table[:, base + 1] = np.clip(table[:, base + 1], 0.0, RING_RADIUS_MAX_M)
        table[:, base + 2] = np.clip(table[:, base + 2], *DELTA_BOUNDS_M)
    return table


def parameter_table(z_planes: np.ndarray, full: np.ndarray, n_fans: int, order: int, z_top: float) -> tuple[float, float, np.ndarray]:
    """(z0, dz, table) from the lowest plane to z_top at PARAM_STEP_M, through the height interpolant."""
    z0 = float(np.min(z_planes))
    z = z0 + PARAM_STEP_M * np.arange(int(np.ceil((max(z_top, z0) - z0) / PARAM_STEP_M)) + 2)
    table = HeightInterpolant(z_planes, full)(z)
    return z0, PARAM_STEP_M, np.ascontiguousarray(clamp_parameters(table, n_fans, order))


# -- compiled loops ---------------------------------------------------------------------------


@numba.njit(cache=True, fastmath=False)
def _ring_field(x, y, z, z0, dz, table, centres, order, out):  # pragma: no cover - compiled
    n_rows = table.shape[0]
    n_fans = centres.shape[0]
    block = 3 + 2 * order
    for i in range(x.size):
        s = (z[i] - z0) / dz
        if s <= 0.0:
            k, frac = 0, 0.0
        elif s >= n_rows - 1:
            k, frac = n_rows - 2, 1.0
        else:
            k = int(s)
            frac = s - k
        lo, hi = table[k], table[k + 1]
        w = lo[0] + frac * (hi[0] - lo[0])
        for f in range(n_fans):
            base = 1 + f * block
            a0 = lo[base] + frac * (hi[base] - lo[base])
            ring = lo[base + 1] + frac * (hi[base + 1] - lo[base + 1])
            delta = lo[base + 2] + frac * (hi[base + 2] - lo[base + 2])
            dx = x[i] - centres[f, 0]
            dy = y[i] - centres[f, 1]
            r = np.sqrt(dx * dx + dy * dy)
            if r >= CENTRE_TOLERANCE_M:
                c, s1 = dx / r, dy / r
            else:
                r, c, s1 = 0.0, 1.0, 0.0
            strength = a0
            cn, sn = c, s1
            for n in range(order):
                an = lo[base + 3 + n] + frac * (hi[base + 3 + n] - lo[base + 3 + n])
                bn = lo[base + 3 + order + n] + frac * (hi[base + 3 + order + n] - lo[base + 3 + order + n])
                strength += an * cn + bn * sn
                cn, sn = cn * c - sn * s1, sn * c + cn * s1
            t = (r - ring) / delta
            w += strength * np.exp(-t * t)
        out[i] = w


@numba.njit(cache=True)
def _axis(value, origin, step, count):  # pragma: no cover - compiled
    s = (value - origin) / step
    if s <= 0.0:
        return 0, 0.0
    if s >= count - 1:
        return count - 2, 1.0
    k = int(s)
    return k, s - k


@numba.njit(cache=True)
def _trilinear(x, y, z, origin, step, values, out):  # pragma: no cover - compiled
    nx, ny, nz = values.shape
    for i in range(x.size):
        ix, fx = _axis(x[i], origin[0], step[0], nx)
        iy, fy = _axis(y[i], origin[1], step[1], ny)
        iz, fz = _axis(z[i], origin[2], step[2], nz)
        c00 = values[ix, iy, iz] * (1 - fx) + values[ix + 1, iy, iz] * fx
        c10 = values[ix, iy + 1, iz] * (1 - fx) + values[ix + 1, iy + 1, iz] * fx
        c01 = values[ix, iy, iz + 1] * (1 - fx) + values[ix + 1, iy, iz + 1] * fx
        c11 = values[ix, iy + 1, iz + 1] * (1 - fx) + values[ix + 1, iy + 1, iz + 1] * fx
        c0 = c00 * (1 - fy) + c10 * fy
        c1 = c01 * (1 - fy) + c11 * fy
        out[i] = c0 * (1 - fz) + c1 * fz
