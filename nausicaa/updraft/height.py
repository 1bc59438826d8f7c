"""Per-plane values as a continuous function of height (end of thesis section 4.3.2).

Between the planes a shape-preserving PCHIP runs through every plane. Near and
above the top plane it is blended, with a smooth step from the second-highest
plane to the highest, into a separate PCHIP through the top three planes only,
which also carries the extrapolation upwards. Below the lowest plane the values
are held at the lowest plane's, away from the unsteady flow near the outlet.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import PchipInterpolator

UPPER_PLANES = 3


class HeightInterpolant:
    """values (K, ...) at heights z (K,) -> values at any heights (..., as values[0].shape)."""

    def __init__(self, z: np.ndarray, values: np.ndarray):
        z = np.asarray(z, dtype=float)
        values = np.asarray(values, dtype=float)
        order = np.argsort(z)
        self.z, self.values = z[order], values[order]
        if len(self.z) != len(self.values):
            raise ValueError(f"{len(self.z)} heights for {len(self.values)} planes of values")
        if len(self.z) > 1 and np.any(np.diff(self.z) <= 0.0):
            raise ValueError(f"plane heights must be distinct; found {self.z.tolist()}")
        self._all = PchipInterpolator(self.z, self.values, axis=0, extrapolate=True) if len(self.z) > 1 else None
        upper = slice(-UPPER_PLANES, None)
        self._upper = (
            PchipInterpolator(self.z[upper], self.values[upper], axis=0, extrapolate=True)
            if len(self.z) > UPPER_PLANES
            else self._all
        )

    def upper_weight(self, z: np.ndarray) -> np.ndarray:
        """0 at and below the second-highest plane, 1 at and above the highest, smooth between."""
        if len(self.z) <= UPPER_PLANES:
            return np.zeros_like(z)
        s = np.clip((z - self.z[-2]) / (self.z[-1] - self.z[-2]), 0.0, 1.0)
        return s * s * (3.0 - 2.0 * s)

    def __call__(self, z: np.ndarray | float) -> np.ndarray:
        z = np.asarray(z, dtype=float)
        if self._all is None:
            return np.broadcast_to(self.values[0], z.shape + self.values.shape[1:]).copy()
        held = np.maximum(z, self.z[0])
        weight = self.upper_weight(held).reshape(held.shape + (1,) * (self.values.ndim - 1))
        return (1.0 - weight) * self._all(held) + weight * self._upper(held)
