"""How far a replay drifts from its flight, channel by channel, and a picture of it."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from nausicaa.dynamics.state import specific_energy
from nausicaa.sysid.replay import Replay

# name, unit, function of (sim states, flight states) -> (sim, flight) series
CHANNELS = {
    "x": ("m", lambda s: s[:, 0]),
    "y": ("m", lambda s: s[:, 1]),
    "z": ("m", lambda s: s[:, 2]),
    "roll": ("deg", lambda s: np.degrees(s[:, 3])),
    "pitch": ("deg", lambda s: np.degrees(s[:, 4])),
    "yaw": ("deg", lambda s: np.degrees(s[:, 5])),
    "energy height": ("m", lambda s: specific_energy(s)),
}


def channel_divergence(replay: Replay) -> dict[str, dict[str, float]]:
    """Per channel: mean absolute, largest and final |sim - flight| over the samples the replay reached."""
    flying = np.isfinite(replay.states[:, 0])
    result = {}
    for name, (unit, series) in CHANNELS.items():
        error = series(replay.states[flying]) - series(replay.record.states[flying])
        if unit == "deg":
            error = (error + 180.0) % 360.0 - 180.0
        error = np.abs(error)
        result[name] = {"unit": unit, "mae": float(error.mean()), "max": float(error.max()), "final": float(error[-1])}
    return result


def divergence_figure(replay: Replay, title: str):
    """Positions, attitudes and energy height over time: flight against replay."""
    figure, axes = plt.subplots(3, 3, figsize=(13, 8.5))
    t = replay.record.t_s
    for ax, (name, (unit, series)) in zip(axes.flat, CHANNELS.items()):
        ax.plot(t, series(replay.record.states), color="black", lw=1.4, label="flight")
        ax.plot(t, series(replay.states), color="tab:orange", lw=1.2, label="replay")
        ax.set_ylabel(f"{name} ({unit})")
    ax = axes.flat[len(CHANNELS)]
    ax.plot(replay.record.states[:, 0], replay.record.states[:, 2], color="black", lw=1.4)
    ax.plot(replay.states[:, 0], replay.states[:, 2], color="tab:orange", lw=1.2)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m), side view")
    ax = axes.flat[len(CHANNELS) + 1]
    ax.step(replay.record.command_t_s, replay.record.commands, where="post")
    ax.set_ylabel("logged command")
    ax.legend(["aileron", "elevator", "rudder"], fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel(ax.get_xlabel() or "time since launch (s)")
    for ax in axes.flat[:len(CHANNELS)]:
        ax.set_xlabel("time since launch (s)")
    axes.flat[0].legend(fontsize=8)
    figure.suptitle(title)
    figure.tight_layout()
    return figure
