"""Figure of the strip layout: top and side views in body axes, coloured by control surface."""

from __future__ import annotations

import numpy as np

from nausicaa.dynamics.plant import StripTable

_COLOURS = {0: "tab:blue", 1: "tab:orange", 2: "tab:green"}  # aileron, elevator, rudder


def strip_layout_figure(table: StripTable, parts_body_m: np.ndarray | None = None):
    import matplotlib.pyplot as plt

    figure, (top, side) = plt.subplots(1, 2, figsize=(11, 4.6))
    for strip in table.strips:
        centre = np.asarray(strip.position_m)
        width = strip.area_m2 / strip.chord_m
        chord = np.array([strip.chord_m, 0.0, 0.0])
        span = np.asarray(strip.span_direction) * width
        # The strip's quarter-chord centre: the leading edge is c/4 ahead of it.
        corners = np.array([centre + 0.25 * chord + s * span / 2 - f * chord for f, s in ((0, -1), (0, 1), (1, 1), (1, -1), (0, -1))])
        axis = int(np.argmax(np.abs(strip.control))) if any(strip.control) else None
        colour = _COLOURS.get(axis, "0.55")
        # Plot forward (body +x) to the right and starboard down the page, z up the page as seen from port.
        top.fill(corners[:, 0], -corners[:, 1], color=colour, alpha=0.35, lw=0)
        top.plot(corners[:, 0], -corners[:, 1], color="0.2", lw=0.6)
        top.plot(centre[0], -centre[1], "k.", ms=3)
        side.plot(corners[:, 0], -corners[:, 2], color=colour, lw=1.2)
        side.plot(centre[0], -centre[2], "k.", ms=3)
    for ax, title, ylabel in ((top, "top view", "-y_b (port up) [m]"), (side, "side view", "-z_b (up) [m]")):
        ax.plot(0.0, 0.0, marker="P", color="red", ms=9, ls="none", label="CG")
        if parts_body_m is not None:
            column = 1 if ax is top else 2
            ax.plot(parts_body_m[:, 0], -parts_body_m[:, column], "x", color="0.4", ms=4, label="component centres")
        ax.set_title(title)
        ax.set_xlabel("x_b (forward) [m]")
        ax.set_ylabel(ylabel)
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)
    handles = [plt.Rectangle((0, 0), 1, 1, color=c, alpha=0.5) for c in (*_COLOURS.values(), "0.55")]
    top.legend(handles, ["aileron", "elevator", "rudder", "no control"], loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    side.legend(loc="upper right", fontsize=8)
    figure.suptitle(f"{len(table.strips)} aerodynamic strips, body axes about the CG")
    figure.tight_layout()
    return figure
