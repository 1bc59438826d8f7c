"""The strip model's small-angle lift slope and pitch stiffness beside AeroSandbox on the same geometry.

The thesis strip model has no downwash at the tail and uses the lifting-line slope 2πAR/(AR+2);
AeroSandbox's vortex lattice resolves both, AeroBuildup uses its own empirical build-up. The
numbers are printed (run with -s) and summarised in the issue report.
"""

from __future__ import annotations

import math

import aerosandbox as asb
import numpy as np
import pytest

from nausicaa.dynamics import batch
from nausicaa.dynamics.packing import pack_plant

DIHEDRAL = math.radians(4.64)
CG_GEOMETRY_AXES = [0.1055, 0.0, 0.008037]  # AeroSandbox geometry axes: x aft, z up, from the wing root LE
SPEED = 6.5


def _section(le, chord, twist=0.0):
    return asb.WingXSec(xyz_le=le, chord=chord, twist=twist, airfoil=asb.Airfoil("naca0002"))


def as_built_airplane(with_tails: bool = True) -> asb.Airplane:
    half = 0.382
    wings = [asb.Wing(name="wing", symmetric=True, xsecs=[
        _section([0.0, 0.0, 0.0115], 0.165),
        _section([0.0, half * math.cos(DIHEDRAL), 0.0115 + half * math.sin(DIHEDRAL)], 0.165)])]
    if with_tails:
        wings += [
            asb.Wing(name="horizontal tail", symmetric=True, xsecs=[
                _section([0.40325, 0.0, -0.006], 0.091, -3.0), _section([0.40325, 0.182, -0.006], 0.091, -3.0)]),
            asb.Wing(name="vertical tail", xsecs=[
                _section([0.41825, 0.0, 0.005], 0.059), _section([0.41825, 0.0, 0.124], 0.059)]),
        ]
    return asb.Airplane(name="as built", xyz_ref=CG_GEOMETRY_AXES, wings=wings, s_ref=0.12606, c_ref=0.165, b_ref=0.764)


def aerosandbox_slopes(airplane: asb.Airplane, method: str) -> tuple[float, float]:
    values = []
    for alpha in (-1.0, 1.0):
        op = asb.OperatingPoint(velocity=SPEED, alpha=alpha)
        analysis = (asb.VortexLatticeMethod(airplane, op, spanwise_resolution=12, chordwise_resolution=8)
                    if method == "vlm" else asb.AeroBuildup(airplane, op))
        result = analysis.run()
        values.append((float(np.squeeze(result["CL"])), float(np.squeeze(result["Cm"]))))
    (cl1, cm1), (cl2, cm2) = values
    return (cl2 - cl1) / math.radians(2.0), (cm2 - cm1) / math.radians(2.0)


def strip_model_slopes(plant) -> tuple[float, float]:
    packed = pack_plant(plant)
    s_ref, c_ref = plant.reference.s_ref_m2, plant.reference.c_ref_m
    values = []
    for alpha in (-math.radians(1.0), math.radians(1.0)):
        x = np.zeros(15)
        x[6], x[8] = SPEED * math.cos(alpha), SPEED * math.sin(alpha)
        out = np.zeros((1, 6))
        batch.loads(x[None], np.zeros((1, packed.strips.shape[0] + 1, 3)), packed.scalars[None], packed.strips[None],
                    packed.terms[None], np.array([0]), np.array([0]), out)
        fx, _, fz, _, pitch, _ = out[0]
        qs = 0.5 * plant.aero.rho_kgpm3 * SPEED**2 * s_ref
        values.append(((-fz * math.cos(alpha) + fx * math.sin(alpha)) / qs, pitch / (qs * c_ref)))
    (cl1, cm1), (cl2, cm2) = values
    return (cl2 - cl1) / math.radians(2.0), (cm2 - cm1) / math.radians(2.0)


@pytest.fixture(scope="module")
def references():
    return {method: aerosandbox_slopes(as_built_airplane(), method) for method in ("vlm", "buildup")}


def test_lift_slope_of_the_strip_model_is_within_a_quarter_of_aerosandbox(plant, references):
    ours, ours_cm = strip_model_slopes(plant)
    print(f"\n{'':>22} {'CL_alpha /rad':>14} {'Cm_alpha /rad':>14}")
    print(f"{'strip model (ours)':>22} {ours:14.3f} {ours_cm:14.3f}")
    for method, (cl, cm) in references.items():
        print(f"{'AeroSandbox ' + method:>22} {cl:14.3f} {cm:14.3f}   (CL_alpha ours {100 * (ours / cl - 1):+.0f} %)")
        assert ours == pytest.approx(cl, rel=0.25)


def test_strip_wing_alone_has_the_lifting_line_slope_a_little_above_the_vortex_lattice(plant):
    wing_only = plant.model_copy(update={"strips": tuple(s for s in plant.strips if s.surface == "wing"),
                                         "residuals": plant.residuals.model_copy(update={"cm_attached": 0.0})})
    ours, _ = strip_model_slopes(wing_only)
    aspect_ratio = 0.764 / 0.165
    lifting_line = 2 * math.pi * aspect_ratio / (aspect_ratio + 2) * math.cos(DIHEDRAL) ** 2
    vlm, _ = aerosandbox_slopes(as_built_airplane(with_tails=False), "vlm")
    print(f"\nwing alone: strips {ours:.3f}, lifting line {lifting_line:.3f}, AeroSandbox VLM {vlm:.3f} /rad")
    assert ours == pytest.approx(lifting_line, rel=0.01)
    assert vlm < ours < 1.15 * vlm


def test_the_strip_model_is_statically_stable_without_the_tail_downwash_the_lattice_sees(plant, references):
    # A finding, not a tuning target: with the CG at 64 % MAC the vortex lattice, which sees the
    # wing's downwash at the tail, puts the neutral point ahead of the CG; the strip model (no
    # downwash) and AeroBuildup keep it behind.
    _, ours_cm = strip_model_slopes(plant)
    assert ours_cm < 0.0
    assert references["buildup"][1] < 0.0
    assert references["vlm"][1] > ours_cm
