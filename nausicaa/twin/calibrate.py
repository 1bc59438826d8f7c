"""Calibrating the truth fan field's mean to measured grids (how the defaults in fans.py were obtained).

One jet shape is shared by every fan; each fan keeps its own strength and
asymmetry phases; the merging term is shared. The fit is a least-squares match
of the field's mean vertical velocity to the measured means on every plane,
weighted towards the jets (1 + w / core_weight) and with each plane's peak as an
extra residual (the figure section 4.2 reports). It is not part of any stage:
run it when new survey data arrives and copy the result into the presets.

How the shipped defaults were obtained: the jet shape and the single fan's
phases from the thesis single-fan grid (core_weight 0.5 m/s, peak_weight 15);
then, with that jet fixed, the four fans' strengths and phases from the
four-fan grid. The merging parameters were then set by hand (lift 0.45 m/s,
skirt 1.6 m + 0.1 m per m, decay 3 m): the free fit ran them to their bounds
(decay 0.2 m, skirt 3 m) for no gain in RMSE (0.56-0.66 m/s per plane either
way, the four-fan grid being lumpy at its 0.4 m spacing), while the hand values
keep the measured 0.4-0.8 m/s between the cores on every plane.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from nausicaa.twin.fans import Fan, FanField, FanFieldParams

JET_FIELDS = (
    "peak_mps", "decay_height_m", "decay_exponent", "ring_radius_m", "ring_spread", "inner_thickness_m",
    "outer_thickness_m", "thickness_growth", "harmonic_1", "harmonic_2", "harmonic_growth", "harmonic_twist_deg_per_m",
)
JET_BOUNDS = {
    "peak_mps": (2.0, 12.0), "decay_height_m": (0.2, 6.0), "decay_exponent": (1.0, 8.0), "ring_radius_m": (0.15, 0.7),
    "ring_spread": (0.0, 0.4), "inner_thickness_m": (0.05, 0.6), "outer_thickness_m": (0.05, 0.5),
    "thickness_growth": (0.0, 0.5), "harmonic_1": (0.0, 0.55), "harmonic_2": (0.0, 0.35), "harmonic_growth": (0.0, 0.5),
    "harmonic_twist_deg_per_m": (-120.0, 120.0),
}
MERGING_FIELDS = ("lift_mps", "decay_height_m", "skirt_width_m", "skirt_growth")
MERGING_BOUNDS = {"lift_mps": (0.0, 5.0), "decay_height_m": (0.2, 20.0), "skirt_width_m": (0.3, 3.0), "skirt_growth": (0.0, 1.0)}
FAN_BOUNDS = {"strength": (0.6, 1.5), "harmonic_1_phase_deg": (-720.0, 720.0), "harmonic_2_phase_deg": (-360.0, 360.0)}


@dataclass(frozen=True)
class SurveyedLayout:
    """A measured layout: its fans (initial guesses), outlet height, and points above the outlet with mean w."""

    fans: tuple[Fan, ...]
    outlet_height_m: float
    x_m: np.ndarray
    y_m: np.ndarray
    z_fan_m: np.ndarray
    w_mean_mps: np.ndarray

    @property
    def points(self) -> np.ndarray:
        return np.column_stack([self.x_m, self.y_m, self.z_fan_m + self.outlet_height_m])


def fit_mean_field(layouts: list[SurveyedLayout], start: FanFieldParams, fit_jet: bool = True, fit_merging: bool = True,
                   core_weight_mps: float = 0.5, peak_weight: float = 15.0,
                   max_nfev: int = 400) -> tuple[FanFieldParams, list[tuple[Fan, ...]]]:
    """Fitted shared parameters (jet, merging) and, per layout, the fitted fans."""
    names, lower, upper, x0 = _vector_layout(layouts, start, fit_jet, fit_merging)

    def unpack(vector: np.ndarray) -> tuple[FanFieldParams, list[tuple[Fan, ...]]]:
        values = dict(zip(names, vector))
        jet = start.jet
        if fit_jet:
            jet = jet.model_copy(update={f: values[("jet", f)] for f in JET_FIELDS})
        merging = start.merging
        if fit_merging:
            merging = merging.model_copy(update={f: values[("merging", f)] for f in MERGING_FIELDS})
        fans = [
            tuple(
                fan.model_copy(update={f: values[("fan", i, j, f)] for f in FAN_BOUNDS})
                for j, fan in enumerate(layout.fans)
            )
            for i, layout in enumerate(layouts)
        ]
        return start.model_copy(update={"jet": jet, "merging": merging}), fans

    def residuals(vector: np.ndarray) -> np.ndarray:
        shared, fans = unpack(vector)
        parts = []
        for layout, layout_fans in zip(layouts, fans):
            params = shared.model_copy(update={"fans": layout_fans, "outlet_height_m": layout.outlet_height_m})
            predicted = FanField(params).mean_velocity(layout.points)[:, 2]
            # Weight the jets over the calm far field: the peaks are what a glider meets.
            parts.append((predicted - layout.w_mean_mps) * (1.0 + layout.w_mean_mps / core_weight_mps))
            # ... and each plane's peak, the figure section 4.2 reports.
            parts.append(peak_weight * (_plane_peaks(layout, predicted) - _plane_peaks(layout, layout.w_mean_mps)))
        return np.concatenate(parts)

    result = least_squares(residuals, x0, bounds=(lower, upper), max_nfev=max_nfev, x_scale="jac")
    return unpack(result.x)


def _vector_layout(layouts, start, fit_jet, fit_merging):
    names, lower, upper, x0 = [], [], [], []

    def add(name, value, bounds):
        names.append(name)
        lower.append(bounds[0])
        upper.append(bounds[1])
        x0.append(float(np.clip(value, bounds[0], bounds[1])))

    for field in JET_FIELDS if fit_jet else ():
        add(("jet", field), getattr(start.jet, field), JET_BOUNDS[field])
    if fit_merging:
        for field in MERGING_FIELDS:
            add(("merging", field), getattr(start.merging, field), MERGING_BOUNDS[field])
    for i, layout in enumerate(layouts):
        for j, fan in enumerate(layout.fans):
            for field, bounds in FAN_BOUNDS.items():
                add(("fan", i, j, field), getattr(fan, field), bounds)
    return names, np.array(lower), np.array(upper), np.array(x0)


def _plane_peaks(layout: SurveyedLayout, w: np.ndarray) -> np.ndarray:
    planes = np.unique(layout.z_fan_m)
    return np.array([w[layout.z_fan_m == z].max() for z in planes])
