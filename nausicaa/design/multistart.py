"""Multistart solves, de-duplication and the retained candidates (Algorithm E.2, lines 1–8)."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass

import numpy

from nausicaa.core.parallel import inherited_map, labelled
from nausicaa.design.params import SizingParams
from nausicaa.design.sizing import Solution, SizingProblem, variable_bounds


def initial_guesses(params: SizingParams) -> numpy.ndarray:
    """n_starts points drawn uniformly inside the Table E.1 bounds (seeded), control surfaces neutral.

    Random surface deflections only cost IPOPT iterations: the lateral trims are zero by symmetry and
    the elevator trim follows the geometry, while geometry and angle of attack are what separate the
    local optima.
    """
    rng = numpy.random.default_rng(params.solver.seed)
    bounds = variable_bounds(params)
    lower = numpy.array([b.lower for b in bounds])
    upper = numpy.array([b.upper for b in bounds])
    guesses = lower + rng.random((params.solver.n_starts, len(bounds))) * (upper - lower)
    guesses[:, 1:4] = numpy.clip(0.0, lower[1:4], upper[1:4])
    return guesses


def same_geometry(a: numpy.ndarray, b: numpy.ndarray, tolerance_m: tuple[float, float, float]) -> bool:
    """Table E.4 tolerances: span, chord, and the three tail dimensions."""
    span_tol, chord_tol, tail_tol = tolerance_m
    da = numpy.abs(numpy.asarray(a)[4:9] - numpy.asarray(b)[4:9])
    return bool(da[0] <= span_tol and da[1] <= chord_tol and numpy.all(da[2:] <= tail_tol))


@dataclass
class MultistartResult:
    solutions: list[Solution]  # every solve offered as a candidate: the multistart's, then the profile's
    duplicate_of: dict[int, int]  # start -> earlier (better) start with the same geometry
    retained: list[Solution]  # unique feasible solutions, best objective first, at most n_keep

    @property
    def n_failed(self) -> int:
        return sum(not s.feasible for s in self.solutions)


def solve_all(
    problem: SizingProblem,
    guesses: numpy.ndarray,
    progress: Callable[[Iterable, int], Iterator] | None = None,
    workers: int = 1,
) -> list[Solution]:
    """One solve per guess, over `workers` processes; a failed solve is kept, with its status and audit, not raised."""
    return inherited_map(_solve_start, problem, list(enumerate(guesses)), workers, labelled(progress))


def _solve_start(problem: SizingProblem, job: tuple[int, numpy.ndarray]) -> Solution:
    index, guess = job
    return problem.solve(guess, start=index)


def select_candidates(solutions: list[Solution], params: SizingParams) -> MultistartResult:
    """Drop failures and duplicate geometries, sort by objective, keep the best n_keep."""
    feasible = sorted((s for s in solutions if s.feasible), key=lambda s: s.objective)
    unique: list[Solution] = []
    duplicate_of: dict[int, int] = {}
    for solution in feasible:
        twin = next((u for u in unique if same_geometry(u.z, solution.z, params.solver.duplicate_tolerance_m)), None)
        if twin is None:
            unique.append(solution)
        else:
            duplicate_of[solution.start] = twin.start
    return MultistartResult(solutions, duplicate_of, unique[: params.solver.n_keep])
