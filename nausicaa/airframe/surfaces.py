"""The aerodynamic strip table generated from the lifting-surface geometry (thesis App. F.1.1).

Rules (under Table F.2):

- a horizontal surface of span b is cut into ``strips`` equal strips, half on each
  side; a strip centre at distance s along the panel from the centreline sits at
  r_y = ±s cos Γ, r_z = z_LE - s sin Γ, r_x = x_LE - c/4 (the quarter chord);
- a vertical surface is stacked downward from its root: r_y = 0, r_z = z_LE - s;
- span directions point outboard (tip-up with dihedral), normals point "up" out of
  the lifting side: (0, ∓sin Γ, -cos Γ) on a horizontal surface, (0, -1, 0) on the fin;
- a strip whose centre lies inside the control surface's span fraction η gets the
  control effectiveness vector m (aileron, elevator, rudder) and the thin-aerofoil
  flap effectiveness λ = 1 - (θ_f - sin θ_f)/π with θ_f = arccos(2 c_f - 1)
  (0.661 for a 30 % chord flap, 0.707 for 35 %). The sign of m encodes what a positive
  command does: +1 on the starboard aileron and -1 on the port one (antisymmetric),
  -1 on the elevator (positive command = trailing edge up, nose up), +1 on the rudder.

The zero-lift offset. Table F.4 lists α_0 = -3.000° for the horizontal tail (0.057° for
the wing) and eq. F.11 writes α_eff = α - α_0; read literally the tail then lifts at
zero body incidence and pitches the glider into a steep dive, while the thesis' own
neutral still-air throws (../shared/data/thesis/cal/n30) pitch up to a stall within
0.5 s. The listed value behaves as a setting angle: α_eff = α + value reproduces those
throws (see tests/dynamics/test_thesis_throws.py). So surfaces take ``incidence_deg``
(the Table F.4 value) and the strips store α_0 = -incidence in the sense of eq. F.11.

The surface geometry is given in the build frame (x aft from the wing leading edge,
z down from the rod centreline); strip positions are returned in body axes about
the CG, so the same params give the thesis table once the CG is known.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from nausicaa.airframe.mass import build_to_body
from nausicaa.dynamics.plant import Strip, StripTable

Vec3 = tuple[float, float, float]
AXIS_INDEX = {"aileron": 0, "elevator": 1, "rudder": 2}


class ControlSurface(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    axis: Literal["aileron", "elevator", "rudder"]
    chord_fraction: float = Field(gt=0.0, lt=1.0)
    span_fraction: tuple[float, float] = (0.0, 1.0)  # eta range on each half-span (whole span for a fin)
    effectiveness: float = 1.0  # m on the starboard (or only) side
    antisymmetric: bool = False  # port side gets -effectiveness (ailerons)

    @model_validator(mode="after")
    def _ordered(self) -> "ControlSurface":
        lo, hi = self.span_fraction
        if not 0.0 <= lo < hi <= 1.0:
            raise ValueError(f"{self.axis}: span_fraction must satisfy 0 <= start < end <= 1; found {self.span_fraction}")
        return self


class LiftingSurface(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str
    orientation: Literal["horizontal", "vertical"]
    strips: int = Field(ge=1)
    chord_m: float = Field(gt=0.0)
    span_m: float = Field(gt=0.0, description="tip to tip (horizontal) or root to tip (vertical), along the panel")
    root_leading_edge_build_m: Vec3
    dihedral_deg: float = Field(0.0, ge=-30.0, le=30.0)
    cd0: float = Field(ge=0.0)
    oswald_e: float = Field(gt=0.0, le=1.5)
    incidence_deg: float = Field(0.0, ge=-20.0, le=20.0, description="Table F.4's alpha_0 column; acts as alpha + value")
    control: ControlSurface | None = None

    @model_validator(mode="after")
    def _check(self) -> "LiftingSurface":
        if self.orientation == "horizontal" and self.strips % 2:
            raise ValueError(f"surface {self.name!r}: a horizontal surface needs an even strip count; found {self.strips}")
        if self.orientation == "vertical" and self.dihedral_deg != 0.0:
            raise ValueError(f"surface {self.name!r}: a vertical surface takes no dihedral; found {self.dihedral_deg}")
        return self

    @property
    def aspect_ratio(self) -> float:
        return self.span_m / self.chord_m


def flap_effectiveness(chord_fraction: float) -> float:
    """Thin-aerofoil flap effectiveness dα/dδ of a plain flap of the given chord fraction."""
    theta = math.acos(2.0 * chord_fraction - 1.0)
    return 1.0 - (theta - math.sin(theta)) / math.pi


def surface_strips(surface: LiftingSurface, cg_build_m: Vec3) -> list[Strip]:
    """The strips of one surface, starboard side first, each side root to tip."""
    le_x, le_y, le_z = build_to_body(np.array(surface.root_leading_edge_build_m), np.array(cg_build_m))
    quarter_chord_x = le_x - surface.chord_m / 4.0
    if surface.orientation == "vertical":
        width = surface.span_m / surface.strips
        stations = [(k + 0.5) * width for k in range(surface.strips)]
        return [
            _strip(surface, (quarter_chord_x, le_y, le_z - s), (0.0, 0.0, -1.0), (0.0, -1.0, 0.0),
                   width, s / surface.span_m, side=1.0)
            for s in stations
        ]
    half = surface.strips // 2
    width = surface.span_m / 2.0 / half
    gamma = math.radians(surface.dihedral_deg)
    strips = []
    for side in (1.0, -1.0):
        for k in range(half):
            s = (k + 0.5) * width
            position = (quarter_chord_x, le_y + side * s * math.cos(gamma), le_z - s * math.sin(gamma))
            # "+ 0.0" keeps a flat surface's zero components from being written as -0.0.
            span = (0.0, side * math.cos(gamma), -math.sin(gamma) + 0.0)
            normal = (0.0, -side * math.sin(gamma) + 0.0, -math.cos(gamma))
            strips.append(_strip(surface, position, span, normal, width, s / (surface.span_m / 2.0), side))
    return strips


def _strip(surface: LiftingSurface, position: Vec3, span: Vec3, normal: Vec3, width: float,
           eta: float, side: float) -> Strip:
    control = [0.0, 0.0, 0.0]
    flap_scale = 0.0
    flap = surface.control
    if flap is not None and flap.span_fraction[0] <= eta <= flap.span_fraction[1]:
        sign = -1.0 if (flap.antisymmetric and side < 0) else 1.0
        control[AXIS_INDEX[flap.axis]] = sign * flap.effectiveness
        flap_scale = flap_effectiveness(flap.chord_fraction)
    return Strip(
        surface=surface.name,
        position_m=tuple(float(c) for c in position),
        area_m2=surface.chord_m * width,
        chord_m=surface.chord_m,
        span_direction=span,
        normal=normal,
        aspect_ratio=surface.aspect_ratio,
        alpha0_rad=-math.radians(surface.incidence_deg),
        cd0=surface.cd0,
        oswald_e=surface.oswald_e,
        control=tuple(control),
        flap_scale=flap_scale,
    )


def strip_table(surfaces: list[LiftingSurface] | tuple[LiftingSurface, ...], cg_build_m: Vec3) -> StripTable:
    """All strips of all surfaces, in the order the surfaces are listed."""
    names = [s.name for s in surfaces]
    if len(set(names)) != len(names):
        raise ValueError(f"surface names must be unique; found {names}")
    return StripTable(strips=tuple(strip for surface in surfaces for strip in surface_strips(surface, cg_build_m)))
