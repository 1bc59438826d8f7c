"""The whole chapter-5 workflow as one library call: multistart, robust selection, sensitivities, profile.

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
from nausicaa.design.scenarios import RobustAudit, Scenario, audit_candidate, lexicographic_order, sample_scenarios
from nausicaa.design.sensitivity import SensitivityEntry, sensitivities
from nausicaa.design.sizing import SizingProblem
from nausicaa.design.trim import TrimSolver

Progress = Callable[[Iterable, int, str], Iterator]


class NoFeasibleDesign(NausicaaError):
    """Every multistart solve failed or broke a requirement (Algorithm E.2, line 7)."""


@dataclass
class SizingOutcome:
    params: SizingParams
    multistart: MultistartResult
    scenarios: list[Scenario]
    audits: list[RobustAudit]  # lexicographic order, selected first
    report: DesignReport
    sensitivities: list[SensitivityEntry]
    profile: ObjectiveProfile | None = None
    reference_sensitivities: list[SensitivityEntry] | None = None  # at the profile's reference point

    @property
    def selected(self) -> RobustAudit:
        return self.audits[0]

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
    """Algorithms E.1–E.3 end to end, then the objective profile (params.profile) through `profile_through`.

    Pass ``model`` to reuse an already traced model of the same params.
    """
    bar = (lambda description: (lambda items, total: progress(items, total, description))) if progress else (lambda _: None)
    if model is None or not model.serves(params):
        model = SizingModel(params)
    problem = SizingProblem(model, solver=params.solver)

    solutions = solve_all(problem, initial_guesses(params), bar("multistart solves"))
    multistart = select_candidates(solutions, params)
    log(
        f"multistart: {len(solutions)} starts, {sum(s.converged for s in solutions)} converged, "
        f"{sum(s.feasible for s in solutions)} pass the audit, {len(multistart.retained)} unique retained"
    )
    if not multistart.retained:
        statuses = Counter(s.status for s in solutions)
        raise NoFeasibleDesign(
            f"sizing: none of the {len(solutions)} starts gave a feasible design (IPOPT statuses: {dict(statuses)}); "
            "see solver.max_iterations and the bounds in params/sizing.yaml"
        )

    scenarios = sample_scenarios(params.robustness)
    trim = TrimSolver(model)
    audits = [
        audit_candidate(trim, s.start, s.z, s.objective, scenarios, params, bar(f"scenarios, candidate {s.start}"))
        for s in multistart.retained
    ]
    ordered = lexicographic_order(audits, params.robustness)
    winner = ordered[0]
    log(f"selected start {winner.candidate}: {winner.feasible_fraction:.0%} feasible, tail sink {winner.tail_sink_mps:.4f} m/s")
    selected = next(s for s in multistart.retained if s.start == winner.candidate)
    report = describe(selected.z, params)
    outcome = SizingOutcome(params, multistart, scenarios, ordered, report, sensitivities(selected.z, params, trim))
    if params.profile.points:
        outcome.profile = objective_profile(model, selected, params, profile_through, bar(f"profile of J along {params.profile.variable}"))
        low, high = outcome.profile.near_optimal_interval(params.profile.near_optimal)
        log(f"J within {params.profile.near_optimal:.1%} of its optimum for {params.profile.variable} in [{low:.4g}, {high:.4g}]")
        reference = outcome.profile.reference
        if reference is not None and reference.solution.feasible:
            outcome.reference_sensitivities = sensitivities(reference.solution.z, params, trim, parameters=(params.profile.variable,))
    return outcome
