"""Multistart de-duplication, scenario families, lexicographic selection, step selection, turn check."""

from __future__ import annotations

import math

import numpy
import pytest

from nausicaa.design.model import NOMINAL, PERTURBATIONS
from nausicaa.design.multistart import initial_guesses, same_geometry, select_candidates, solve_all
from nausicaa.design.params import Robustness, SizingParams, Solver
from nausicaa.design.scenarios import RobustAudit, Scenario, ScenarioResult, lexicographic_order, sample_scenarios
from nausicaa.design.sensitivity import select_step, scheme_for
from nausicaa.design.sizing import Solution, variable_bounds
from nausicaa.design.turn import roll_entry_bank, turn_check


def solution(start, geometry, objective, converged=True, audit=()):
    z = numpy.concatenate([[4.0, 0, 0, 0], geometry])
    return Solution(start, z, z, "Solve_Succeeded" if converged else "Maximum_Iterations_Exceeded", converged, 10, 1.0, {"J": objective}, list(audit))


def test_initial_guesses_are_seeded_inside_table_E1_bounds_with_neutral_surfaces(params):
    guesses = initial_guesses(params)
    assert guesses.shape == (30, 9)
    assert numpy.array_equal(guesses, initial_guesses(params))
    for column, bound in zip(guesses.T, variable_bounds(params)):
        assert numpy.all((bound.lower <= column) & (column <= bound.upper))
    assert numpy.all(guesses[:, 1:4] == 0.0)
    assert len(numpy.unique(guesses[:, 5])) == 30


class RecordingProblem:
    """Stands in for a SizingProblem: a CasADi Opti cannot be pickled, and neither can this."""

    def __init__(self):
        self.unpicklable = lambda: None

    def solve(self, guess, start):
        return solution(start, guess[4:9], objective=float(guess[5]))


def test_the_multistart_over_two_processes_returns_every_start_in_order(params):
    guesses = initial_guesses(params)
    serial = solve_all(RecordingProblem(), guesses, workers=1)
    forked = solve_all(RecordingProblem(), guesses, workers=2)
    assert [s.start for s in forked] == list(range(len(guesses)))
    assert [s.objective for s in forked] == [s.objective for s in serial] == list(guesses[:, 5])


def test_geometries_within_the_table_E4_tolerances_count_as_one_candidate():
    a = numpy.concatenate([[0] * 4, [0.750, 0.156, 0.400, 0.352, 0.117]])
    assert same_geometry(a, a + numpy.r_[[0] * 4, [0.009, 0.004, 0.009, -0.009, 0.009]], (0.010, 0.005, 0.010))
    assert not same_geometry(a, a + numpy.r_[[0] * 4, [0, 0.006, 0, 0, 0]], (0.010, 0.005, 0.010))


def test_failed_starts_and_duplicates_are_dropped_and_the_best_kept_first():
    params = SizingParams(solver=Solver(n_starts=5, n_keep=2))
    solutions = [
        solution(0, [0.75, 0.156, 0.40, 0.352, 0.117], 2.1630),
        solution(1, [0.75, 0.158, 0.40, 0.353, 0.117], 2.1628),  # duplicate of 0, better
        solution(2, [0.60, 0.200, 0.50, 0.300, 0.150], 2.3000),
        solution(3, [0.70, 0.150, 0.40, 0.350, 0.120], 2.0000, converged=False),
        solution(4, [0.65, 0.180, 0.45, 0.320, 0.130], 2.2000, audit=["static margin 0.2 above 0.1"]),
    ]
    result = select_candidates(solutions, params)
    assert [s.start for s in result.retained] == [1, 2]
    assert result.duplicate_of == {0: 1}
    assert result.n_failed == 2


def test_scenario_families_perturb_only_what_they_name():
    robustness = Robustness()
    scenarios = sample_scenarios(robustness)
    assert len(scenarios) == 100 and [s.index for s in scenarios] == list(range(100))
    assert [s.family for s in scenarios].count("compound") == 25
    gusts = [PERTURBATIONS.index("gust_mps"), PERTURBATIONS.index("turn_gust_mps")]
    manufacturing = [k for k in range(len(PERTURBATIONS)) if k not in gusts]
    for s in scenarios:
        w = s.perturbation
        if s.family in ("mild", "harsh"):
            assert numpy.all(w[gusts] == 0.0)
        if s.family == "gust":
            assert numpy.array_equal(w[manufacturing], NOMINAL[manufacturing])
        for k, name in enumerate(PERTURBATIONS):
            interval = getattr(robustness.perturbations, name)
            assert interval.lower <= w[k] <= interval.upper
    mild = numpy.array([s.perturbation for s in scenarios if s.family == "mild"])
    assert numpy.all(numpy.abs(mild[:, PERTURBATIONS.index("cg_shift_mac")]) <= 0.03)
    assert numpy.array_equal(scenarios[7].perturbation, sample_scenarios(robustness)[7].perturbation)


def audit(candidate, sinks, objective):
    results = [
        ScenarioResult(Scenario(k, "harsh", NOMINAL), True, numpy.zeros(9), {"sink_mps": s} if s else {"sink_mps": 9.9}, [] if s else ["statically unstable"])
        for k, s in enumerate(sinks)
    ]
    return RobustAudit(candidate, objective, results, tail_fraction=0.2)


def test_tail_sink_is_the_mean_over_the_worst_fifth_of_successful_scenarios():
    a = audit(0, [0.70, 0.71, 0.72, 0.73, 0.74, 0.75, 0.76, 0.77, 0.80, 0.90, None], 2.0)
    assert a.feasible_fraction == pytest.approx(10 / 11)
    assert a.tail_sink_mps == pytest.approx((0.90 + 0.80) / 2)


def test_selection_ranks_feasible_fraction_then_tail_sink_then_objective():
    robustness = Robustness(tail_sink_tie_mps=0.005)
    less_feasible = audit(1, [0.60] * 9 + [None], 1.0)
    worse_tail = audit(2, [0.70] * 9 + [0.90], 1.5)
    tied_tail_better_objective = audit(3, [0.70] * 9 + [0.804], 2.0)
    tied_tail_worse_objective = audit(4, [0.70] * 9 + [0.800], 2.1)
    order = lexicographic_order([less_feasible, worse_tail, tied_tail_worse_objective, tied_tail_better_objective], robustness)
    assert [a.candidate for a in order] == [3, 4, 2, 1]


def test_one_sided_differences_at_active_bounds():
    assert scheme_for(0.75, 0.30, 0.75, 1e-3) == "backward"
    assert scheme_for(0.40, 0.40, 0.80, 1e-3) == "forward"
    assert scheme_for(0.16, 0.10, 0.30, 1e-3) == "central"


def test_step_selection_recovers_the_derivative_of_a_cubic():
    p, q0 = 2.0, 8.0  # q = p^3, dq/dp = 12, S = p / q dq/dp = 3
    steps = [0.08, 0.04, 0.02, 0.01]
    perturbed = [(True, {"q": (p + h) ** 3}, {"q": (p - h) ** 3}) for h in steps]
    entry = select_step("q", "p", p, q0, steps, perturbed, "central", SizingParams().sensitivity)
    assert entry.status == "stable"
    assert entry.value == pytest.approx(3.0, rel=1e-4)
    assert entry.step == 0.01


def test_a_step_whose_perturbed_design_did_not_trim_is_never_chosen():
    steps = [0.08, 0.04]
    perturbed = [(False, None, None), (True, {"q": 2.04}, {"q": 1.96})]
    entry = select_step("q", "p", 1.0, 2.0, steps, perturbed, "central", SizingParams().sensitivity)
    assert entry.step == 0.04
    assert entry.status == "unresolved"  # one usable step: no truncation estimate, nothing defensible


def test_turn_footprint_of_the_thesis_design_matches_table_E15(params):
    outputs = {"dynamic_pressure_Pa": 0.5 * 1.225 * 6.5**2, "roll_time_s": 0.0229, "Clp": -0.779, "weight_N": 0.1175 * 9.81}
    check = turn_check(outputs, -0.827, 0.7616, 0.750, 0.1254, params)
    assert check.allowed_radius_m == pytest.approx(1.825)
    assert check.radius_m == pytest.approx(2.129, abs=1e-3)
    assert check.footprint_m == pytest.approx(2.704, abs=1e-3)
    assert check.required_lateral_acceleration_mps2 == pytest.approx(8.767, abs=1e-3)
    assert check.lateral_acceleration_mps2 == pytest.approx(7.515, abs=1e-3)
    assert check.lateral_acceleration_margin_mps2 == pytest.approx(-1.252, abs=1e-3)


def test_roll_entry_without_ramp_or_lag_is_rate_times_time():
    assert roll_entry_bank(5.0, 1e-9, 0.0, 0.2) == pytest.approx(1.0, rel=1e-6)
    lagged = roll_entry_bank(5.0, 0.05, 0.0, 0.2)
    assert lagged == pytest.approx(5.0 * (0.2 - 0.05 * (1 - math.exp(-4))), rel=1e-4)
