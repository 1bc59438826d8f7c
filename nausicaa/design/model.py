"""The sizing model: one function from (decision vector, perturbation) to every quantity of chapter 5.

``evaluate`` composes geometry, mass, AeroBuildup aerodynamics, trim residuals, static margin,
tail volumes, the roll time constant (5.4), tip deflections (5.3), hinge moments and the
objective terms (5.2). It is written once in ``aerosandbox.numpy`` and traced into a CasADi
``Function`` by ``SizingModel``, which the optimiser, the trim solver, the scenarios and the
sensitivities all call: one model, evaluated the same way everywhere.

Decision vector z (5.1): alpha, aileron, elevator, rudder (deg, commanded), b_y, c, l_t, b_H, h_V (m).
Perturbation w (Table E.5): the multiplicative ones are 1 and the others 0 at nominal.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import aerosandbox as asb
import aerosandbox.numpy as np
import casadi
import numpy

from nausicaa.design.geometry import Geometry, build_airplane
from nausicaa.design.hinge import flap_hinge_derivatives
from nausicaa.design.mass import mass_properties
from nausicaa.design.params import SizingParams
from nausicaa.design.structure import htail_deflection, wing_deflection

DESIGN_VARIABLES = (
    "alpha_deg",
    "aileron_deg",
    "elevator_deg",
    "rudder_deg",
    "span_projected_m",
    "chord_m",
    "tail_arm_m",
    "htail_span_m",
    "vtail_height_m",
)
GEOMETRY_VARIABLES = DESIGN_VARIABLES[4:]
PERTURBATIONS = (
    "mass_scale",
    "cg_shift_mac",
    "incidence_deg",
    "control_effectiveness",
    "control_bias_deg",
    "inertia_scale",
    "stiffness_scale",
    "gust_mps",
    "turn_gust_mps",
    "drag_scale",
)
NOMINAL = numpy.array([1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0])

# The stability derivatives the optimisation needs (SM from alpha, tau_roll from p) and the full set reported.
CORE_DERIVATIVES = ("alpha", "p")
ALL_DERIVATIVES = ("alpha", "beta", "p", "q", "r")


def geometry_of(z: Sequence[Any], params: SizingParams) -> Geometry:
    return Geometry(*z[4:9], planform=params.planform)


def evaluate(z: Sequence[Any], w: Sequence[Any], params: SizingParams, derivatives: Sequence[str] = CORE_DERIVATIVES) -> dict[str, Any]:
    """Every sizing quantity at decision vector z under perturbation w (floats or CasADi symbols)."""
    alpha, aileron_cmd, elevator_cmd, rudder_cmd = z[0], z[1], z[2], z[3]
    mass_scale, cg_shift, incidence, effectiveness, bias, inertia_scale, stiffness_scale, gust, turn_gust, drag_scale = w
    mission, limits, weights = params.mission, params.limits, params.objective
    geometry = geometry_of(z, params)
    out: dict[str, Any] = {}

    # Mass and CG (Table E.13); the perturbations move the CG by a fraction of the MAC and scale the mass.
    props = mass_properties(geometry, params.materials, params.onboard)
    mass = props.mass * mass_scale
    weight = mass * mission.gravity_mps2
    x_cg = props.x_cg + cg_shift * geometry.chord
    out.update(mass_kg=mass, x_cg_m=x_cg, z_cg_m=props.z_cg)
    out.update(Ixx=props.Ixx * inertia_scale, Iyy=props.Iyy * inertia_scale, Izz=props.Izz * inertia_scale, Ixz=props.Ixz * inertia_scale)
    for k, value in enumerate(props.groups.values()):
        out[f"group_{k}_kg"] = value * mass_scale

    # Aerodynamics at the sizing point. Surfaces move by effectiveness * (command + neutral bias).
    actual = lambda command: effectiveness * (command + bias)  # noqa: E731
    airplane = build_airplane(
        geometry,
        aileron_deg=actual(aileron_cmd),
        elevator_deg=actual(elevator_cmd),
        rudder_deg=actual(rudder_cmd),
        incidence_deg=incidence,
        xyz_ref=(x_cg, 0.0, props.z_cg),
    )
    atmosphere = asb.Atmosphere(altitude=mission.altitude_m)
    op_point = asb.OperatingPoint(atmosphere=atmosphere, velocity=mission.speed_mps, alpha=alpha)
    flags = {name: name in derivatives for name in ALL_DERIVATIVES}
    aero = asb.AeroBuildup(airplane, op_point).run_with_stability_derivatives(**flags)
    a = {key: _scalar(value) for key, value in aero.items() if key[:1] in ("C", "L", "x")}

    q = op_point.dynamic_pressure()
    area, span, chord = geometry.wing_area, geometry.span, geometry.chord
    drag_coefficient = a["CD"] * drag_scale
    out.update(CL=a["CL"], CD=drag_coefficient, Cm=a["Cm"], Cl=a["Cl"], Cn=a["Cn"], CY=a["CY"])
    out.update(lift_N=a["L"], weight_N=weight, lift_residual=(a["L"] - weight) / weight)
    for name, suffix in (("alpha", "a"), ("beta", "b"), ("p", "p"), ("q", "q"), ("r", "r")):
        if flags[name]:
            for coefficient in ("CL", "CD", "CY", "Cl", "Cm", "Cn"):
                out[coefficient + suffix] = a[coefficient + suffix]
    if flags["alpha"]:
        out["x_np_m"] = a["x_np"]
        out["static_margin"] = -a["Cma"] / a["CLa"]

    # Performance (Table E.12): level-flight sink V D / L, glide ratio, wing loading, Reynolds number.
    out["LD"] = a["CL"] / drag_coefficient
    out["sink_mps"] = mission.speed_mps / out["LD"]
    out["wing_loading_Nm2"] = weight / area
    out["reynolds"] = op_point.reynolds(chord)
    out["dynamic_pressure_Pa"] = q
    out["htail_volume"] = geometry.htail_volume()
    out["vtail_volume"] = geometry.vtail_volume()
    out["boom_length_m"] = geometry.boom_length
    out["alpha_wing_deg"] = alpha + incidence
    out["gust_alpha_deg"] = np.arctan2d(gust, mission.speed_mps)
    out["turn_gust_alpha_deg"] = np.arctan2d(turn_gust, mission.turn_speed_mps)
    if flags["p"]:
        # Eq. (5.4) as the thesis writes it, with the projected span.
        out["roll_time_s"] = 2 * out["Ixx"] * mission.speed_mps / (q * area * geometry.span_projected**2 * np.abs(a["Clp"]))

    # Structure (5.3).
    wing = wing_deflection(geometry, weight, params.materials, limits, stiffness_scale)
    htail = htail_deflection(geometry, weight, params.materials, limits, stiffness_scale)
    out.update(wing_deflection_m=wing.deflection, wing_deflection_allowed_m=wing.allowed, wing_penalty=wing.penalty)
    out.update(htail_deflection_m=htail.deflection, htail_deflection_allowed_m=htail.allowed, htail_penalty=htail.penalty)

    out.update(hinge_moments(geometry, q, alpha + incidence, alpha, actual(aileron_cmd), actual(elevator_cmd), actual(rudder_cmd), params))
    out["servo_utilisation"] = np.fmax(np.fmax(out["hinge_aileron_Nm"], out["hinge_elevator_Nm"]), out["hinge_rudder_Nm"]) / params.onboard.servo_torque_Nm

    # Objective (5.2) with the Table E.3 weights.
    trim_effort = elevator_cmd**2 + weights.trim_rudder_factor * rudder_cmd**2 + weights.trim_aileron_factor * aileron_cmd**2
    out["J_sink"] = weights.sink * out["sink_mps"] / weights.sink_scale_mps
    out["J_mass"] = weights.mass * mass / weights.mass_scale_kg
    out["J_trim"] = weights.trim * trim_effort / weights.trim_scale_deg**2
    out["J_wing"] = weights.wing_deflection * wing.penalty
    out["J_htail"] = weights.htail_deflection * htail.penalty
    if flags["p"]:
        out["J_roll"] = weights.roll_time * out["roll_time_s"] / weights.roll_time_scale_s
        out["J"] = out["J_sink"] + out["J_mass"] + out["J_trim"] + out["J_wing"] + out["J_htail"] + out["J_roll"]
    return out


def hinge_moments(geometry: Geometry, q: Any, alpha_wing_deg: Any, alpha_tail_deg: Any, aileron: Any, elevator: Any, rudder: Any, params: SizingParams) -> dict[str, Any]:
    """Largest hinge moment per servo (N m); the tail sees the free-stream angle (AeroBuildup has no downwash)."""
    planform = params.planform
    rad = numpy.pi / 180

    def moment(chord_fraction: float, surface_chord: Any, flap_span: Any, alpha_deg: Any, deflection_deg: Any) -> Any:
        c_h_alpha, c_h_delta = flap_hinge_derivatives(chord_fraction)
        flap_chord = chord_fraction * surface_chord
        return q * flap_span * flap_chord**2 * np.abs(c_h_alpha * alpha_deg * rad + c_h_delta * deflection_deg * rad)

    aileron_span = planform.aileron_span_fraction.width * geometry.semispan_projected / np.cosd(planform.dihedral_deg)
    aileron_chord = planform.aileron_chord_fraction
    return {
        "hinge_aileron_Nm": np.fmax(
            moment(aileron_chord, geometry.chord, aileron_span, alpha_wing_deg, aileron),
            moment(aileron_chord, geometry.chord, aileron_span, alpha_wing_deg, -aileron),
        ),
        # One servo drives both elevator halves.
        "hinge_elevator_Nm": moment(planform.elevator_chord_fraction, geometry.htail_chord, geometry.htail_span, alpha_tail_deg, elevator),
        "hinge_rudder_Nm": moment(planform.rudder_chord_fraction, geometry.vtail_chord, geometry.vtail_height, 0.0, rudder),
    }


def _scalar(value: Any) -> Any:
    """AeroBuildup returns length-1 arrays for scalar inputs; CasADi values pass through."""
    if isinstance(value, numpy.ndarray) and value.size == 1:
        return value.reshape(())[()]
    return value


@dataclass
class SizingModel:
    """``evaluate`` traced once into a CasADi Function: f(z, w) -> every output, by name."""

    params: SizingParams
    derivatives: tuple[str, ...] = CORE_DERIVATIVES

    @cached_property
    def _traced(self) -> tuple[casadi.Function, tuple[str, ...]]:
        z = casadi.MX.sym("z", len(DESIGN_VARIABLES))
        w = casadi.MX.sym("w", len(PERTURBATIONS))
        with warnings.catch_warnings():
            # AeroSandbox calls a few numpy functions on CasADi values; the results are right, the notice is noise.
            warnings.simplefilter("ignore", FutureWarning)
            outputs = evaluate([z[i] for i in range(z.shape[0])], [w[i] for i in range(w.shape[0])], self.params, self.derivatives)
        names = tuple(outputs)
        function = casadi.Function("sizing_model", [z, w], [casadi.vertcat(*[outputs[n] for n in names])], ["z", "w"], ["y"])
        return function, names

    def serves(self, params: SizingParams) -> bool:
        """True when params differ from the model's only in solver, scenario or sensitivity settings."""
        workflow_only = {"solver": params.solver, "robustness": params.robustness, "sensitivity": params.sensitivity}
        return self.params.model_copy(update=workflow_only) == params

    @property
    def function(self) -> casadi.Function:
        return self._traced[0]

    @property
    def names(self) -> tuple[str, ...]:
        return self._traced[1]

    def index(self, name: str) -> int:
        return self.names.index(name)

    def symbolic(self, z: Any, w: Any = NOMINAL) -> dict[str, Any]:
        """Outputs as CasADi expressions of (symbolic) z and w, e.g. Opti variables."""
        y = self.function(z, w)
        return {name: y[k] for k, name in enumerate(self.names)}

    def __call__(self, z: Sequence[float], w: Sequence[float] = NOMINAL) -> dict[str, float]:
        y = numpy.asarray(self.function(numpy.asarray(z, float), numpy.asarray(w, float))).ravel()
        return {name: float(y[k]) for k, name in enumerate(self.names)}
