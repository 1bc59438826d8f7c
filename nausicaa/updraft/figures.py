"""Figures of the updraft stage: maps per plane, per-height errors (Figs 4.11-4.12), the fluctuation map."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from scipy.spatial import cKDTree

from nausicaa.updraft.fit import MODELS, LayoutFit

MODEL_LABELS = {
    "measured": "measured",
    "plume": "Gaussian plume",
    "annular": "annular Gaussian",
    "harmonic": "harmonic annular",
    "gp": "residual annular GP",
}
MODEL_COLOURS = {"plume": "#9e9e9e", "annular": "#4c72b0", "harmonic": "#dd8452", "gp": "#55a868"}


def _plane_map(axis, data, values, plane, norm, cmap="viridis"):
    rows = data.rows(plane)
    return axis.tripcolor(data.xy[rows, 0], data.xy[rows, 1], values[rows], shading="gouraud", norm=norm, cmap=cmap)


def fitted_plane(fit: LayoutFit, model: str, k: int, xy: np.ndarray) -> np.ndarray:
    """A model's mean w at points of plane k (the GP adds its residual mean to the harmonic model)."""
    base = "harmonic" if model == "gp" else model
    _, thetas = fit.parametric[base]
    w = fit.ring_model(base).evaluate(thetas[k], xy)
    if model == "gp":
        z = np.full(len(xy), fit.data.planes[k][1])
        w = w + fit.gp_residual(xy, z)
    return w


def maps_figure(fits: dict[str, LayoutFit], step_m: float = 0.05):
    """Measured and fitted mean w on every plane: per layout, one row per source, one column per plane."""
    sources = ["measured", *MODELS]
    n_rows = len(sources) * len(fits)
    n_cols = max(len(fit.data.planes) for fit in fits.values())
    figure, axes = plt.subplots(n_rows, n_cols, figsize=(2.0 * n_cols + 1.0, 1.45 * n_rows), squeeze=False, sharex=True, sharey=True)
    row = 0
    for name, fit in fits.items():
        data = fit.data
        norm = plt.Normalize(min(0.0, data.w.min()), data.w.max())
        xs = np.arange(data.xy[:, 0].min(), data.xy[:, 0].max() + step_m / 2, step_m)
        ys = np.arange(data.xy[:, 1].min(), data.xy[:, 1].max() + step_m / 2, step_m)
        fine = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
        for source in sources:
            for col in range(n_cols):
                axis = axes[row, col]
                axis.set_aspect("equal")
                if col >= len(data.planes):
                    axis.axis("off")
                    continue
                plane, z = data.planes[col]
                if source == "measured":
                    image = _plane_map(axis, data, data.w, plane, norm)
                else:
                    values = fitted_plane(fit, source, col, fine).reshape(len(ys), len(xs))
                    image = axis.pcolormesh(xs, ys, values, norm=norm, cmap="viridis", shading="nearest", rasterized=True)
                axis.plot(data.centres[:, 0], data.centres[:, 1], "w+", markersize=4)
                if row % len(sources) == 0:
                    axis.set_title(f"{name}: z_fan {z:.2f} m", fontsize=7)
                if col == 0:
                    axis.set_ylabel(MODEL_LABELS[source], fontsize=7)
                axis.tick_params(labelsize=5)
            row += 1
        figure.colorbar(image, ax=axes[row - len(sources) : row, :].ravel().tolist(), shrink=0.8, label=f"{name}: w (m/s)")
    return figure


def errors_figure(fits: dict[str, LayoutFit]):
    """Per-height SAE and WRMSE of the four models, in-sample (as Figs 4.11-4.12) and leave-one-plane-out."""
    columns = (("sae", "SAE (m/s)"), ("wrmse", "WRMSE (m/s)"), ("sae_lpo", "SAE, plane left out (m/s)"), ("wrmse_lpo", "WRMSE, plane left out (m/s)"))
    figure, axes = plt.subplots(len(fits), len(columns), figsize=(16, 3.2 * len(fits)), squeeze=False)
    width = 0.8 / len(MODELS)
    for r, (name, fit) in enumerate(fits.items()):
        table = fit.metric_table()
        planes = [p for p, _ in fit.data.planes]
        x = np.arange(len(planes))
        for c, (key, label) in enumerate(columns):
            axis = axes[r, c]
            for m, model in enumerate(MODELS):
                values = [table[model][p][key] for p in planes]
                axis.bar(x + (m - (len(MODELS) - 1) / 2) * width, values, width, label=MODEL_LABELS[model], color=MODEL_COLOURS[model])
            axis.set_xticks(x, [f"{z:.2f}" for _, z in fit.data.planes], fontsize=7)
            axis.set_xlabel("z_fan (m)", fontsize=8)
            axis.set_ylabel(label, fontsize=8)
            axis.set_title(name, fontsize=9)
            if key.startswith("wrmse"):
                axis.set_yscale("log")
        axes[r, 0].legend(fontsize=7)
    figure.tight_layout()
    return figure


def fluctuation_figure(fits: dict[str, LayoutFit], annulus_width_m: float):
    """sigma_i on every plane, with the annuli about each fan (the grey dotted rings of Fig. 4.9, D.1-D.2)."""
    n_cols = max(len(fit.data.planes) for fit in fits.values())
    figure, axes = plt.subplots(len(fits), n_cols, figsize=(2.0 * n_cols + 1.0, 1.9 * len(fits)), squeeze=False, sharex=True, sharey=True)
    for r, (name, fit) in enumerate(fits.items()):
        data = fit.data
        norm = plt.Normalize(0.0, data.sigma.max())
        xs = np.arange(data.xy[:, 0].min(), data.xy[:, 0].max() + 0.025, 0.05)
        ys = np.arange(data.xy[:, 1].min(), data.xy[:, 1].max() + 0.025, 0.05)
        fine = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
        for col in range(n_cols):
            axis = axes[r, col]
            axis.set_aspect("equal")
            if col >= len(data.planes):
                axis.axis("off")
                continue
            plane, z = data.planes[col]
            rows = data.rows(plane)
            # sigma_i is a step field (annular regions): show each survey point's cell, not a smooth blend.
            nearest = cKDTree(data.xy[rows]).query(fine)[1]
            image = axis.pcolormesh(xs, ys, data.sigma[rows][nearest].reshape(len(ys), len(xs)), norm=norm, cmap="magma",
                                    shading="nearest", rasterized=True)
            for centre in data.centres:
                for radius in annulus_width_m * (np.arange(1, 6) - 0.5):
                    axis.add_patch(plt.Circle(centre, radius, fill=False, color="0.7", linestyle=":", linewidth=0.6))
            axis.set_title(f"{name}: z_fan {z:.2f} m", fontsize=7)
            axis.tick_params(labelsize=5)
        figure.colorbar(image, ax=axes[r, :].ravel().tolist(), shrink=0.8, label=f"{name}: sigma_i (m/s)")
    return figure
