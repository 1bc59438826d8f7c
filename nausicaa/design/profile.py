"""The objective along one design variable with the others re-optimised (a profile of J).

A design variable that no bound or constraint holds is fixed only by the balance of the
objective's slopes. When J hardly rises along it, the optimum is ill-determined there:
small modelling differences move it a long way at almost no cost. The profile measures
this: J*(v) at values of v stepped out from the optimum, each a full IPOPT solve with v
pinned, warm-started from its neighbour nearer the optimum, and the interval where J stays
within a tolerance of J*. The designs in that interval are the near-optimal candidates the
robust selection may choose between.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, replace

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

    def candidates(self, tolerance: float) -> list[Solution]:
        """The stepped designs (the reference is not one) that pass their audit within `tolerance` of J*."""
        return [p.solution for p in self.points if not p.reference and p.solution.feasible and self.rise(p) <= tolerance]


def profile_values(optimum: float, settings: Profile, bounds: tuple[float, float]) -> list[float]:
    """optimum -/+ k step_m for k = 1..steps, nearest first, inside the bounds."""
    offsets = [sign * k * settings.step_m for k in range(1, settings.steps + 1) for sign in (-1, 1)]
    return [optimum + d for d in offsets if bounds[0] <= optimum + d <= bounds[1]]


def objective_profile(
    model: SizingModel,
    optimum: Solution,
    params: SizingParams,
    reference: float | None = None,
    progress: Callable[[Iterable, int], Iterator] | None = None,
    first_index: int = 0,
) -> ObjectiveProfile:
    """Profile J through `optimum`, and through `reference` when given (a comparison point, never a
    candidate). Solutions are numbered from `first_index`, after the multistart's."""
    settings = params.profile
    k = DESIGN_VARIABLES.index(settings.variable)
    bound = variable_bounds(params)[k]
    stepped = profile_values(float(optimum.z[k]), settings, (bound.lower, bound.upper))
    values = stepped + ([reference] if reference is not None else [])
    problem = SizingProblem(model, solver=params.solver)
    pin = problem.pin(settings.variable)
    solved: list[Solution] = [optimum]
    points = []
    for index, value in enumerate(progress(values, len(values)) if progress else values, start=first_index):
        pin(value)
        start = min(solved, key=lambda s: abs(s.z[k] - value)).z.copy()
        start[k] = value
        solution = replace(problem.solve(start, start=index), origin=f"profile {settings.variable}={value:.4g}")
        if solution.feasible:
            solved.append(solution)
        points.append(ProfilePoint(value, solution, reference=index - first_index >= len(stepped)))
    points.sort(key=lambda p: p.value)
    return ObjectiveProfile(settings.variable, float(optimum.z[k]), optimum.objective, points)
