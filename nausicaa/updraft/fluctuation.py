"""The fluctuation field sigma(x, y, z_fan) (thesis eq. 4.3, Appendix D.1).

Per plane and per fan, an empirical radial profile sigma_f(r) is the mean
fluctuation level of the points in each annulus about that fan (points belong to
their nearest fan, eq. 4.2): a step function of r, constant over each annulus
(the "annular regions" of Fig. 4.9) and flat beyond the last. The field at a point blends the fans' profiles
by inverse distance,

    sigma = sum_f w_f sigma_f(r_f),  w_f = (r_f + eps)^-p / sum_g (r_g + eps)^-p.

The per-point levels come from the point time series (the sample standard
deviation of each record) or, when the survey already carries sigma per point
(the thesis grids do), from those values. A fan with no point in some annulus
takes the nearest filled annulus of its own profile; a fan with no point at all
on a plane takes the profile pooled over all fans; a plane with no record takes
the profile of the nearest plane in height that has records.
"""

from __future__ import annotations

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from nausicaa.updraft.measurements import Measurements


class FluctuationSettings(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    annulus_width_m: float = Field(0.3, gt=0.0, description="radial bin width of the empirical profiles")
    idw_power: float = Field(2.0, gt=0.0, description="p of eq. 4.3")
    idw_epsilon_m: float = Field(0.05, gt=0.0, description="epsilon of eq. 4.3")
    floor_mps: float = Field(0.01, gt=0.0, description="the smallest fluctuation level the field returns")


class FluctuationProfiles(BaseModel):
    """sigma_f(r) at annulus centres r_j = j * width, per plane and fan: sigma_mps[k][f][j]."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    source: str  # "grid sigma_mps" or "point time series"
    z_fan_m: tuple[float, ...]
    centres: tuple[tuple[float, float], ...]
    annulus_width_m: float
    sigma_mps: tuple[tuple[tuple[float, ...], ...], ...]
    borrowed_planes: dict[str, str] = {}  # plane without records -> plane whose profile it uses

    def table(self) -> np.ndarray:
        return np.asarray(self.sigma_mps, dtype=float)

    @property
    def radii(self) -> np.ndarray:
        return self.annulus_width_m * np.arange(self.table().shape[-1])


def nearest_fan(xy: np.ndarray, centres: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Index of the nearest fan and the distance to it (eq. 4.2)."""
    distance = np.hypot(*(np.asarray(xy, float)[:, None, :] - np.asarray(centres, float)[None, :, :]).transpose(2, 0, 1))
    nearest = np.argmin(distance, axis=1)
    return nearest, distance[np.arange(len(nearest)), nearest]


def radial_profiles(xy: np.ndarray, sigma: np.ndarray, centres: np.ndarray, width: float, n_annuli: int) -> np.ndarray:
    """(F, n_annuli) mean sigma per annulus about each point's nearest fan, gaps filled."""
    fan, r = nearest_fan(xy, centres)
    annulus = np.minimum(np.round(r / width).astype(int), n_annuli - 1)
    pooled = _binned_mean(annulus, sigma, n_annuli)
    profiles = []
    for f in range(len(centres)):
        own = _binned_mean(annulus[fan == f], sigma[fan == f], n_annuli)
        profiles.append(_fill_gaps(own) if np.isfinite(own).any() else _fill_gaps(pooled))
    return np.asarray(profiles)


def _binned_mean(index: np.ndarray, values: np.ndarray, n: int) -> np.ndarray:
    total = np.bincount(index, weights=values, minlength=n)
    count = np.bincount(index, minlength=n)
    return np.divide(total, count, out=np.full(n, np.nan), where=count > 0)


def _fill_gaps(profile: np.ndarray) -> np.ndarray:
    """Empty annuli take the value of the nearest filled one (ties: the inner one)."""
    filled = np.flatnonzero(np.isfinite(profile))
    nearest = filled[np.argmin(np.abs(np.arange(len(profile))[:, None] - filled[None, :]), axis=1)]
    return profile[nearest]


def record_sigma(measurements: Measurements, layout: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(plane, z_fan, xy, sigma) of each point record with two or more samples: the sample standard deviation of w."""
    series = measurements.timeseries.where(measurements.timeseries.layout == layout)
    records: dict[tuple, list[int]] = {}
    for index, key in enumerate(zip(series.plane.tolist(), series.x_m.tolist(), series.y_m.tolist())):
        records.setdefault(key, []).append(index)
    records = {key: rows for key, rows in records.items() if len(rows) > 1}
    first = np.array([rows[0] for rows in records.values()], dtype=int)
    sigma = np.array([np.std(series.w_mps[rows], ddof=1) for rows in records.values()])
    return series.plane[first], series.z_fan_m[first], np.column_stack([series.x_m[first], series.y_m[first]]), sigma


def build_profiles(measurements: Measurements, layout: str, settings: FluctuationSettings) -> FluctuationProfiles:
    """Radial profiles per plane of one layout, from its time series if it has any, else from grid sigma."""
    grid = measurements.grid.where(measurements.grid.layout == layout)
    centres = measurements.layouts[layout].centres
    planes = measurements.planes(layout)
    width = settings.annulus_width_m
    extent = float(np.max(nearest_fan(grid.xy, centres)[1]))
    n_annuli = int(np.round(extent / width)) + 1
    if np.any(measurements.timeseries.layout == layout):
        plane_of, z_of, xy, sigma = record_sigma(measurements, layout)
        source = "point time series"
    else:
        plane_of, z_of, xy, sigma = grid.plane, grid.z_fan_m, grid.xy, grid.sigma_mps
        source = "grid sigma_mps"
    recorded = {name: z for name, z in zip(plane_of.tolist(), z_of.tolist())}
    if not recorded:
        raise ValueError(f"layout {layout!r}: no point record has two or more samples to estimate a fluctuation level")
    tables, borrowed = [], {}
    for name, z in planes:
        source_plane = name if name in recorded else min(recorded, key=lambda other: abs(recorded[other] - z))
        if source_plane != name:
            borrowed[name] = source_plane
        rows = plane_of == source_plane
        tables.append(radial_profiles(xy[rows], sigma[rows], centres, width, n_annuli))
    return FluctuationProfiles(
        source=source,
        z_fan_m=tuple(z for _, z in planes),
        centres=tuple(map(tuple, centres.tolist())),
        annulus_width_m=width,
        sigma_mps=tuple(tuple(tuple(row) for row in table.tolist()) for table in tables),
        borrowed_planes=borrowed,
    )


def blend(xy: np.ndarray, profiles: np.ndarray, centres: np.ndarray, width: float, settings: FluctuationSettings) -> np.ndarray:
    """Eq. 4.3 at points of one height: profiles (F, n_annuli) -> sigma (M,)."""
    offset = np.asarray(xy, float)[:, None, :] - np.asarray(centres, float)[None, :, :]
    r = np.hypot(offset[..., 0], offset[..., 1])  # (M, F)
    annulus = np.minimum(np.round(r / width).astype(int), profiles.shape[-1] - 1)
    per_fan = profiles[np.arange(len(centres))[None, :], annulus]
    weight = (r + settings.idw_epsilon_m) ** (-settings.idw_power)
    return np.maximum(np.sum(weight * per_fan, axis=1) / np.sum(weight, axis=1), settings.floor_mps)


def assign_sigma(measurements: Measurements, layout: str, profiles: FluctuationProfiles, settings: FluctuationSettings) -> np.ndarray:
    """sigma_i for every grid point of a layout: as given where given, else eq. 4.3 from the profiles."""
    grid = measurements.grid.where(measurements.grid.layout == layout)
    sigma = grid.sigma_mps.copy()
    missing = ~np.isfinite(sigma)
    if missing.any():
        table = profiles.table()
        centres = np.asarray(profiles.centres)
        for k, z in enumerate(profiles.z_fan_m):
            rows = missing & np.isclose(grid.z_fan_m, z)
            sigma[rows] = blend(grid.xy[rows], table[k], centres, profiles.annulus_width_m, settings)
    return sigma
