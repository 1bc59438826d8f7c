"""Figures of the discovery report: residuals before and after, coefficients with intervals, replay errors."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from nausicaa.discovery.discover import CandidateResult
from nausicaa.discovery.residuals import AXES, EquationError
from nausicaa.sysid.replay import Replay

UNITS = ("N", "N", "N", "N m", "N m", "N m")
BEFORE, AFTER, FOUND = "0.55", "tab:blue", "tab:red"


def residual_figure(before: Sequence[EquationError], after: Sequence[EquationError], title: str, limit: int = 3):
    """Equation error per axis over time for up to `limit` throws: calibrated plant (grey), with the found effects (blue)."""
    count = max(1, min(limit, len(before)))
    figure, axes = plt.subplots(6, count, figsize=(4.2 * count, 10), sharex="col", squeeze=False)
    for column, (b, a) in enumerate(zip(before[:count], after[:count])):
        t = b.motion.t
        valid = b.valid
        for row in range(6):
            ax = axes[row, column]
            ax.plot(t[valid], b.residual[valid, row], color=BEFORE, lw=1.0)
            ax.plot(t[valid], a.residual[valid, row], color=AFTER, lw=1.0)
            ax.axhline(0.0, color="black", lw=0.5)
            if column == 0:
                ax.set_ylabel(f"{AXES[row]} ({UNITS[row]})")
        axes[0, column].set_title(b.id, fontsize=8)
        axes[-1, column].set_xlabel("time since launch (s)")
    axes[0, 0].plot([], [], color=BEFORE, label="before")
    axes[0, 0].plot([], [], color=AFTER, label="after")
    axes[0, 0].legend(fontsize=8)
    figure.suptitle(title)
    figure.tight_layout()
    return figure


def coefficient_figure(rows: Sequence[CandidateResult], title: str, limit: int = 12):
    """The `limit` highest-ranked candidates, one row each on its own scale: estimate, interval, zero; found in red."""
    ranked = [r for r in sorted(rows, key=lambda r: r.rank) if r.excited][:limit]
    figure, axes = plt.subplots(max(1, len(ranked)), 1, figsize=(8, 0.62 * max(1, len(ranked)) + 1.0), squeeze=False)
    for ax, row in zip(axes[:, 0], ranked):
        colour = FOUND if row.found else AFTER
        ax.errorbar([row.coefficient], [0.0], xerr=[[row.coefficient - row.low], [row.high - row.coefficient]],
                    fmt="o", color=colour, capsize=4)
        span = max(abs(row.low), abs(row.high), 1e-12) * 1.3
        ax.set_xlim(-span, span)
        ax.axvline(0.0, color="black", lw=0.6)
        ax.set_yticks([])
        label = f"{row.name}{' (found)' if row.found else ''}"
        ax.set_ylabel(label, rotation=0, ha="right", va="center", fontsize=8, color=colour)
        ax.text(1.01, 0.5, f"{row.coefficient:.3g} {row.unit}  q={row.q_value:.2g}  VE={row.variance_explained:.1%}",
                transform=ax.transAxes, fontsize=7, va="center")
        ax.tick_params(axis="x", labelsize=7)
    figure.suptitle(title)
    figure.tight_layout()
    return figure


PANELS = (("x (m)", 0, 1.0), ("y (m)", 1, 1.0), ("z (m)", 2, 1.0),
          ("roll (deg)", 3, 180 / np.pi), ("pitch (deg)", 4, 180 / np.pi), ("yaw (deg)", 5, 180 / np.pi))


def replay_error_figure(before: Sequence[Replay], after: Sequence[Replay], title: str):
    """Output error: |sim - flight| per channel over time for every held-out throw, before (grey) and after (blue)."""
    figure, axes = plt.subplots(2, 3, figsize=(13, 6.5), sharex=True)
    for b, a in zip(before, after):
        t = a.record.t_s
        for ax, (label, index, scale) in zip(axes.flat, PANELS):
            ax.plot(t, np.abs(b.errors[:, index]) * scale, color=BEFORE, lw=0.8)
            ax.plot(t, np.abs(a.errors[:, index]) * scale, color=AFTER, lw=0.8)
            ax.set_ylabel(f"|error| {label}")
    for ax in axes[1]:
        ax.set_xlabel("time since launch (s)")
    axes[0, 0].plot([], [], color=BEFORE, label="before")
    axes[0, 0].plot([], [], color=AFTER, label="after")
    axes[0, 0].legend(fontsize=8)
    figure.suptitle(title)
    figure.tight_layout()
    return figure
