"""The nominal sizing problem (5.5) solved with IPOPT through AeroSandbox's Opti (Algorithm E.1).

``SizingProblem`` states the problem once — decision vector (5.1) within the Table E.1 bounds,
objective (5.2), Table E.2 constraints — and solves it from any initial guess. Every solve ends in
a ``Solution`` whatever IPOPT did: its status, iterations, time, and a post-solve audit that
re-evaluates the model at the returned point and lists each violated requirement.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import aerosandbox as asb
import casadi
import numpy

from nausicaa.design.model import DESIGN_VARIABLES, NOMINAL, SizingModel
from nausicaa.design.params import Interval, SizingParams, Solver


def variable_bounds(params: SizingParams) -> list[Interval]:
    """Table E.1 bounds in decision-vector order."""
    b = params.bounds
    return [b.alpha_deg, b.aileron_deg, b.elevator_deg, b.rudder_deg, b.span_projected_m, b.chord_m, b.tail_arm_m, b.htail_span_m, b.vtail_height_m]


def requirements(outputs: dict[str, Any], params: SizingParams) -> dict[str, tuple[Any, float, float, float]]:
    """Each Table E.2 requirement as (value, lower, upper, scale); works on numbers and CasADi expressions.

    Lift balance and the trim moments are equalities held to the pitch-moment tolerance.
    """
    limits, tol = params.limits, params.limits.pitch_moment_tolerance
    inf = numpy.inf
    sm, wl, vh, vv, lb = limits.static_margin, limits.wing_loading_Nm2, limits.htail_volume, limits.vtail_volume, params.bounds.boom_length_m
    return {
        "lift balance": (outputs["lift_residual"], -tol, tol, 1.0),
        "pitching moment trim": (outputs["Cm"], -tol, tol, 1.0),
        "rolling moment trim": (outputs["Cl"], -tol, tol, 1.0),
        "yawing moment trim": (outputs["Cn"], -tol, tol, 1.0),
        "lift coefficient": (outputs["CL"], -inf, limits.lift_coefficient_max, 1.0),
        "glide ratio": (outputs["LD"], limits.glide_ratio_min, inf, 10.0),
        "wing Reynolds number": (outputs["reynolds"], limits.reynolds_min, inf, 1e5),
        "wing loading": (outputs["wing_loading_Nm2"], wl.lower, wl.upper, 10.0),
        "static margin": (outputs["static_margin"], sm.lower, sm.upper, 0.1),
        "horizontal tail volume": (outputs["htail_volume"], vh.lower, vh.upper, 1.0),
        "vertical tail volume": (outputs["vtail_volume"], vv.lower, vv.upper, 0.1),
        "roll damping": (-outputs["Clp"], limits.roll_damping_min, inf, 1.0),
        "servo torque": (outputs["servo_utilisation"], -inf, 1.0, 1.0),
        "boom length": (outputs["boom_length_m"], lb.lower, lb.upper, 1.0),
    }


def violations(outputs: dict[str, float], params: SizingParams, tolerance: float) -> list[str]:
    """Requirements the numbers break by more than ``tolerance`` (relative to each one's scale)."""
    broken = []
    for name, (value, lower, upper, scale) in requirements(outputs, params).items():
        slack = tolerance * max(scale, abs(lower) if numpy.isfinite(lower) else 0.0, abs(upper) if numpy.isfinite(upper) else 0.0)
        if name in ("lift balance", "pitching moment trim", "rolling moment trim", "yawing moment trim"):
            slack = max(slack, 10 * params.limits.pitch_moment_tolerance)
        if not numpy.isfinite(value):
            broken.append(f"{name} is not finite")
        elif value < lower - slack:
            broken.append(f"{name} {value:.6g} below {lower:.6g}")
        elif value > upper + slack:
            broken.append(f"{name} {value:.6g} above {upper:.6g}")
    return broken


@dataclass
class Solution:
    """The outcome of one solve (Algorithm E.1): z, status, the audit, the outputs at z."""

    start: int
    initial: numpy.ndarray
    z: numpy.ndarray
    status: str
    converged: bool
    iterations: int
    seconds: float
    outputs: dict[str, float] = field(default_factory=dict)
    audit: list[str] = field(default_factory=list)
    origin: str = "multistart"  # or the profile pin that produced it, e.g. "profile chord_m=0.1622"

    @property
    def feasible(self) -> bool:
        """Solver converged and the post-solve audit found nothing broken."""
        return self.converged and not self.audit

    @property
    def objective(self) -> float:
        return self.outputs.get("J", numpy.nan)


class SizingProblem:
    """The NLP of (5.5) stated once, solvable from many starting points."""

    def __init__(self, model: SizingModel, perturbation: numpy.ndarray = NOMINAL, solver: Solver | None = None):
        self.model = model
        self.params = model.params
        self.solver = solver or model.params.solver
        self.perturbation = numpy.asarray(perturbation, float)
        self.bounds = variable_bounds(self.params)
        self.opti = asb.Opti()
        scales = [10.0, 10.0, 10.0, 10.0, 0.5, 0.15, 0.5, 0.3, 0.15]
        self.variables = [
            self.opti.variable(init_guess=(b.lower + b.upper) / 2, scale=s, lower_bound=b.lower, upper_bound=b.upper)
            for b, s in zip(self.bounds, scales)
        ]
        z = casadi.vertcat(*self.variables)
        outputs = model.symbolic(z, self.perturbation)
        # Epigraph form: minimise a bound on J. IPOPT then differentiates the model once per
        # iteration (with the constraints) instead of twice.
        self.objective = self.opti.variable(init_guess=2.0, scale=1.0)
        self.opti.subject_to(outputs["J"] <= self.objective)
        self.opti.minimize(self.objective)
        for value, lower, upper, scale in requirements(outputs, self.params).values():
            if numpy.isfinite(lower):
                self.opti.subject_to(value / scale >= lower / scale)
            if numpy.isfinite(upper):
                self.opti.subject_to(value / scale <= upper / scale)

    def pin(self, name: str) -> Callable[[float], None]:
        """Hold design variable `name` at a value set later: returns the setter (the problem keeps the pin)."""
        value = self.opti.parameter(value=0.0)
        self.opti.subject_to(self.variables[DESIGN_VARIABLES.index(name)] == value)
        return lambda v: self.opti.set_value(value, float(v))

    def solve(self, initial: numpy.ndarray, start: int = 0, max_iterations: int | None = None) -> Solution:
        for variable, value in zip(self.variables, initial):
            self.opti.set_initial(variable, float(value))
        solver = self.solver
        began = time.perf_counter()
        try:
            with warnings.catch_warnings():
                # A failed solve is recorded in the Solution (status, audit); AeroSandbox's warning would only repeat it.
                warnings.filterwarnings("ignore", message="Optimization failed")
                solution = self.opti.solve(
                    verbose=False,
                    max_iter=max_iterations or solver.max_iterations,
                    behavior_on_failure="return_last",
                    options={"ipopt.hessian_approximation": solver.hessian, "ipopt.print_level": 0, "print_time": False},
                )
            z = numpy.array([float(solution(v)) for v in self.variables])
            stats = self.opti.stats()
            status, iterations = str(stats.get("return_status", "unknown")), int(stats.get("iter_count", -1))
            converged = bool(stats.get("success", False))
        except RuntimeError as exc:  # IPOPT can stop on evaluation errors (NaN in the model) before any iterate
            z, status, iterations, converged = numpy.asarray(initial, float), f"error: {exc}".splitlines()[0][:120], -1, False
        seconds = time.perf_counter() - began
        outputs = self.model(z, self.perturbation) if numpy.all(numpy.isfinite(z)) else {}
        audit = violations(outputs, self.params, solver.constraint_tolerance) if outputs else ["no finite iterate"]
        audit += bound_violations(z, self.bounds)
        return Solution(start, numpy.asarray(initial, float), z, status, converged, iterations, seconds, outputs, audit)


def bound_violations(z: numpy.ndarray, bounds: list[Interval], tolerance: float = 1e-7) -> list[str]:
    return [
        f"{name} {value:.6g} outside [{b.lower:.6g}, {b.upper:.6g}]"
        for name, value, b in zip(DESIGN_VARIABLES, z, bounds)
        if not b.contains(value, tolerance * max(1.0, abs(b.upper)))
    ]
