"""Glider geometry from the five sizing variables, and the AeroSandbox airplane built from it.

Frame: AeroSandbox geometry axes with the origin at the wing root leading edge on the boom
centreline — x aft, y starboard, z up (m). Every function here works on floats and on
CasADi symbols alike (it uses ``aerosandbox.numpy``), so the same code serves the optimiser,
the trim solver and plain evaluation.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import aerosandbox as asb
import aerosandbox.numpy as np

from nausicaa.design.params import Planform


@dataclass(frozen=True)
class Geometry:
    """The sized glider: the geometric part of the decision vector (5.1) plus the fixed planform."""

    span_projected: Any  # b_y, m
    chord: Any  # c, m
    tail_arm: Any  # l_t: wing quarter chord to tail quarter chord, m
    htail_span: Any  # b_H, m
    vtail_height: Any  # h_V, m
    planform: Planform

    @property
    def dihedral_tan(self) -> Any:
        return np.tand(self.planform.dihedral_deg)

    @property
    def span(self) -> Any:
        """Canted span b = b_y / cos(Gamma)."""
        return self.span_projected / np.cosd(self.planform.dihedral_deg)

    @property
    def semispan_projected(self) -> Any:
        return self.span_projected / 2

    @property
    def wing_area(self) -> Any:
        return self.span * self.chord

    @property
    def aspect_ratio(self) -> Any:
        return self.span / self.chord

    @property
    def htail_chord(self) -> Any:
        return self.htail_span / self.planform.htail_aspect_ratio

    @property
    def htail_area(self) -> Any:
        return self.htail_span * self.htail_chord

    @property
    def vtail_chord(self) -> Any:
        return self.vtail_height / self.planform.vtail_aspect_ratio

    @property
    def vtail_area(self) -> Any:
        return self.vtail_height * self.vtail_chord

    @property
    def htail_le_x(self) -> Any:
        # The tail arm runs from the wing root leading edge to the tail leading edge: with the boom
        # ending at the elevator hinge this gives l_b = 0.564 m for the design of Table 5.1, and it
        # matches the manufactured glider (tail leading edge 0.403 m aft, boom end at its hinge line).
        return self.tail_arm

    @property
    def vtail_le_x(self) -> Any:
        return self.tail_arm

    @property
    def boom_end_x(self) -> Any:
        return self.htail_le_x + (1 - self.planform.elevator_chord_fraction) * self.htail_chord

    @property
    def boom_length(self) -> Any:
        return self.boom_end_x - self.planform.nose_station_m

    @property
    def wing_root_z(self) -> float:
        return self.planform.wing_root_height_m

    def wing_z(self, y: Any) -> Any:
        """Height of the wing chord plane at projected spanwise station y."""
        return self.wing_root_z + np.abs(y) * self.dihedral_tan

    def htail_volume(self) -> Any:
        return self.htail_area * self.tail_arm / (self.wing_area * self.chord)

    def vtail_volume(self) -> Any:
        return self.vtail_area * self.tail_arm / (self.wing_area * self.span)


def wing_stations(planform: Planform) -> list[float]:
    """Spanwise cross-section stations (fractions of the semispan), with breaks at the aileron ends.

    The panels are shared out between the inboard, aileron and outboard parts in proportion
    to their lengths (7 sections give 0, 0.15, 0.30, 0.48, 0.67, 0.85, 1).
    """
    a0, a1 = planform.aileron_span_fraction.lower, planform.aileron_span_fraction.upper
    lengths = [a0, a1 - a0, 1.0 - a1]
    n_panels = planform.wing_sections - 1
    counts = [max(1, round(n_panels * length)) if length > 0 else 0 for length in lengths]
    panel = lambda k: lengths[k] / counts[k] if counts[k] else 0.0  # noqa: E731
    while sum(counts) > n_panels:
        k = min((k for k in range(3) if counts[k] > 1), key=panel)
        counts[k] -= 1
    while sum(counts) < n_panels:
        counts[max(range(3), key=panel)] += 1
    stations = [0.0]
    for start, length, count in zip((0.0, a0, a1), lengths, counts):
        stations += [start + length * (k + 1) / count for k in range(count)]
    return stations


@lru_cache(maxsize=8)
def airfoil(name: str) -> asb.Airfoil:
    return asb.Airfoil(name)


def build_airplane(
    geometry: Geometry,
    aileron_deg: Any = 0.0,
    elevator_deg: Any = 0.0,
    rudder_deg: Any = 0.0,
    incidence_deg: Any = 0.0,
    xyz_ref: tuple[Any, Any, Any] = (0.0, 0.0, 0.0),
) -> asb.Airplane:
    """The AeroSandbox airplane: dihedral wing with ailerons, horizontal tail with elevator, fin with rudder, boom.

    Deflections follow AeroSandbox's sign convention (trailing edge down positive; the aileron is
    antisymmetric). ``incidence_deg`` rotates the whole wing relative to the tail (a rigging error).
    """
    planform = geometry.planform
    section = airfoil(planform.airfoil)
    a0, a1 = planform.aileron_span_fraction.lower, planform.aileron_span_fraction.upper
    eps = 1e-9
    wing_xsecs = []
    for eta in wing_stations(planform):
        y = eta * geometry.semispan_projected
        surfaces = []
        if a0 - eps <= eta < a1 - eps:
            surfaces = [
                asb.ControlSurface(
                    name="aileron", symmetric=False, deflection=aileron_deg, hinge_point=1 - planform.aileron_chord_fraction
                )
            ]
        wing_xsecs.append(
            asb.WingXSec(
                xyz_le=[0.0, y, geometry.wing_z(y)],
                chord=geometry.chord,
                twist=incidence_deg,
                airfoil=section,
                control_surfaces=surfaces,
            )
        )
    wing = asb.Wing(name="wing", symmetric=True, xsecs=wing_xsecs)

    tail_etas = [k / (planform.tail_sections - 1) for k in range(planform.tail_sections)]
    elevator = asb.ControlSurface(
        name="elevator", symmetric=True, deflection=elevator_deg, hinge_point=1 - planform.elevator_chord_fraction
    )
    htail = asb.Wing(
        name="htail",
        symmetric=True,
        xsecs=[
            asb.WingXSec(
                xyz_le=[geometry.htail_le_x, eta * geometry.htail_span / 2, 0.0],
                chord=geometry.htail_chord,
                airfoil=section,
                control_surfaces=[elevator],
            )
            for eta in tail_etas
        ],
    )
    rudder = asb.ControlSurface(
        name="rudder", symmetric=True, deflection=rudder_deg, hinge_point=1 - planform.rudder_chord_fraction
    )
    vtail = asb.Wing(
        name="vtail",
        symmetric=False,
        xsecs=[
            asb.WingXSec(
                xyz_le=[geometry.vtail_le_x, 0.0, eta * geometry.vtail_height],
                chord=geometry.vtail_chord,
                airfoil=section,
                control_surfaces=[rudder],
            )
            for eta in tail_etas
        ],
    )
    boom = asb.Fuselage(
        name="boom",
        xsecs=[
            asb.FuselageXSec(xyz_c=[planform.nose_station_m, 0.0, 0.0], radius=planform.boom_radius_m),
            asb.FuselageXSec(xyz_c=[geometry.boom_end_x, 0.0, 0.0], radius=planform.boom_radius_m),
        ],
    )
    return asb.Airplane(name="nausicaa", xyz_ref=list(xyz_ref), wings=[wing, htail, vtail], fuselages=[boom])
