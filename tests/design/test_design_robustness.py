"""Uncertainty scenarios (Algorithm E.2) and the selected design's sensitivities against Table 5.2 (Algorithm E.3)."""

from __future__ import annotations

import math

import numpy
import pytest

from nausicaa.design.model import GEOMETRY_VARIABLES
from nausicaa.design.params import Families
from nausicaa.design.scenarios import FAMILIES, audit_candidates, sample_scenarios
from nausicaa.design.sensitivity import OUTPUTS
from nausicaa.design.thesis import SENSITIVITIES

@pytest.fixture(scope="module")
def table(selected_sensitivities):
    return {(e.parameter, e.output): e for e in selected_sensitivities}


def test_eight_scenarios_two_per_family_all_trim_and_are_audited(solved, params, trim):
    robustness = params.robustness.model_copy(update={"n_scenarios": 8, "families": Families(mild=2, harsh=2, gust=2, compound=2)})
    scenarios = sample_scenarios(robustness)
    audit, = audit_candidates(trim, [(solved.start, solved.z, solved.objective)], scenarios, params, workers=2)
    assert [r.scenario.family for r in audit.results] == [f for f in FAMILIES for _ in range(2)]
    assert all(r.trimmed for r in audit.results)
    gust_results = [r for r in audit.results if r.scenario.family == "gust"]
    # An updraft leaves the air-relative sink alone and moves the angle of attack (Fig. 5.1's reading).
    for r in gust_results:
        assert r.outputs["sink_mps"] == pytest.approx(solved.outputs["sink_mps"], rel=1e-6)
        assert r.outputs["gust_alpha_deg"] != 0.0
    harsh = [r for r in audit.results if r.scenario.family == "harsh"]
    assert all(r.outputs["sink_mps"] > solved.outputs["sink_mps"] for r in harsh)  # mass and drag only grow
    assert 0.0 <= audit.feasible_fraction <= 1.0 and math.isfinite(audit.tail_sink_mps)


@pytest.fixture(scope="module")
def thesis_scale_audit(selection, solved):
    """The nominal optimum's audit under the 100 thesis scenarios, from the thesis-scale selection."""
    return next(a for a in selection.audits if a.candidate == solved.start)


def test_all_100_thesis_scenarios_of_the_optimum_are_evaluated_and_the_fraction_reported(thesis_scale_audit):
    assert len(thesis_scale_audit.results) == 100 and all(r.outputs for r in thesis_scale_audit.results)
    assert all(r.trimmed for r in thesis_scale_audit.results)
    assert 0.0 <= thesis_scale_audit.feasible_fraction <= 1.0


def test_the_nominal_optimum_alone_loses_static_stability_in_a_few_aft_cg_scenarios(thesis_scale_audit):
    """Why the selection needs more than one candidate: AeroBuildup/NeuralFoil's neutral point on NACA 0002
    at Re 7e4 moves forward as alpha falls, and an aft CG with a positive wing-incidence bias (the wing
    trims at a lower alpha) crosses it."""
    failed = [r for r in thesis_scale_audit.results if not r.feasible]
    assert 0 < len(failed) <= 5
    assert all(r.failures == ["statically unstable"] for r in failed)


@pytest.mark.parametrize("parameter, output", [(p, q) for p in GEOMETRY_VARIABLES for q in OUTPUTS])
def test_sensitivities_have_the_signs_of_table_5_2(table, parameter, output):
    entry = table[(parameter, output)]
    assert entry.status == "stable"
    assert numpy.sign(entry.value) == numpy.sign(SENSITIVITIES[parameter][output])


def test_sensitivities_the_thesis_reports_as_near_zero_are_small_here_too(table):
    for (parameter, output), thesis in ((("chord_m", "sink_mps"), 0.001), (("vtail_height_m", "roll_time_s"), 0.001)):
        assert abs(table[(parameter, output)].value) < 0.05, (parameter, output, thesis)


def test_static_margin_is_the_most_geometry_sensitive_output_as_in_table_5_2(table):
    for parameter in GEOMETRY_VARIABLES[:4]:
        others = [abs(table[(parameter, q)].value) for q in OUTPUTS if q != "static_margin"]
        assert abs(table[(parameter, "static_margin")].value) > max(others)


def test_span_and_tail_arm_sit_on_bounds_so_their_differences_are_one_sided(table):
    assert table[("span_projected_m", "sink_mps")].scheme == "backward"
    assert table[("tail_arm_m", "sink_mps")].scheme == "forward"
    assert table[("chord_m", "sink_mps")].scheme == "central"
