"""Error metrics of a fitted mean field (thesis eqs. 4.4-4.6).

With e_i = w_model - w_measured at the points of one plane,

    SAE   = sum_i |e_i|
    WRMSE = sqrt( sum_i (e_i / sigma_i)^2 / sum_i (1 / sigma_i)^2 )

so WRMSE is the root-mean-square error weighted by 1 / sigma_i^2 and stays in m/s.
Totals pool every point of every plane (a sum for SAE, a pooled weighted mean
for WRMSE), not an average of the per-plane figures.
"""

from __future__ import annotations

import numpy as np


def sae(error: np.ndarray) -> float:
    return float(np.sum(np.abs(error)))


def wrmse(error: np.ndarray, sigma: np.ndarray) -> float:
    weight = 1.0 / np.asarray(sigma, dtype=float) ** 2
    return float(np.sqrt(np.sum(weight * np.asarray(error) ** 2) / np.sum(weight)))


def per_plane(error: np.ndarray, sigma: np.ndarray, plane: np.ndarray) -> dict[str, dict[str, float]]:
    """{plane: {"sae", "wrmse"}} for each plane label, plus "total" over all points."""
    table = {
        name: {"sae": sae(error[plane == name]), "wrmse": wrmse(error[plane == name], sigma[plane == name])}
        for name in dict.fromkeys(plane.tolist())
    }
    table["total"] = {"sae": sae(error), "wrmse": wrmse(error, sigma)}
    return table
