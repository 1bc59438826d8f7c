"""Uncertainty scenarios, their evaluation and the lexicographic robust selection (Algorithm E.2, lines 9–16).

Families (Table E.6): ``mild`` and ``harsh`` perturb manufacturing only (mild draws from the inner
``mild_fraction`` of each Table E.5 interval about its nominal value, harsh from the whole
interval), ``gust`` perturbs only the vertical gusts, ``compound`` both at full range.

A scenario re-trims the perturbed airframe and is feasible when it still flies: trim found with
the elevator inside its travel; wing angle of attack, gust included, inside the alpha limits;
the gust-peak lift coefficient below C_L,max; glide ratio, Reynolds number and wing loading
inside the Table E.2 limits; statically stable; tips inside their allowed deflection; servo
torque enough. Design-intent bands (the static-margin and tail-volume intervals) are sizing
targets, not flight limits, and are not re-imposed.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field

import numpy

from nausicaa.core.parallel import inherited_map, labelled
from nausicaa.design.model import NOMINAL, PERTURBATIONS
from nausicaa.design.params import Robustness, SizingParams
from nausicaa.design.trim import TrimSolver

FAMILIES = ("mild", "harsh", "gust", "compound")
GUSTS = ("gust_mps", "turn_gust_mps")


@dataclass(frozen=True)
class Scenario:
    index: int
    family: str
    perturbation: numpy.ndarray

    def value(self, name: str) -> float:
        return float(self.perturbation[PERTURBATIONS.index(name)])


def sample_scenarios(robustness: Robustness) -> list[Scenario]:
    """n_scenarios perturbation vectors, family by family, from one seeded generator."""
    rng = numpy.random.default_rng(robustness.seed)
    intervals = [getattr(robustness.perturbations, name) for name in PERTURBATIONS]
    lower = numpy.array([i.lower for i in intervals])
    upper = numpy.array([i.upper for i in intervals])
    is_gust = numpy.array([name in GUSTS for name in PERTURBATIONS])
    counts = {family: getattr(robustness.families, family) for family in FAMILIES}
    scenarios = []
    for family in FAMILIES:
        for _ in range(counts[family]):
            full = lower + rng.random(len(PERTURBATIONS)) * (upper - lower)
            scale = robustness.families.mild_fraction if family == "mild" else 1.0
            draw = NOMINAL + scale * (full - NOMINAL)
            keep = {"mild": ~is_gust, "harsh": ~is_gust, "gust": is_gust, "compound": numpy.ones_like(is_gust)}[family]
            scenarios.append(Scenario(len(scenarios), family, numpy.where(keep, draw, NOMINAL)))
    return scenarios


@dataclass
class ScenarioResult:
    scenario: Scenario
    trimmed: bool
    z: numpy.ndarray
    outputs: dict[str, float]
    failures: list[str] = field(default_factory=list)

    @property
    def feasible(self) -> bool:
        return self.trimmed and not self.failures

    def metric(self, name: str) -> float:
        return self.outputs.get(name, math.nan)


def alpha_margin_deg(outputs: dict[str, float], robustness: Robustness) -> float:
    """Distance from the gust-peak wing angle of attack to the nearer alpha limit (deg)."""
    peak = outputs["alpha_wing_deg"] + outputs["gust_alpha_deg"]
    limits = robustness.alpha_limits_deg
    return min(limits.upper - peak, peak - limits.lower)


def flight_failures(outputs: dict[str, float], z: numpy.ndarray, params: SizingParams) -> list[str]:
    """The flight limits a trimmed scenario breaks (empty when it still flies)."""
    limits, robustness = params.limits, params.robustness
    travel = params.onboard.deflection_limit_deg
    gust_cl = outputs["CL"] + outputs["CLa"] * math.radians(outputs["gust_alpha_deg"])
    checks = [
        (max(abs(z[1]), abs(z[2]), abs(z[3])) <= travel, f"trim command beyond the ±{travel:g} deg travel"),
        (alpha_margin_deg(outputs, robustness) >= 0, "gust-peak angle of attack outside the alpha limits"),
        (max(outputs["CL"], gust_cl) <= limits.lift_coefficient_max, "lift coefficient above C_L,max"),
        (outputs["LD"] >= limits.glide_ratio_min, "glide ratio below the minimum"),
        (outputs["reynolds"] >= limits.reynolds_min, "Reynolds number below the minimum"),
        (limits.wing_loading_Nm2.contains(outputs["wing_loading_Nm2"]), "wing loading outside its interval"),
        (outputs["static_margin"] >= robustness.static_margin_min, "statically unstable"),
        (outputs["wing_deflection_m"] <= outputs["wing_deflection_allowed_m"], "wing tip deflection above allowance"),
        (outputs["htail_deflection_m"] <= outputs["htail_deflection_allowed_m"], "tail tip deflection above allowance"),
        (outputs["servo_utilisation"] <= 1.0, "servo torque exceeded"),
    ]
    return [message for ok, message in checks if not ok]


def evaluate_scenario(trim: TrimSolver, design_z: numpy.ndarray, scenario: Scenario, params: SizingParams) -> ScenarioResult:
    geometry = numpy.asarray(design_z[4:9], float)
    result = trim.solve(geometry, scenario.perturbation, guess=(float(design_z[0]), float(design_z[2])))
    if not result.converged:
        return ScenarioResult(scenario, False, result.z, result.outputs, ["trim not found"])
    return ScenarioResult(scenario, True, result.z, result.outputs, flight_failures(result.outputs, result.z, params))


@dataclass
class RobustAudit:
    """R_i of Algorithm E.2 for one candidate."""

    candidate: int  # multistart start index
    objective: float
    results: list[ScenarioResult]
    tail_fraction: float

    @property
    def feasible_fraction(self) -> float:
        return sum(r.feasible for r in self.results) / len(self.results) if self.results else 0.0

    @property
    def tail_sink_mps(self) -> float:
        """Mean sink over the worst tail_fraction of the feasible (successful) scenarios."""
        sinks = sorted((r.metric("sink_mps") for r in self.results if r.feasible), reverse=True)
        if not sinks:
            return math.inf
        count = max(1, math.ceil(self.tail_fraction * len(sinks)))
        return float(numpy.mean(sinks[:count]))


def audit_candidates(
    trim: TrimSolver,
    candidates: list[tuple[int, numpy.ndarray, float]],
    scenarios: list[Scenario],
    params: SizingParams,
    progress: Callable[[Iterable, int], Iterator] | None = None,
    workers: int = 1,
) -> list[RobustAudit]:
    """R_i for each (start, z, objective), every (candidate, scenario) pair a job over `workers` processes."""
    jobs = [(z, scenario) for _, z, _ in candidates for scenario in scenarios]
    results = inherited_map(_evaluate_job, (trim, params), jobs, workers, labelled(progress))
    n = len(scenarios)
    return [
        RobustAudit(start, objective, results[k * n:(k + 1) * n], params.robustness.tail_fraction)
        for k, (start, _, objective) in enumerate(candidates)
    ]


def _evaluate_job(state: tuple[TrimSolver, SizingParams], job: tuple[numpy.ndarray, Scenario]) -> ScenarioResult:
    trim, params = state
    design_z, scenario = job
    return evaluate_scenario(trim, design_z, scenario, params)


def lexicographic_order(audits: list[RobustAudit], robustness: Robustness) -> list[RobustAudit]:
    """Best first: feasible fraction, then tail sink, then objective; a lower criterion decides
    only between candidates that tie (within the tie tolerances) on every higher one."""
    remaining = list(audits)
    ordered: list[RobustAudit] = []
    while remaining:
        best_fraction = max(a.feasible_fraction for a in remaining)
        tier = [a for a in remaining if a.feasible_fraction >= best_fraction - robustness.feasible_fraction_tie - 1e-12]
        best_tail = min(a.tail_sink_mps for a in tier)
        tier = [a for a in tier if a.tail_sink_mps <= best_tail + robustness.tail_sink_tie_mps + 1e-12]
        winner = min(tier, key=lambda a: a.objective)
        ordered.append(winner)
        remaining.remove(winner)
    return ordered
