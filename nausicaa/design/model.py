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
    mass_scale, cg_shift, incidence, effectiveness, bias, inertia_scale, stiffness_scale, gust, turn_gust, drag_scale = w
    geometry = geometry_of(z, params)
    # Surfaces move by effectiveness * (command + neutral bias).
    commands = [effectiveness * (command + bias) for command in z[1:4]]
    out = mass_outputs(geometry, params, mass_scale, cg_shift, inertia_scale)
    out.update(aero_outputs(geometry, z[0], commands, incidence, drag_scale, out, params, derivatives))
    out.update(performance_outputs(geometry, z[0], incidence, gust, turn_gust, out, params))
    out.update(structure_outputs(geometry, z[0], incidence, commands, stiffness_scale, out, params))
    out.update(objective_terms(z, out, params))
    return out


def mass_outputs(geometry: Geometry, params: SizingParams, mass_scale: Any, cg_shift: Any, inertia_scale: Any) -> dict[str, Any]:
    """Mass, CG and inertia (Table E.13); a perturbation scales the mass and moves the CG by a fraction of the MAC."""
    props = mass_properties(geometry, params.materials, params.onboard)
    mass = props.mass * mass_scale
    out = {
        "mass_kg": mass,
        "weight_N": mass * params.mission.gravity_mps2,
        "x_cg_m": props.x_cg + cg_shift * geometry.chord,
        "z_cg_m": props.z_cg,
        "Ixx": props.Ixx * inertia_scale,
        "Iyy": props.Iyy * inertia_scale,
        "Izz": props.Izz * inertia_scale,
        "Ixz": props.Ixz * inertia_scale,
    }
    for k, value in enumerate(props.groups.values()):
        out[f"group_{k}_kg"] = value * mass_scale
    return out


def aero_outputs(geometry, alpha, commands, incidence, drag_scale, mass, params, derivatives) -> dict[str, Any]:
    """AeroBuildup at the sizing point about the CG: coefficients, trim residuals, derivatives, static margin."""
    aileron, elevator, rudder = commands
    airplane = build_airplane(geometry, aileron, elevator, rudder, incidence, xyz_ref=(mass["x_cg_m"], 0.0, mass["z_cg_m"]))
    op_point = asb.OperatingPoint(atmosphere=asb.Atmosphere(altitude=params.mission.altitude_m), velocity=params.mission.speed_mps, alpha=alpha)
    flags = {name: name in derivatives for name in ALL_DERIVATIVES}
    raw = asb.AeroBuildup(airplane, op_point).run_with_stability_derivatives(**flags)
    a = {key: _scalar(value) for key, value in raw.items() if key[:1] in ("C", "L", "x")}
    out = {
        "CL": a["CL"], "CD": a["CD"] * drag_scale, "Cm": a["Cm"], "Cl": a["Cl"], "Cn": a["Cn"], "CY": a["CY"],
        "lift_N": a["L"], "lift_residual": (a["L"] - mass["weight_N"]) / mass["weight_N"],
        "dynamic_pressure_Pa": op_point.dynamic_pressure(), "reynolds": op_point.reynolds(geometry.chord),
    }
    for name, suffix in (("alpha", "a"), ("beta", "b"), ("p", "p"), ("q", "q"), ("r", "r")):
        if flags[name]:
            out.update({coefficient + suffix: a[coefficient + suffix] for coefficient in ("CL", "CD", "CY", "Cl", "Cm", "Cn")})
    if flags["alpha"]:
        out["x_np_m"] = a["x_np"]
        out["static_margin"] = -a["Cma"] / a["CLa"]
    return out


def performance_outputs(geometry, alpha, incidence, gust, turn_gust, out, params) -> dict[str, Any]:
    """Table E.12: level-flight sink V D / L, glide ratio, wing loading, tail volumes, roll time (5.4), gust angles."""
    mission = params.mission
    glide_ratio = out["CL"] / out["CD"]
    result = {
        "LD": glide_ratio,
        "sink_mps": mission.speed_mps / glide_ratio,
        "wing_loading_Nm2": out["weight_N"] / geometry.wing_area,
        "htail_volume": geometry.htail_volume(),
        "vtail_volume": geometry.vtail_volume(),
        "boom_length_m": geometry.boom_length,
        "alpha_wing_deg": alpha + incidence,
        "gust_alpha_deg": np.arctan2d(gust, mission.speed_mps),
        "turn_gust_alpha_deg": np.arctan2d(turn_gust, mission.turn_speed_mps),
    }
    if "Clp" in out:
        # Eq. (5.4) as the thesis writes it, with the projected span.
        q_s = out["dynamic_pressure_Pa"] * geometry.wing_area * geometry.span_projected**2
        result["roll_time_s"] = 2 * out["Ixx"] * mission.speed_mps / (q_s * np.abs(out["Clp"]))
    return result


def structure_outputs(geometry, alpha, incidence, commands, stiffness_scale, out, params) -> dict[str, Any]:
    """Tip deflections and penalties (5.3), hinge moments and the servo-torque utilisation."""
    wing = wing_deflection(geometry, out["weight_N"], params.materials, params.limits, stiffness_scale)
    htail = htail_deflection(geometry, out["weight_N"], params.materials, params.limits, stiffness_scale)
    result = {
        "wing_deflection_m": wing.deflection, "wing_deflection_allowed_m": wing.allowed, "wing_penalty": wing.penalty,
        "htail_deflection_m": htail.deflection, "htail_deflection_allowed_m": htail.allowed, "htail_penalty": htail.penalty,
    }
    result.update(hinge_moments(geometry, out["dynamic_pressure_Pa"], alpha + incidence, alpha, *commands, params))
    largest = np.fmax(np.fmax(result["hinge_aileron_Nm"], result["hinge_elevator_Nm"]), result["hinge_rudder_Nm"])
    result["servo_utilisation"] = largest / params.onboard.servo_torque_Nm
    return result


def objective_terms(z, out, params) -> dict[str, Any]:
    """Objective (5.2) term by term with the Table E.3 weights; J needs the roll time (the p derivative)."""
    weights = params.objective
    aileron, elevator, rudder = z[1], z[2], z[3]
    trim_effort = elevator**2 + weights.trim_rudder_factor * rudder**2 + weights.trim_aileron_factor * aileron**2
    terms = {
        "J_sink": weights.sink * out["sink_mps"] / weights.sink_scale_mps,
        "J_mass": weights.mass * out["mass_kg"] / weights.mass_scale_kg,
        "J_trim": weights.trim * trim_effort / weights.trim_scale_deg**2,
        "J_wing": weights.wing_deflection * out["wing_penalty"],
        "J_htail": weights.htail_deflection * out["htail_penalty"],
    }
    if "roll_time_s" in out:
        terms["J_roll"] = weights.roll_time * out["roll_time_s"] / weights.roll_time_scale_s
        terms["J"] = sum(terms.values())
    return terms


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
        """True when params differ from the model's only in solver, scenario, sensitivity or profile settings."""
        workflow_only = {"solver": params.solver, "robustness": params.robustness, "sensitivity": params.sensitivity,
                         "profile": params.profile}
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
