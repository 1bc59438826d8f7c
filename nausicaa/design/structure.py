"""Cantilever tip deflection of each surface half and the softplus penalty of eq. (5.3).

Each half of the wing and of the horizontal tail is a root-fixed cantilever under a uniform
load lambda: delta = lambda l^4 / (8 EI), allowed delta_allow = 0.08 l. The bending stiffness
adds the foam plate, the spar tube (wing only) and the two tape strips on the faces (parallel
axis at half the foam thickness). The design load is the wing's own pressure W/S: lambda is
W/S times the local chord, on the wing and on the tail alike.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import aerosandbox.numpy as np

from nausicaa.design.geometry import Geometry
from nausicaa.design.params import Foam, Limits, Materials, Tape, Tube


def tube_bending_stiffness(tube: Tube) -> float:
    return tube.modulus_Pa * np.pi / 64 * (tube.outer_diameter_m**4 - tube.inner_diameter_m**4)


def plate_bending_stiffness(foam: Foam, chord: Any) -> Any:
    return foam.modulus_Pa * chord * foam.thickness_m**3 / 12


def face_tape_bending_stiffness(tape: Tape, foam: Foam) -> float:
    """Two tape strips, one on each face, at the foam's half thickness from the neutral axis."""
    arm = foam.thickness_m / 2 + tape.thickness_m / 2
    return 2 * tape.modulus_Pa * tape.width_m * tape.thickness_m * arm**2


def softplus(x: Any, sharpness: float) -> Any:
    """sp_k(x) = ln(1 + exp(k x)) / k, written to stay finite for large k x."""
    kx = sharpness * x
    return (np.fmax(kx, 0) + np.log(1 + np.exp(-np.abs(kx)))) / sharpness


@dataclass(frozen=True)
class TipDeflection:
    deflection: Any  # m
    allowed: Any  # m
    penalty: Any  # P of eq. (5.3)

    @property
    def ratio(self) -> Any:
        return self.deflection / self.allowed


def tip_deflection(load_per_span: Any, half_span: Any, stiffness: Any, limits: Limits) -> TipDeflection:
    deflection = load_per_span * half_span**4 / (8 * stiffness)
    allowed = limits.deflection_allowance * half_span
    penalty = softplus(deflection - allowed, limits.softplus_sharpness_per_m) / allowed
    return TipDeflection(deflection, allowed, penalty)


def wing_deflection(geometry: Geometry, weight: Any, materials: Materials, limits: Limits, stiffness_scale: Any = 1.0) -> TipDeflection:
    stiffness = (
        tube_bending_stiffness(materials.wing_spar)
        + plate_bending_stiffness(materials.wing_foam, geometry.chord)
        + face_tape_bending_stiffness(materials.tape, materials.wing_foam)
    ) * stiffness_scale
    load = weight / geometry.wing_area * geometry.chord
    return tip_deflection(load, geometry.semispan_projected, stiffness, limits)


def htail_deflection(geometry: Geometry, weight: Any, materials: Materials, limits: Limits, stiffness_scale: Any = 1.0) -> TipDeflection:
    stiffness = (
        plate_bending_stiffness(materials.tail_foam, geometry.htail_chord)
        + face_tape_bending_stiffness(materials.tape, materials.tail_foam)
    ) * stiffness_scale
    load = weight / geometry.wing_area * geometry.htail_chord
    return tip_deflection(load, geometry.htail_span / 2, stiffness, limits)
