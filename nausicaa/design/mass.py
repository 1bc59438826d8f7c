"""Mass, centre of gravity and inertia from the materials and onboard items (Tables E.9, E.10, E.17).

Every part is a uniform body (a surface, a strip of tape, a tube) or a lumped item, described by its
mass and the mean of x, z and of the second moments over its volume; port/starboard pairs are
summed, so the lateral CG is zero by construction. The glue allowance is a fixed fraction of all
other mass, spread like it (it scales the moments and leaves the CG where it is).

Works on floats and CasADi symbols alike.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import aerosandbox.numpy as np

from nausicaa.design.geometry import Geometry
from nausicaa.design.params import MASS_GROUPS, Materials, OnboardItem, Onboard


@dataclass(frozen=True)
class Part:
    """One mass element: its mass and the means over it of x, z, x², y², z² and xz (geometry axes)."""

    name: str
    group: str
    mass: Any
    x: Any
    z: Any
    xx: Any
    yy: Any
    zz: Any
    xz: Any


def _uniform(a: Any, b: Any) -> tuple[Any, Any]:
    """Mean and mean square of a variable spread uniformly over [a, b]."""
    return (a + b) / 2, (a * a + a * b + b * b) / 3


def point(name: str, group: str, mass: Any, x: Any, y: Any, z: Any) -> Part:
    return Part(name, group, mass, x, z, x * x, y * y, z * z, x * z)


def spanwise(name: str, group: str, mass: Any, x: tuple[Any, Any], y: tuple[Any, Any], z_root: Any, slope: Any) -> Part:
    """A uniform surface or strip over chordwise [x0, x1] and spanwise |y| in [y0, y1], z = z_root + slope |y|."""
    x_mean, x_square = _uniform(*x)
    y_mean, y_square = _uniform(*y)
    z_mean = z_root + slope * y_mean
    z_square = z_root * z_root + 2 * z_root * slope * y_mean + slope * slope * y_square
    return Part(name, group, mass, x_mean, z_mean, x_square, y_square, z_square, x_mean * z_mean)


def upright(name: str, group: str, mass: Any, x: tuple[Any, Any], z: tuple[Any, Any]) -> Part:
    """A uniform surface, strip or rod in the symmetry plane over chordwise [x0, x1] and height [z0, z1]."""
    x_mean, x_square = _uniform(*x)
    z_mean, z_square = _uniform(*z)
    return Part(name, group, mass, x_mean, z_mean, x_square, 0.0, z_square, x_mean * z_mean)


def tube_line_density(tube) -> float:
    """Mass per unit length of a round tube, kg/m."""
    return tube.density_kgm3 * np.pi / 4 * (tube.outer_diameter_m**2 - tube.inner_diameter_m**2)


def structural_parts(geometry: Geometry, materials: Materials) -> list[Part]:
    """Foam surfaces, spar, reinforcing tape, spar slot and boom: the parts whose mass the geometry sets."""
    g = geometry
    wing, tail, tape = materials.wing_foam, materials.tail_foam, materials.tape
    s = g.semispan_projected
    slope = g.dihedral_tan
    x_spar = g.planform.spar_chord_fraction * g.chord
    tape_line = tape.areal_density_kgm2 * tape.width_m
    surfaces, reinforcement = MASS_GROUPS[0], MASS_GROUPS[1]
    htail_x = (g.htail_le_x, g.htail_le_x + g.htail_chord)
    vtail_x = (g.vtail_le_x, g.vtail_le_x + g.vtail_chord)
    htail_spar_x = g.htail_le_x + g.planform.spar_chord_fraction * g.htail_chord
    vtail_spar_x = g.vtail_le_x + g.planform.spar_chord_fraction * g.vtail_chord
    slot_area = materials.wing_spar.outer_diameter_m**2  # square slot cut for the spar, through the span
    return [
        spanwise("wing foam", surfaces, wing.density_kgm3 * wing.thickness_m * g.wing_area, (0.0, g.chord), (0.0, s), g.wing_root_z, slope),
        spanwise("horizontal tail foam", surfaces, tail.density_kgm3 * tail.thickness_m * g.htail_area, htail_x, (0.0, g.htail_span / 2), 0.0, 0.0),
        upright("vertical tail foam", surfaces, tail.density_kgm3 * tail.thickness_m * g.vtail_area, vtail_x, (0.0, g.vtail_height)),
        spanwise("wing spar", reinforcement, tube_line_density(materials.wing_spar) * g.span, (x_spar, x_spar), (0.0, s), g.wing_root_z, slope),
        spanwise("spar slot (removed foam)", reinforcement, -wing.density_kgm3 * slot_area * g.span, (x_spar, x_spar), (0.0, s), g.wing_root_z, slope),
        # Tape on both faces along the wing spar and the horizontal-tail span, both sides of the fin:
        # the same strips give the surfaces their bending stiffness in structure.py.
        spanwise("wing tape", reinforcement, 2 * tape_line * g.span, (x_spar, x_spar), (0.0, s), g.wing_root_z, slope),
        spanwise("horizontal tail tape", reinforcement, 2 * tape_line * g.htail_span, (htail_spar_x, htail_spar_x), (0.0, g.htail_span / 2), 0.0, 0.0),
        upright("vertical tail tape", reinforcement, 2 * tape_line * g.vtail_height, (vtail_spar_x, vtail_spar_x), (0.0, g.vtail_height)),
        upright("boom", MASS_GROUPS[3], tube_line_density(materials.boom) * g.boom_length, (g.planform.nose_station_m, g.boom_end_x), (0.0, 0.0)),
    ]


def onboard_part(item: OnboardItem, geometry: Geometry, body_shift: float = 0.0) -> Part:
    """An onboard item at its station; a mirrored pair counts twice its mass."""
    g = geometry
    if item.anchor == "wing":
        y = item.y * g.semispan_projected
        x, z = item.x * g.chord, g.wing_z(y) + item.z
    elif item.anchor == "tail":
        x, y, z = g.htail_le_x + item.x, item.y, item.z
    else:
        x, y, z = item.x + body_shift, item.y, item.z
    count = 2 if item.mirrored else 1
    return point(item.name, item.group, count * item.mass_g / 1000.0, x, y, z)


@dataclass(frozen=True)
class MassProperties:
    """Total mass, CG and inertia about the CG (geometry axes), and the mass by group (Table E.13)."""

    mass: Any
    x_cg: Any
    z_cg: Any
    Ixx: Any
    Iyy: Any
    Izz: Any
    Ixz: Any
    groups: dict[str, Any]


def mass_properties(geometry: Geometry, materials: Materials, onboard: Onboard) -> MassProperties:
    parts = structural_parts(geometry, materials) + [onboard_part(item, geometry, onboard.body_station_shift_m) for item in onboard.items]
    return combine(parts, materials.glue_fraction)


def combine(parts: list[Part], glue_fraction: float = 0.0) -> MassProperties:
    bare = sum(part.mass for part in parts)
    total = bare * (1 + glue_fraction)
    x_cg = sum(p.mass * p.x for p in parts) / bare
    z_cg = sum(p.mass * p.z for p in parts) / bare
    scale = 1 + glue_fraction

    def moment(attribute: str) -> Any:
        return scale * sum(p.mass * getattr(p, attribute) for p in parts)

    xx, yy, zz, xz = moment("xx"), moment("yy"), moment("zz"), moment("xz")
    groups = {name: sum(p.mass for p in parts if p.group == name) for name in MASS_GROUPS[:-1]}
    groups[MASS_GROUPS[-1]] = bare * glue_fraction
    return MassProperties(
        mass=total,
        x_cg=x_cg,
        z_cg=z_cg,
        Ixx=yy + zz - total * z_cg**2,
        Iyy=xx + zz - total * (x_cg**2 + z_cg**2),
        Izz=xx + yy - total * x_cg**2,
        # Body axes (x forward, z down) flip both x and z, so the product keeps its sign.
        Ixz=xz - total * x_cg * z_cg,
        groups=groups,
    )
