"""Figures: the uncertainty-scenario map (in the style of Fig. 5.1), a three-view of the design, the objective profile."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from nausicaa.design.geometry import Geometry  # noqa: E402
from nausicaa.design.scenarios import FAMILIES, RobustAudit, alpha_margin_deg  # noqa: E402
from nausicaa.design.params import SizingParams  # noqa: E402
from nausicaa.design.profile import ObjectiveProfile  # noqa: E402

MAP_ROWS = (
    ("sink_mps", "sink rate change (%)", "relative"),
    ("roll_time_s", "roll time constant change (%)", "relative"),
    ("alpha_margin_deg", "trim alpha margin change (deg)", "absolute"),
    ("static_margin", "static margin change (MAC)", "absolute"),
    ("elevator_deg", "trim elevator change (deg)", "absolute"),
)


def scenario_changes(audit: RobustAudit, nominal: dict[str, float], nominal_z, params: SizingParams) -> numpy.ndarray:
    """Rows of MAP_ROWS, one column per scenario: the change from the nominal design (NaN when untrimmed)."""
    columns = []
    nominal = dict(nominal, alpha_margin_deg=alpha_margin_deg(nominal, params.robustness), elevator_deg=float(nominal_z[2]))
    for result in audit.results:
        values = dict(result.outputs)
        if result.trimmed:
            values["alpha_margin_deg"] = alpha_margin_deg(values, params.robustness)
            values["elevator_deg"] = float(result.z[2])
        column = []
        for key, _, kind in MAP_ROWS:
            if not result.trimmed:
                column.append(numpy.nan)
            elif kind == "relative":
                column.append(100 * (values[key] / nominal[key] - 1))
            else:
                column.append(values[key] - nominal[key])
        columns.append(column)
    return numpy.array(columns, float).T


def robustness_map(audit: RobustAudit, nominal: dict[str, float], nominal_z, params: SizingParams, audits: list[RobustAudit]):
    changes = scenario_changes(audit, nominal, nominal_z, params)
    families = [r.scenario.family for r in audit.results]
    n = len(families)
    fig = plt.figure(figsize=(11, 5.6))
    grid = fig.add_gridspec(2, 2, width_ratios=(4.2, 1.0), height_ratios=(0.35, 4.0), hspace=0.06, wspace=0.25)
    strip = fig.add_subplot(grid[0, 0])
    heat = fig.add_subplot(grid[1, 0], sharex=strip)
    ranking = fig.add_subplot(grid[:, 1])

    feasible = numpy.array([[1.0 if r.feasible else 0.0 for r in audit.results]])
    strip.imshow(feasible, aspect="auto", cmap=matplotlib.colors.ListedColormap(["#c0392b", "#27ae60"]), vmin=0, vmax=1)
    strip.set_yticks([0], ["feasible"])
    strip.tick_params(labelbottom=False)
    strip.set_title(
        f"Candidate {audit.candidate}: {sum(r.feasible for r in audit.results)}/{n} scenarios feasible, "
        f"tail sink {audit.tail_sink_mps:.3f} m/s"
    )

    finite = numpy.where(numpy.isfinite(changes), numpy.abs(changes), 0.0)
    extremes = finite.max(axis=1) if finite.size else numpy.zeros(len(MAP_ROWS))
    scaled = changes / numpy.maximum(extremes[:, None], 1e-12)
    image = heat.imshow(scaled, aspect="auto", cmap="RdBu_r", vmin=-1, vmax=1, interpolation="nearest")
    for (row, col), value in numpy.ndenumerate(changes):
        if numpy.isnan(value):
            heat.add_patch(Rectangle((col - 0.5, row - 0.5), 1, 1, facecolor="0.6", edgecolor="none"))
    heat.set_yticks(range(len(MAP_ROWS)), [f"{label}\n(row max ±{extreme:.3g})" for (_, label, _), extreme in zip(MAP_ROWS, extremes)], fontsize=8)
    bounds = [0] + list(numpy.cumsum([families.count(f) for f in FAMILIES]))
    centres, names = [], []
    for start, stop, family in zip(bounds[:-1], bounds[1:], FAMILIES):
        if stop > start:
            heat.axvline(start - 0.5, color="k", lw=1.0)
            centres.append((start + stop - 1) / 2)
            names.append(f"{family} ({stop - start})")
    heat.set_xticks(centres, names)
    heat.set_xlabel("scenarios by family: manufacturing mild / harsh, updraft gust, compound (grey: no trim)")
    fig.colorbar(image, ax=heat, fraction=0.03, pad=0.02, label="change / row maximum")

    order = list(range(len(audits)))
    ranking.barh(order, [a.feasible_fraction for a in audits], color=["#2c3e50" if a is audit else "#95a5a6" for a in audits])
    ranking.set_yticks(order, [f"start {a.candidate}" for a in audits], fontsize=8)
    for k, a in enumerate(audits):
        ranking.text(0.02, k, f"tail {a.tail_sink_mps:.3f} m/s", va="center", color="white", fontsize=7)
    ranking.invert_yaxis()
    ranking.set_xlim(0, 1.05)
    ranking.set_xlabel("feasible fraction")
    ranking.set_title("candidates, ranked", fontsize=10)
    return fig


def three_view(geometry: Geometry, x_cg: float, x_np: float, z_cg: float):
    """Top, front and side views of the sized glider, with CG and neutral point."""
    g = {name: float(getattr(geometry, name)) for name in (
        "span_projected", "chord", "htail_span", "htail_chord", "vtail_height", "vtail_chord",
        "htail_le_x", "vtail_le_x", "boom_end_x", "dihedral_tan", "wing_root_z",
    )}
    p = geometry.planform
    s, c = g["span_projected"] / 2, g["chord"]
    nose = p.nose_station_m
    fig, (top, front, side) = plt.subplots(1, 3, figsize=(13, 4.6), gridspec_kw={"width_ratios": (1.4, 1.4, 1.2)})

    # Top view: x down the page, y across.
    top.add_patch(Rectangle((-s, 0), 2 * s, c, facecolor="#d6eaf8", edgecolor="k"))
    a0, a1 = p.aileron_span_fraction.lower * s, p.aileron_span_fraction.upper * s
    ca = p.aileron_chord_fraction * c
    for sign in (-1, 1):
        top.add_patch(Rectangle((min(sign * a0, sign * a1), c - ca), a1 - a0, ca, facecolor="#f5b041", edgecolor="k"))
    hs, hc = g["htail_span"] / 2, g["htail_chord"]
    top.add_patch(Rectangle((-hs, g["htail_le_x"]), 2 * hs, hc, facecolor="#d6eaf8", edgecolor="k"))
    top.add_patch(Rectangle((-hs, g["htail_le_x"] + (1 - p.elevator_chord_fraction) * hc), 2 * hs, p.elevator_chord_fraction * hc, facecolor="#f5b041", edgecolor="k"))
    top.plot([0, 0], [nose, g["boom_end_x"]], color="k", lw=2)
    top.plot(0, x_cg, "o", color="#c0392b", label="CG")
    top.plot(0, x_np, "x", color="#1f618d", ms=8, label="neutral point")
    top.set_title(f"top: b_y {2 * s:.3f} m, c {c:.3f} m, b_H {2 * hs:.3f} m")
    top.set_xlabel("y (m)")
    top.set_ylabel("x aft of wing leading edge (m)")
    top.invert_yaxis()
    top.legend(loc="lower right", fontsize=8)

    # Front view: y across, z up; dihedral wing, tail plane, fin.
    tip_z = g["wing_root_z"] + s * g["dihedral_tan"]
    front.plot([-s, 0, s], [tip_z, g["wing_root_z"], tip_z], color="k", lw=3)
    front.plot([-hs, hs], [0, 0], color="k", lw=2)
    front.plot([0, 0], [0, g["vtail_height"]], color="k", lw=2)
    front.plot(0, z_cg, "o", color="#c0392b")
    front.set_title(f"front: dihedral {p.dihedral_deg:g} deg, h_V {g['vtail_height']:.3f} m")
    front.set_xlabel("y (m)")
    front.set_ylabel("z (m)")

    # Side view: x across, z up.
    side.plot([nose, g["boom_end_x"]], [0, 0], color="k", lw=2)
    side.add_patch(Rectangle((0, g["wing_root_z"] - 0.003), c, 0.006, facecolor="#d6eaf8", edgecolor="k"))
    side.add_patch(Rectangle((g["htail_le_x"], -0.0015), hc, 0.003, facecolor="#d6eaf8", edgecolor="k"))
    vc = g["vtail_chord"]
    side.add_patch(Rectangle((g["vtail_le_x"], 0), vc, g["vtail_height"], facecolor="#d6eaf8", edgecolor="k"))
    side.add_patch(Rectangle((g["vtail_le_x"] + (1 - p.rudder_chord_fraction) * vc, 0), p.rudder_chord_fraction * vc, g["vtail_height"], facecolor="#f5b041", edgecolor="k"))
    side.plot(x_cg, z_cg, "o", color="#c0392b")
    side.plot(x_np, g["wing_root_z"], "x", color="#1f618d", ms=8)
    side.set_title(f"side: l_t {float(geometry.tail_arm):.3f} m, boom {float(geometry.boom_length):.3f} m")
    side.set_xlabel("x (m)")
    side.set_ylabel("z (m)")
    for axis in (top, front, side):
        axis.set_aspect("equal", adjustable="datalim")
        axis.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def profile_figure(
    profile: ObjectiveProfile,
    tolerance: float,
    reference_label: str = "thesis",
    selected: float | None = None,
    feasible_fractions: Sequence[tuple[float, float]] = (),
):
    """J / J* - 1 along the profiled variable, the near-optimal band shaded, optimum, reference and the
    selected design marked; each audited candidate's feasible fraction on the right axis."""
    figure, axis = plt.subplots(figsize=(6.4, 3.8), constrained_layout=True)
    values = numpy.array([p.value for p in profile.points] + [profile.optimum_value])
    rises = numpy.array([profile.rise(p) for p in profile.points] + [0.0])
    order = numpy.argsort(values)
    axis.plot(values[order], 100 * rises[order], "o-", color="tab:blue", label="J, other variables re-optimised")
    low, high = profile.near_optimal_interval(tolerance)
    axis.axvspan(low, high, color="tab:green", alpha=0.15, label=f"within {tolerance:.1%} of the optimum")
    axis.axvline(profile.optimum_value, color="tab:blue", linestyle=":", label="our optimum")
    if profile.reference is not None:
        axis.axvline(profile.reference.value, color="tab:red", linestyle="--", label=reference_label)
    if selected is not None:
        axis.axvline(selected, color="black", linestyle="-", linewidth=1.0, label="selected (robust ranking)")
    axis.set_xlabel(profile.variable)
    axis.set_ylabel("rise of J above its optimum (%)")
    if feasible_fractions:
        right = axis.twinx()
        at, fraction = zip(*sorted(feasible_fractions))
        right.plot(at, 100 * numpy.array(fraction), "s", color="tab:orange", label="feasible scenarios")
        right.set_ylabel("feasible scenarios (%)", color="tab:orange")
        right.legend(fontsize=8, loc="lower right")
    axis.legend(fontsize=8, loc="upper center")
    return figure


def empty_figure(message: str):
    figure, axis = plt.subplots(figsize=(4.0, 1.5))
    axis.axis("off")
    axis.text(0.5, 0.5, message, ha="center", va="center")
    return figure
