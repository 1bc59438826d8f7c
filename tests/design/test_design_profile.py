"""The objective profile along the chord, and the robust selection among its near-optimal designs.

Our objective is flat in chord: J rises less than 0.1% across the thesis' value. The designs in that
valley cannot be told apart by the nominal objective, so the robust ranking of Algorithm E.2 chooses
between them; it picks one that keeps every scenario feasible, as the thesis' design does (Fig. 5.1).
"""

from __future__ import annotations

import pytest

from nausicaa.design.model import DESIGN_VARIABLES
from nausicaa.design.params import Profile
from nausicaa.design.profile import profile_values
from nausicaa.design.sensitivity import sensitivities

from design_support import TABLE_5_1


def test_profile_values_step_out_from_the_optimum_nearest_first_and_stay_in_bounds():
    values = profile_values(0.16, Profile(step_m=0.05, steps=3), (0.10, 0.30))
    assert values == pytest.approx([0.11, 0.21, 0.26])


def test_every_pinned_solve_holds_its_chord_and_costs_no_less_than_the_optimum(chord_profile):
    for point in chord_profile.points:
        assert point.solution.feasible
        assert point.solution.z[5] == pytest.approx(point.value, abs=1e-8)
        assert chord_profile.rise(point) >= -1e-6


def test_profiled_designs_are_numbered_after_the_multistart_and_say_where_they_come_from(chord_profile):
    starts = [p.solution.start for p in chord_profile.points]
    assert sorted(starts) == list(range(1, 1 + len(starts)))
    assert all(p.solution.origin.startswith("profile chord_m=") for p in chord_profile.points)


def test_the_thesis_chord_costs_less_than_a_tenth_of_a_percent_of_our_optimum(chord_profile):
    reference = chord_profile.reference
    assert reference is not None and reference.value == pytest.approx(0.1646)
    assert 0.0 <= chord_profile.rise(reference) < 1e-3
    low, high = chord_profile.near_optimal_interval(1e-3)
    assert low <= chord_profile.optimum_value <= high and high >= reference.value


def test_at_the_thesis_chord_the_sink_is_nearly_stationary_in_chord_as_table_5_2_says(chord_profile, params, trim):
    """Table 5.2: +0.001. Ours at our own (5% smaller) optimum chord is -0.019; at the thesis' chord it is ~0."""
    entry, = sensitivities(chord_profile.reference.solution.z, params, trim, outputs=("sink_mps",), parameters=("chord_m",))
    assert abs(entry.value) < 0.005


def test_the_reference_chord_is_never_a_candidate(chord_profile, params):
    candidates = chord_profile.candidates(params.profile.near_optimal)
    assert chord_profile.reference.solution not in candidates
    assert all(chord_profile.rise(p) <= params.profile.near_optimal for p in chord_profile.points if p.solution in candidates)


def test_the_robust_ranking_audits_the_near_optimal_designs_beside_the_optimum(selection, chord_profile, params):
    origins = [selection.solution(a).origin for a in selection.audits]
    assert origins.count("multistart") == 1
    assert len(origins) == 1 + len(chord_profile.candidates(params.profile.near_optimal)) >= 3
    assert all(len(a.results) == 100 for a in selection.audits)


def test_the_selected_design_keeps_all_100_scenarios_feasible_as_in_fig_5_1(selection):
    assert selection.selected.feasible_fraction == 1.0


def test_the_selected_design_costs_less_than_a_tenth_of_a_percent_of_the_optimum(selected, solved, params):
    assert 0.0 <= selected.objective / solved.objective - 1 <= params.profile.near_optimal


@pytest.mark.parametrize("name", list(TABLE_5_1))
def test_the_selected_geometry_is_within_5_percent_of_table_5_1(selected, name):
    assert selected.z[DESIGN_VARIABLES.index(name)] == pytest.approx(TABLE_5_1[name], rel=0.05)


def test_the_selected_sink_is_within_5_percent_of_table_5_1(selected):
    assert selected.outputs["sink_mps"] == pytest.approx(0.670, rel=0.05)
