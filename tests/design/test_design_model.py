"""The sizing model at the thesis design, and the nominal IPOPT solve, against Tables 5.1 and E.11–E.16."""

from __future__ import annotations

import numpy
import pytest

from nausicaa.design.analysis import describe, evaluate_numbers
from nausicaa.design.model import CORE_DERIVATIVES, DESIGN_VARIABLES, NOMINAL
from nausicaa.design.multistart import initial_guesses, select_candidates
from nausicaa.design.params import Solver
from nausicaa.design.workflow import NoFeasibleDesign, run_sizing

from design_support import TABLE_5_1, THESIS_GEOMETRY, THESIS_Z



def test_traced_model_gives_the_plain_evaluation(model, params):
    traced = model(THESIS_Z)
    plain = evaluate_numbers(THESIS_Z, params, derivatives=CORE_DERIVATIVES)
    for name in ("mass_kg", "CL", "CD", "Cm", "static_margin", "roll_time_s", "J"):
        assert traced[name] == pytest.approx(plain[name], rel=1e-9, abs=1e-12)


def test_the_thesis_design_re_trims_to_the_performance_of_table_E12(trim):
    result = trim.solve(THESIS_GEOMETRY, NOMINAL)
    assert result.converged
    o = result.outputs
    assert result.z[0] == pytest.approx(3.808, abs=0.1)
    assert o["sink_mps"] == pytest.approx(0.6703, rel=0.01)
    assert o["LD"] == pytest.approx(9.697, rel=0.01)
    assert o["CL"] == pytest.approx(0.355, rel=0.01)
    assert o["CD"] == pytest.approx(0.0366, rel=0.01)
    assert o["wing_loading_Nm2"] == pytest.approx(9.195, rel=0.01)
    assert o["reynolds"] == pytest.approx(7.33e4, rel=0.01)


@pytest.fixture(scope="module")
def thesis_design(trim, params):
    return describe(trim.solve(THESIS_GEOMETRY, NOMINAL).z, params)


@pytest.mark.parametrize("name, thesis", [("CLa", 5.648), ("Cma", -0.565), ("Clb", -0.199), ("Cnb", 0.0257), ("Clp", -0.779), ("Cmq", -11.47), ("Clda", -0.827)])
def test_stability_derivatives_of_the_thesis_design_have_the_thesis_signs(thesis_design, name, thesis):
    assert numpy.sign(getattr(thesis_design.stability, name)) == numpy.sign(thesis)


def test_the_nominal_solve_converges_and_passes_its_audit(solved):
    assert solved.status == "Solve_Succeeded"
    assert solved.converged and solved.audit == []
    assert solved.objective == pytest.approx(2.166, rel=0.01)  # Table E.14


@pytest.mark.parametrize("name", [n for n in TABLE_5_1 if n != "chord_m"])
def test_the_optimum_geometry_that_bounds_and_constraints_hold_is_within_5_percent_of_table_5_1(solved, name):
    """The chord is held by neither, and J is flat along it: the robust ranking sets it (test_design_profile.py)."""
    value = solved.z[DESIGN_VARIABLES.index(name)]
    assert value == pytest.approx(TABLE_5_1[name], rel=0.05)


def test_the_optimum_sink_is_within_5_percent_of_table_5_1(solved):
    assert solved.outputs["sink_mps"] == pytest.approx(0.670, rel=0.05)


def test_the_optimum_uses_the_full_span_and_the_shortest_tail_arm_like_the_thesis(solved, params):
    b = params.bounds
    assert solved.z[4] == pytest.approx(b.span_projected_m.upper, abs=1e-6)
    assert solved.z[6] == pytest.approx(b.tail_arm_m.lower, abs=1e-6)
    assert solved.outputs["static_margin"] == pytest.approx(params.limits.static_margin.upper, abs=1e-5)
    assert solved.outputs["vtail_volume"] == pytest.approx(params.limits.vtail_volume.lower, abs=1e-5)


def test_an_iteration_cap_is_recorded_as_a_failed_start_and_the_others_still_count(problem, solved, params):
    capped = problem.solve(initial_guesses(params)[1], start=1, max_iterations=3)
    assert not capped.converged and not capped.feasible
    assert capped.status == "Maximum_Iterations_Exceeded"
    assert capped.outputs and numpy.all(numpy.isfinite(capped.z))
    result = select_candidates([capped, solved], params)
    assert [s.start for s in result.retained] == [0]
    assert result.n_failed == 1


def test_a_multistart_where_every_start_fails_stops_with_a_clear_error(model, params):
    capped = params.model_copy(update={"solver": Solver(n_starts=2, n_keep=1, max_iterations=2)})
    with pytest.raises(NoFeasibleDesign, match="none of the 2 starts gave a feasible design.*Maximum_Iterations_Exceeded"):
        run_sizing(capped, model=model)


@pytest.mark.slow
def test_a_start_stopped_by_the_iteration_cap_is_recorded_and_the_stage_carries_on(model, params):
    from nausicaa.design.params import Families, Sensitivity
    from nausicaa.design.tables import multistart_rows

    # With the thesis params, start 0 needs 29 IPOPT iterations and start 1 needs 22 (multistart.csv).
    capped = params.model_copy(update={
        "solver": Solver(n_starts=2, n_keep=2, max_iterations=25),
        "robustness": params.robustness.model_copy(update={"n_scenarios": 4, "families": Families(mild=1, harsh=1, gust=1, compound=1)}),
        "sensitivity": Sensitivity(relative_steps=(0.02, 0.01)),
    })
    outcome = run_sizing(capped, model=model)
    rows = multistart_rows(outcome)
    assert any(row["status"] == "Maximum_Iterations_Exceeded" and row["feasible"] is False for row in rows)
    assert outcome.selected.feasible_fraction > 0 and len(outcome.selected.results) == 4
