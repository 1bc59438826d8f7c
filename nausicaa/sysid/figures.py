"""Replay overlays: flight against simulation, before and after calibration."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from nausicaa.sysid.replay import Replay

PANELS = (("x (m)", 0, 1.0), ("y (m)", 1, 1.0), ("z (m)", 2, 1.0),
          ("roll (deg)", 3, 180 / np.pi), ("pitch (deg)", 4, 180 / np.pi), ("yaw (deg)", 5, 180 / np.pi))


def replay_overlay(before: Sequence[Replay], after: Sequence[Replay], title: str, limit: int = 4):
    """Six channels over time for up to `limit` records: flight (black), prior model (grey), calibrated (colour)."""
    figure, axes = plt.subplots(2, 3, figsize=(13, 6.5), sharex=True)
    colours = plt.cm.viridis(np.linspace(0.0, 0.85, max(1, min(limit, len(after)))))
    for colour, prior, fitted in zip(colours, before[:limit], after[:limit]):
        t = fitted.record.t_s
        for ax, (label, index, scale) in zip(axes.flat, PANELS):
            ax.plot(t, fitted.record.states[:, index] * scale, color="black", lw=1.4)
            ax.plot(t, prior.states[:, index] * scale, color="0.6", lw=1.0, ls="--")
            ax.plot(t, fitted.states[:, index] * scale, color=colour, lw=1.2)
            ax.set_ylabel(label)
    for ax in axes[1]:
        ax.set_xlabel("time since launch (s)")
    axes[0, 0].plot([], [], color="black", label="flight")
    axes[0, 0].plot([], [], color="0.6", ls="--", label="prior model")
    axes[0, 0].plot([], [], color=colours[0], label="calibrated")
    axes[0, 0].legend(fontsize=8)
    figure.suptitle(title)
    figure.tight_layout()
    return figure
