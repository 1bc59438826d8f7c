"""The virtual arena's glider as the thesis tabulates it (Appendix F.1.1, Tables F.1-F.6).

The twin does not compute its airframe from a component list, as the `airframe`
stage does: its truth is the thesis' own strip table, so small differences
between the two (rounding in the tables, the computed CG) are part of the gap a
calibration meets. Conventions follow the pipeline's (nausicaa.airframe): a
strip's aspect ratio is its surface's span over chord, and Table F.4's alpha_0
column acts as alpha + alpha_0 (alpha0_rad = -alpha_0), see params/airframe.yaml.
"""

from __future__ import annotations

import math

from nausicaa.dynamics.plant import Inertia, PlantParams, Strip

MASS_KG = 0.14856  # Table F.1
INERTIA = Inertia(Ixx=2.7027e-3, Iyy=2.9876e-3, Izz=5.6062e-3, Ixz=2.3151e-5)  # Table F.2

# Table F.3 / F.4: per surface, strip chord and area, span, C_D0, e, alpha_0 (deg).
SURFACES = {
    "wing": {"chord": 0.165, "area": 0.0105, "span": 0.764, "cd0": 0.054, "e": 0.2542, "alpha0_deg": 0.057},
    "horizontal tail": {"chord": 0.091, "area": 0.00414, "span": 0.364, "cd0": 0.060, "e": 0.2418, "alpha0_deg": -3.0},
    "vertical tail": {"chord": 0.059, "area": 0.00176, "span": 0.119, "cd0": 0.060, "e": 0.2325, "alpha0_deg": 0.0},
}

_WING_Y = (0.0317, 0.0952, 0.159, 0.222, 0.286, 0.349)
_WING_Z = (-0.00604, -0.0112, -0.0163, -0.0215, -0.0266, -0.0318)
_TAIL_Y = (0.0228, 0.0683, 0.114, 0.159)
_FIN_Z = (-0.0118, -0.0416, -0.0713, -0.101)
_AILERON = (False, False, True, True, True, False)  # strips 3-5 of each wing half carry the aileron


def _wing_half(side: float) -> list[Strip]:
    """Table F.5/F.6 rows 1-6 (starboard) or 7-12 (port)."""
    span = (0.0, side * 0.997, -0.081)
    normal = (0.0, -side * 0.081, -0.997)
    return [
        _strip("wing", (0.0643, side * y, z), span, normal,
               control=(side, 0.0, 0.0) if aileron else (0.0, 0.0, 0.0), flap_scale=0.661 if aileron else 0.0)
        for y, z, aileron in zip(_WING_Y, _WING_Z, _AILERON)
    ]


def _strip(surface: str, position, span, normal, control, flap_scale) -> Strip:
    s = SURFACES[surface]
    return Strip(
        surface=surface, position_m=position, area_m2=s["area"], chord_m=s["chord"],
        span_direction=span, normal=normal, aspect_ratio=s["span"] / s["chord"],
        alpha0_rad=-math.radians(s["alpha0_deg"]), cd0=s["cd0"], oswald_e=s["e"],
        control=control, flap_scale=flap_scale,
    )


def thesis_strips() -> tuple[Strip, ...]:
    """The 24 strips of Tables F.5-F.6, in the table's order."""
    wing = _wing_half(1.0) + _wing_half(-1.0)
    tail = [
        _strip("horizontal tail", (-0.321, side * y, 0.0140), (0.0, side, 0.0), (0.0, 0.0, -1.0), (0.0, -1.0, 0.0), 0.661)
        for side in (1.0, -1.0) for y in _TAIL_Y
    ]
    fin = [_strip("vertical tail", (-0.328, 0.0, z), (0.0, 0.0, -1.0), (0.0, -1.0, 0.0), (0.0, 0.0, 1.0), 0.707) for z in _FIN_Z]
    return tuple(wing + tail + fin)


def thesis_glider() -> PlantParams:
    """The Appendix F plant: Tables F.1-F.6 with the calibrated residuals of Tables F.9-F.12 (the plant defaults)."""
    return PlantParams(mass_kg=MASS_KG, inertia=INERTIA, strips=thesis_strips())
