"""The objective along one design variable with the others re-optimised (a profile of J).

A design variable that no bound or constraint holds is fixed only by the balance of the
objective's slopes. When J hardly rises along it, the optimum is ill-determined there:
small modelling differences move it a long way at almost no cost. The profile measures
this: J*(v) on a few values of v about the optimum, each a full IPOPT solve with v pinned,
warm-started from the optimum, and the interval where J stays within a tolerance of J*.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass

import numpy

from nausicaa.design.model import DESIGN_VARIABLES, SizingModel
from nausicaa.design.params import Profile, SizingParams
from nausicaa.design.sizing import Solution, SizingProblem, variable_bounds


@dataclass(frozen=True)
class ProfilePoint:
    value: float
    solution: Solution
    reference: bool  # the value the caller asked to pass through (e.g. the thesis' design)


@dataclass
class ObjectiveProfile:
    variable: str
    optimum_value: float
    optimum_objective: float
    points: list[ProfilePoint]  # ascending value

    def rise(self, point: ProfilePoint) -> float:
        """J / J* - 1 at a point (NaN when its solve failed)."""
        return point.solution.objective / self.optimum_objective - 1.0 if point.solution.feasible else numpy.nan

    def near_optimal_interval(self, tolerance: float) -> tuple[float, float]:
        """The smallest and largest profiled values, optimum included, whose J is within `tolerance` of J*."""
        inside = [self.optimum_value] + [p.value for p in self.points if self.rise(p) <= tolerance]
        return min(inside), max(inside)

    @property
    def reference(self) -> ProfilePoint | None:
        return next((p for p in self.points if p.reference), None)


def profile_values(optimum: float, settings: Profile, bounds: tuple[float, float], reference: float | None) -> list[float]:
    """Evenly spaced values over optimum (1 -/+ half width), clipped to the bounds, and the reference;
    the optimum itself is not solved again."""
    lo, hi = optimum * (1 - settings.relative_half_width), optimum * (1 + settings.relative_half_width)
    values = list(numpy.linspace(lo, hi, settings.points))
    if reference is not None:
        values.append(reference)
    clipped = {float(numpy.clip(v, *bounds)) for v in values}
    return sorted(v for v in clipped if abs(v - optimum) > 1e-9 * abs(optimum))


def objective_profile(
    model: SizingModel,
    optimum: Solution,
    params: SizingParams,
    reference: float | None = None,
    progress: Callable[[Iterable, int], Iterator] | None = None,
) -> ObjectiveProfile:
    settings = params.profile
    k = DESIGN_VARIABLES.index(settings.variable)
    bound = variable_bounds(params)[k]
    values = profile_values(float(optimum.z[k]), settings, (bound.lower, bound.upper), reference)
    problem = SizingProblem(model, solver=params.solver)
    pin = problem.pin(settings.variable)
    points = []
    for value in progress(values, len(values)) if progress else values:
        pin(value)
        start = optimum.z.copy()
        start[k] = value
        points.append(ProfilePoint(value, problem.solve(start), reference is not None and value == reference))
    return ObjectiveProfile(settings.variable, float(optimum.z[k]), optimum.objective, points)
