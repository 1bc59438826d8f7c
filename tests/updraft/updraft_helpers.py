"""Synthetic surveys and fit settings shared by the updraft tests."""

from __future__ import annotations

import numpy as np

from nausicaa.updraft.fit import FitConfig, GPSearch, ParametricSearch
from nausicaa.updraft.measurements import FanLayout, Grid, Measurements, TimeSeries
from nausicaa.updraft.reference import THESIS_CHOICES

# The thesis' own choices (section 4.3, reference.THESIS_CHOICES), per layout, with few starts:
# Table 4.1 was produced with these, so the acceptance test fits with them (the stage searches).
THESIS_SETTINGS = {
    layout: FitConfig(
        search=ParametricSearch(
            losses=(choice["loss"],),
            f_scales=tuple(sorted(set(choice["f_scale"]))),
            fan_groups={"four": ((0, 2), (1, 3))},
            gammas=(choice["gamma"],),
            search_starts=2,
            n_starts=6,
        ),
        gp=GPSearch(kernels=(choice["kernel"],), alpha_scales=(choice["alpha_scale"],), cv_folds=1, n_starts=2, max_iter=100, lpo_max_iter=5),
    )
    for layout, choice in THESIS_CHOICES.items()
}


def ring_plane(xy: np.ndarray, centre=(4.2, 2.4), a0=4.0, r_ring=0.35, delta=0.25, a1=0.8, b1=-0.5, w0=0.05) -> np.ndarray:
    """A harmonic annular field of one fan, the shape the surrogates are built for."""
    dx, dy = xy[:, 0] - centre[0], xy[:, 1] - centre[1]
    r = np.hypot(dx, dy)
    theta = np.arctan2(dy, dx)
    return w0 + (a0 + a1 * np.cos(theta) + b1 * np.sin(theta)) * np.exp(-(((r - r_ring) / delta) ** 2))


def synthetic_survey(planes=(0.2, 0.5, 1.0, 1.6), sigma=0.1, seed=0, step=0.4) -> Measurements:
    """A single-fan survey of a known annular field whose ring weakens and spreads with height."""
    rng = np.random.default_rng(seed)
    xs, ys = np.arange(2.6, 5.81, step), np.arange(0.8, 4.01, step)
    xy = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    columns = {name: [] for name in Grid.columns}
    for z in planes:
        w = ring_plane(xy, a0=4.0 / (1 + z), r_ring=0.3 + 0.1 * z, delta=0.2 + 0.15 * z)
        columns["layout"] += ["single"] * len(xy)
        columns["plane"] += [f"z{round(z * 100):03d}"] * len(xy)
        columns["z_fan_m"] += [z] * len(xy)
        columns["x_m"] += xy[:, 0].tolist()
        columns["y_m"] += xy[:, 1].tolist()
        columns["w_mean_mps"] += (w + rng.normal(0, sigma, len(xy))).tolist()
        columns["sigma_mps"] += [sigma] * len(xy)
    grid = Grid(**{name: np.asarray(values) for name, values in columns.items()})
    layouts = {"single": FanLayout(fans=((4.2, 2.4),), outlet_height_m=0.33)}
    return Measurements(grid=grid, timeseries=TimeSeries.empty(), layouts=layouts)
