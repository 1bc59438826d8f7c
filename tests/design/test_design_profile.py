"""The objective profile along the chord: the thesis' chord lies in the flat valley of our objective."""

from __future__ import annotations

import pytest

from nausicaa.design.params import Profile
from nausicaa.design.profile import objective_profile, profile_values
from nausicaa.design.sensitivity import sensitivities
from nausicaa.design.thesis import thesis_geometry


@pytest.fixture(scope="module")
def chord_profile(model, solved, params):
    small = params.model_copy(update={"profile": Profile(points=2, relative_half_width=0.08)})
    return objective_profile(model, solved, small, reference=thesis_geometry("chord_m"))


def test_profile_values_span_the_optimum_stay_in_bounds_pass_through_the_reference_and_skip_the_optimum():
    values = profile_values(0.16, Profile(points=3, relative_half_width=0.5), (0.10, 0.30), reference=0.1646)
    assert values == pytest.approx([0.10, 0.1646, 0.24])


def test_every_pinned_solve_holds_its_chord_and_costs_no_less_than_the_optimum(chord_profile):
    for point in chord_profile.points:
        assert point.solution.feasible
        assert point.solution.z[5] == pytest.approx(point.value, abs=1e-8)
        assert chord_profile.rise(point) >= -1e-6


def test_the_thesis_chord_costs_less_than_a_tenth_of_a_percent_of_our_optimum(chord_profile):
    reference = chord_profile.reference
    assert reference is not None and reference.value == pytest.approx(0.1646)
    assert 0.0 <= chord_profile.rise(reference) < 1e-3
    low, high = chord_profile.near_optimal_interval(1e-3)
    assert low <= chord_profile.optimum_value <= high and high >= reference.value


def test_at_the_thesis_chord_the_sink_is_nearly_stationary_in_chord_as_table_5_2_says(chord_profile, params, trim):
    """Table 5.2: +0.001. Ours at our own (5% smaller) chord is -0.019; at the thesis' chord it is ~0."""
    entry, = sensitivities(chord_profile.reference.solution.z, params, trim, outputs=("sink_mps",), parameters=("chord_m",))
    assert abs(entry.value) < 0.005
