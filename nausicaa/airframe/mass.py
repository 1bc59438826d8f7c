"""Mass, CG and inertia of the as-built glider from its component list (thesis App. E.5.2).

Components are given as in Tables E.23–E.26: a mass and a location in the *build
frame* (x aft from the wing leading edge, y to starboard, z down from the fuselage
rod centreline). A right/left pair is one entry with ``mirrored: true``.

Lumped masses reproduce the thesis mass and CG exactly but not its inertia: the
foam surfaces, the spar, the tapes and the boom carry most of the roll and yaw
inertia in their own extent. Such parts carry ``extent_m`` — the sides of a uniform
cuboid (chordwise, spanwise, thickness) — and optionally ``dihedral_deg``, which
tilts the spanwise side tip-up (mirrored on the port copy). A part with zero extent
is a point mass. Negative masses (foam removed for the spar slot) are allowed.

Results are in body axes (FRD) about the CG: x_b = x_cg - x, y_b = y - y_cg,
z_b = z - z_cg. The product of inertia is the tensor element the thesis uses,
Ixz = -sum(m x_b z_b) (+ the parts' own terms).
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from nausicaa.dynamics.plant import Inertia

Vec3 = tuple[float, float, float]


class Component(BaseModel):
    """One as-built part (or a right/left pair)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str
    mass_g: float
    location_cm: Vec3
    mirrored: bool = False
    extent_m: Vec3 = (0.0, 0.0, 0.0)
    dihedral_deg: float = Field(0.0, ge=-45.0, le=45.0)

    @model_validator(mode="after")
    def _check(self) -> "Component":
        if self.mass_g == 0.0:
            raise ValueError(f"component {self.name!r}: mass_g must be non-zero")
        if self.mirrored and self.location_cm[1] == 0.0:
            raise ValueError(f"component {self.name!r}: a mirrored pair needs a non-zero y location (found 0)")
        if min(self.extent_m) < 0.0:
            raise ValueError(f"component {self.name!r}: extent_m sides must be >= 0; found {self.extent_m}")
        return self

    def copies(self) -> list["PartCopy"]:
        """The physical parts this entry stands for (two for a mirrored pair)."""
        x, y, z = (c / 100.0 for c in self.location_cm)
        sides = (1.0, -1.0) if self.mirrored else (1.0,)
        # A port-side copy tilts its span side the mirrored way.
        return [
            PartCopy(self.name, self.mass_g / 1000.0, np.array([x, side * y, z]), self.extent_m,
                     self.dihedral_deg * (-1.0 if side * y < 0 else 1.0))
            for side in sides
        ]


class PartCopy:
    """A single physical part: mass, build-frame centre, cuboid extent, dihedral of its span axis."""

    def __init__(self, name: str, mass_kg: float, centre_build_m: np.ndarray, extent_m: Vec3, dihedral_deg: float):
        self.name = name
        self.mass_kg = mass_kg
        self.centre_build_m = centre_build_m
        self.extent_m = np.asarray(extent_m, dtype=float)
        self.dihedral_deg = dihedral_deg

    def own_inertia_body(self) -> np.ndarray:
        """Inertia of the cuboid about its own centre, body axes (zero for a point mass)."""
        a, b, c = self.extent_m
        local = self.mass_kg / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
        gamma = math.radians(self.dihedral_deg)
        # The span side points to starboard and tilts tip-up (body z is down): (0, cos, -sin).
        span = np.array([0.0, math.cos(gamma), -math.sin(gamma)])
        chord = np.array([1.0, 0.0, 0.0])
        rotation = np.column_stack([chord, span, np.cross(chord, span)])
        return rotation @ local @ rotation.T


class PointMassInertia(BaseModel):
    """The inertia the parts' centres alone give (may be singular, e.g. for parts on one line)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    Ixx: float
    Iyy: float
    Izz: float
    Ixz: float


class ComponentMass(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str
    mass_kg: float
    position_body_m: Vec3  # centre relative to the CG, body axes


class MassProperties(BaseModel):
    """The ``mass_properties.json`` artefact."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    mass_kg: float
    cg_build_m: Vec3
    cg_x_from_le_m: float
    cg_z_from_rod_m: float
    inertia: Inertia
    Ixy: float
    Iyz: float
    lumped_inertia: PointMassInertia  # point masses only: what the distributed bodies add is inertia - lumped
    parts: tuple[ComponentMass, ...]


def mass_properties(components: list[Component] | tuple[Component, ...]) -> MassProperties:
    """Total mass, CG (build frame) and the body-axis inertia tensor about the CG."""
    parts = [part for component in components for part in component.copies()]
    masses = np.array([part.mass_kg for part in parts])
    centres = np.array([part.centre_build_m for part in parts])
    total = float(masses.sum())
    if total <= 0.0:
        raise ValueError(f"total mass must be positive; the components sum to {total * 1000:.3f} g")
    cg = masses @ centres / total
    positions = build_to_body(centres, cg)
    lumped = _point_mass_tensor(masses, positions)
    tensor = lumped + sum(part.own_inertia_body() for part in parts)
    return MassProperties(
        mass_kg=total,
        cg_build_m=tuple(cg),
        cg_x_from_le_m=float(cg[0]),
        cg_z_from_rod_m=float(cg[2]),
        inertia=_inertia(tensor),
        Ixy=float(tensor[0, 1]),
        Iyz=float(tensor[1, 2]),
        lumped_inertia=PointMassInertia(Ixx=lumped[0, 0], Iyy=lumped[1, 1], Izz=lumped[2, 2], Ixz=lumped[0, 2]),
        parts=tuple(
            ComponentMass(name=part.name, mass_kg=part.mass_kg, position_body_m=tuple(position))
            for part, position in zip(parts, positions)
        ),
    )


def build_to_body(points_build_m: np.ndarray, cg_build_m: np.ndarray) -> np.ndarray:
    """Build-frame points (x aft, y starboard, z down) -> body axes from the CG (x forward)."""
    p = np.asarray(points_build_m, dtype=float) - np.asarray(cg_build_m, dtype=float)
    return p * np.array([-1.0, 1.0, 1.0])


def _point_mass_tensor(masses: np.ndarray, positions: np.ndarray) -> np.ndarray:
    squared = np.einsum("i,ij,ij->i", masses, positions, positions)
    return np.eye(3) * squared.sum() - np.einsum("i,ij,ik->jk", masses, positions, positions)


def _inertia(tensor: np.ndarray) -> Inertia:
    if np.linalg.eigvalsh(tensor).min() <= 0.0:
        raise ValueError(f"the components give a singular inertia tensor (diagonal {np.diag(tensor).tolist()}); "
                         "a glider needs mass off every axis")
    return Inertia(Ixx=float(tensor[0, 0]), Iyy=float(tensor[1, 1]), Izz=float(tensor[2, 2]), Ixz=float(tensor[0, 2]))
