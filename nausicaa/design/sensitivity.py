"""Local normalised sensitivities (5.6) by finite differences with step selection (Algorithm E.3).

For each geometry parameter p the perturbed airframes are re-trimmed (the decision vector's trim
part adjusts, the geometry does not). The scheme is central, or one-sided inward when p sits on
an active bound. Over a halving step ladder, each derivative estimate D(h) gets a truncation
error from its difference with D(h/2) (Richardson: /3 for central, /1 for one-sided) and a
round-off error from the model's relative noise; the step with the least total error is chosen,
and the estimate is "stable" when that error is small against the sensitivity itself.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy

from nausicaa.design.model import GEOMETRY_VARIABLES, NOMINAL
from nausicaa.design.params import SizingParams
from nausicaa.design.sizing import variable_bounds
from nausicaa.design.trim import TrimSolver

OUTPUTS = ("sink_mps", "mass_kg", "roll_time_s", "static_margin")


@dataclass(frozen=True)
class SensitivityEntry:
    output: str
    parameter: str
    value: float  # S = p / max(|q*|, q_min) dq/dp, NaN when unresolved
    derivative: float
    step: float  # chosen absolute step h*, m
    scheme: str  # central | forward | backward
    error: float  # estimated error of S
    status: str  # stable | unresolved


def scheme_for(value: float, lower: float, upper: float, tolerance: float) -> str:
    if value - lower <= tolerance * max(1.0, abs(lower)):
        return "forward"
    if upper - value <= tolerance * max(1.0, abs(upper)):
        return "backward"
    return "central"


def derivative_estimate(scheme: str, base: float, plus: float | None, minus: float | None, h: float) -> float:
    if scheme == "central":
        return (plus - minus) / (2 * h)
    if scheme == "forward":
        return (plus - base) / h
    return (base - minus) / h


def sensitivities(
    design_z: numpy.ndarray,
    params: SizingParams,
    trim: TrimSolver,
    outputs: tuple[str, ...] = OUTPUTS,
    parameters: tuple[str, ...] = GEOMETRY_VARIABLES,
) -> list[SensitivityEntry]:
    settings = params.sensitivity
    geometry = numpy.asarray(design_z[4:9], float)
    guess = (float(design_z[0]), float(design_z[2]))
    baseline = trim.solve(geometry, NOMINAL, guess)
    if not baseline.converged:
        raise RuntimeError("the selected design does not trim; sensitivities are undefined")
    bounds = variable_bounds(params)[4:9]
    entries = []
    for k, name in enumerate(GEOMETRY_VARIABLES):
        if name not in parameters:
            continue
        p = geometry[k]
        scheme = scheme_for(p, bounds[k].lower, bounds[k].upper, params.solver.active_set_tolerance)
        steps = [r * abs(p) for r in settings.relative_steps]
        perturbed = [_perturbed_pair(trim, geometry, k, h, scheme, guess) for h in steps]
        for q in outputs:
            entries.append(select_step(q, name, p, baseline.outputs[q], steps, perturbed, scheme, settings))
    return entries


def _perturbed_pair(trim, geometry, k, h, scheme, guess):
    def at(delta):
        g = geometry.copy()
        g[k] += delta
        result = trim.solve(g, NOMINAL, guess)
        return result.outputs if result.converged else None

    plus = at(+h) if scheme in ("central", "forward") else None
    minus = at(-h) if scheme in ("central", "backward") else None
    ok = {"central": plus is not None and minus is not None, "forward": plus is not None, "backward": minus is not None}[scheme]
    return ok, plus, minus


def select_step(q, name, p, q0, steps, perturbed, scheme, settings) -> SensitivityEntry:
    """Lines 10-18 of Algorithm E.3 for output q and parameter p: the least-error step, or unresolved.

    ``perturbed`` holds, per step, (trimmed, outputs at p + h, outputs at p - h).
    """
    norm = p / max(abs(q0), settings.output_floor)
    estimates = [
        derivative_estimate(scheme, q0, plus and plus[q], minus and minus[q], h) if ok else math.nan
        for h, (ok, plus, minus) in zip(steps, perturbed)
    ]
    order = 2 if scheme == "central" else 1
    richardson = 2**order - 1
    errors = []
    for i, (h, d) in enumerate(zip(steps, estimates)):
        if not math.isfinite(d):
            errors.append(math.inf)
            continue
        if i + 1 < len(steps) and math.isfinite(estimates[i + 1]):
            truncation = abs(d - estimates[i + 1]) / richardson
        elif i > 0 and math.isfinite(estimates[i - 1]):
            truncation = abs(estimates[i - 1] - d) / richardson / 2**order  # error shrinks as h^order
        else:
            truncation = math.inf
        roundoff = settings.relative_noise * max(abs(q0), settings.output_floor) / h
        errors.append(truncation + roundoff)
    usable = [i for i, d in enumerate(estimates) if math.isfinite(d)]
    if not usable:
        return SensitivityEntry(q, name, math.nan, math.nan, math.nan, scheme, math.inf, "unresolved")
    best = min(usable, key=lambda i: errors[i])
    error = errors[best] * abs(norm)
    value = estimates[best] * norm
    stable = math.isfinite(error) and error <= max(0.05 * abs(value), 1e-3)
    return SensitivityEntry(
        output=q,
        parameter=name,
        value=value if stable else math.nan,
        derivative=estimates[best],
        step=steps[best],
        scheme=scheme,
        error=error,
        status="stable" if stable else "unresolved",
    )
