"""Synthetic surveys and a two-stage project shared by the updraft tests."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import yaml

from nausicaa.updraft.measurements import FanLayout, Grid, Measurements, TimeSeries
from nausicaa.updraft.task import UpdraftFit

def project(tmp_path: Path, source: Path, updraft_params: dict) -> Path:
    """A two-stage project (measurements from `source`, then updraft) with the given updraft params."""
    root = tmp_path / "project"
    (root / "params").mkdir(parents=True)
    outputs = ", ".join(output.name for output in UpdraftFit.outputs)
    (root / "pipeline.yaml").write_text(textwrap.dedent(f"""
        stages:
          measurements:
            task: nausicaa.lab.task:Measurements
            params: params/measurements.yaml
            outputs: [grid.csv, timeseries.csv, layouts.json]
          updraft:
            task: nausicaa.updraft.task:UpdraftFit
            params: params/updraft.yaml
            inputs: {{measurements: measurements}}
            outputs: [{outputs}]
        """))
    (root / "params" / "measurements.yaml").write_text(yaml.safe_dump({"source": str(source)}))
    (root / "params" / "updraft.yaml").write_text(yaml.safe_dump(updraft_params))
    return root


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
