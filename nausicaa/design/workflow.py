"""The whole chapter-5 workflow as one library call: multistart, profile, robust selection, sensitivities.

``run_sizing(params)`` needs no pipeline: it returns every intermediate result, and the task
module only writes them to files.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass

from nausicaa.core.errors import NausicaaError
from nausicaa.design.analysis import DesignReport, describe
from nausicaa.design.model import SizingModel
from nausicaa.design.multistart import MultistartResult, initial_guesses, select_candidates, solve_all
from nausicaa.design.params import SizingParams
from nausicaa.design.profile import ObjectiveProfile, objective_profile
from nausicaa.design.scenarios import RobustAudit, Scenario, audit_candidates, lexicographic_order, sample_scenarios
from nausicaa.design.sensitivity import SensitivityEntry, sensitivities
from nausicaa.design.sizing import Solution, SizingProblem
from nausicaa.design.trim import TrimSolver

Progress = Callable[[Iterable, int, str], Iterator]


class NoFeasibleDesign(NausicaaError):
    """Every multistart solve failed or broke a requirement (Algorithm E.2, line 7)."""


@dataclass
class RobustSelection:
    """Algorithm E.2's outcome: the candidate pool, the scenarios, each retained candidate's audit."""

    multistart: MultistartResult
    scenarios: list[Scenario]
    audits: list[RobustAudit]  # lexicographic order, selected first

    @property
    def selected(self) -> RobustAudit:
        return self.audits[0]

    def solution(self, audit: RobustAudit) -> Solution:
        """The retained candidate an audit belongs to."""
        return next(s for s in self.multistart.retained if s.start == audit.candidate)


@dataclass
class SizingOutcome(RobustSelection):
    params: SizingParams
    report: DesignReport  # the selected design
    sensitivities: list[SensitivityEntry]
    profile: ObjectiveProfile | None = None
    reference_sensitivities: list[SensitivityEntry] | None = None  # at the profile's reference point

    def failure_counts(self) -> dict[str, int]:
        """How often each flight limit failed across the selected candidate's scenarios."""
        return dict(Counter(f for r in self.selected.results for f in r.failures))


def run_sizing(
    params: SizingParams,
    progress: Progress | None = None,
    log: Callable[[str], None] = lambda _: None,
    model: SizingModel | None = None,
    profile_through: float | None = None,
) -> SizingOutcome:
    """Algorithm E.1 from every start, the objective profile (params.profile) about the best
    optimum and through `profile_through`, the robust selection of Algorithm E.2 among the unique
    optima and the profile's near-optimal designs, then the sensitivities of Algorithm E.3.

    Pass ``model`` to reuse an already traced model of the same params.
    """
    bar = (lambda description: (lambda items, total: progress(items, total, description))) if progress else (lambda _: None)
    if model is None or not model.serves(params):
        model = SizingModel(params)
    problem = SizingProblem(model, solver=params.solver)

    solutions = solve_all(problem, initial_guesses(params), bar("multistart solves"), params.solver.workers)
    best = best_solution(solutions)
    log(f"multistart: {len(solutions)} starts, {sum(s.converged for s in solutions)} converged, {sum(s.feasible for s in solutions)} pass the audit")
    profile = None
    if params.profile.steps:
        profile = objective_profile(model, best, params, profile_through, bar(f"profile of J along {params.profile.variable}"), first_index=len(solutions))
        low, high = profile.near_optimal_interval(params.profile.near_optimal)
        log(f"J within {params.profile.near_optimal:.1%} of its optimum for {params.profile.variable} in [{low:.4g}, {high:.4g}]")
    trim = TrimSolver(model)
    selection = robust_selection(trim, solutions, profile, params, bar)
    chosen = selection.solution(selection.selected)
    log(f"{len(selection.multistart.retained)} unique candidates, {sum(s.origin != 'multistart' for s in selection.multistart.retained)} "
        f"of them from the profile; selected {chosen.origin} start {chosen.start}: {selection.selected.feasible_fraction:.0%} feasible, "
        f"tail sink {selection.selected.tail_sink_mps:.4f} m/s, J {chosen.objective / best.objective - 1:+.3%} above the best optimum")
    outcome = SizingOutcome(
        selection.multistart, selection.scenarios, selection.audits, params, describe(chosen.z, params),
        sensitivities(chosen.z, params, trim), profile,
    )
    reference = profile.reference if profile else None
    if reference is not None and reference.solution.feasible:
        outcome.reference_sensitivities = sensitivities(reference.solution.z, params, trim, parameters=(params.profile.variable,))
    return outcome


def robust_selection(
    trim: TrimSolver,
    solutions: list[Solution],
    profile: ObjectiveProfile | None,
    params: SizingParams,
    bar: Callable[[str], Callable | None] = lambda _: None,
) -> RobustSelection:
    """Algorithm E.2, lines 8–16: de-duplicate the feasible optima and (params.profile.candidates)
    the profile's near-optimal designs, keep the best n_keep, audit each under the scenarios, rank."""
    near_optimal = profile.candidates(params.profile.near_optimal) if profile and params.profile.candidates else []
    multistart = select_candidates(solutions + near_optimal, params)
    scenarios = sample_scenarios(params.robustness)
    candidates = [(s.start, s.z, s.objective) for s in multistart.retained]
    bar_text = f"scenarios of {len(candidates)} candidate{'s' if len(candidates) > 1 else ''}"
    audits = audit_candidates(trim, candidates, scenarios, params, bar(bar_text), params.solver.workers)
    return RobustSelection(multistart, scenarios, lexicographic_order(audits, params.robustness))


def best_solution(solutions: list[Solution]) -> Solution:
    """The lowest-objective solve that converged and passed its audit (Algorithm E.2, lines 4–7)."""
    feasible = [s for s in solutions if s.feasible]
    if not feasible:
        statuses = Counter(s.status for s in solutions)
        raise NoFeasibleDesign(
            f"sizing: none of the {len(solutions)} starts gave a feasible design (IPOPT statuses: {dict(statuses)}); "
            "see solver.max_iterations and the bounds in params/sizing.yaml"
        )
    return min(feasible, key=lambda s: s.objective)
