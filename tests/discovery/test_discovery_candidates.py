"""The candidate library: named effects of the dynamics registry, one regressor mechanism for all."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

from nausicaa.discovery.candidates import Candidate, Library, default_library, regressors, residual_candidate
from nausicaa.discovery.residuals import measure_motions
from nausicaa.twin.glider import VOCABULARY
from discovery_support import TRUTH_TO_CANDIDATE, twin_throws


def test_the_default_library_names_every_truth_effect_of_the_virtual_arena_it_can_express():
    names = set(default_library().names)
    for truth, (candidate, _) in TRUTH_TO_CANDIDATE.items():
        assert truth in VOCABULARY
        assert candidate in names, f"{truth} has no candidate {candidate}"


def test_every_candidate_is_an_effect_the_plant_accepts(plant):
    library = default_library()
    assert len(library) == len(set(library.names)) >= 45
    for candidate in library.candidates:
        assert plant.with_effects(candidate.spec(candidate.step)).effects[-1].name == candidate.effect["name"]


def test_a_residual_coefficient_regressor_is_exactly_linear(plant):
    motions, _ = measure_motions(twin_throws({}, seed=4, per_block=1))
    base = Library(candidates=(residual_candidate("Cn", "beta"),))
    bigger = Library(candidates=(base.candidates[0].model_copy(update={"step": 0.3}),))
    small, large = regressors(plant, motions, base)[0], regressors(plant, motions, bigger)[0]
    assert np.abs(small).max() > 0.0
    np.testing.assert_allclose(small, large, rtol=1e-6, atol=1e-12 * np.abs(small).max())


def test_an_actuator_candidate_acts_through_the_realised_surfaces(plant):
    motions, _ = measure_motions(twin_throws({}, seed=4, per_block=1))
    library = Library(candidates=(default_library()["aileron_neutral_offset"],))
    column = regressors(plant, motions, library)[0][..., 0]
    # At the launch the surfaces sit where the launch state has them: the offset arrives with the first
    # command, a command delay later, and the regressor (smoothed by a kernel shorter than that delay)
    # is still exactly zero at t = 0; afterwards the offset rolls the glider.
    t = motions[0].t
    early = (t >= 0.0) & (t < 0.004)
    assert early.any() and np.abs(column[early]).max() == 0.0
    late = t > 0.3
    assert np.abs(column[late, 3]).min() > 0.0
    assert np.abs(column[late, 3]).max() > np.abs(column[late, 4]).max()


def test_coefficients_an_effect_type_refuses_are_not_admissible():
    library = default_library()
    assert library["extra_command_delay"].admissible(0.03)
    assert not library["extra_command_delay"].admissible(-0.01)
    assert not library["rudder_effectiveness_scale"].admissible(-1.2)  # a scale of -0.2
    assert library["rudder_effectiveness_scale"].spec(-0.3)["value"] == pytest.approx(0.7)


def test_a_candidate_must_name_a_registered_effect_and_leave_its_value_free():
    with pytest.raises(ValidationError, match="unknown effect 'wing_warp'"):
        Candidate(name="warp", effect={"name": "wing_warp"}, step=0.1)
    with pytest.raises(ValidationError, match="leave 'value' out"):
        Candidate(name="cm", effect={"name": "residual_coefficient", "target": "Cm", "feature": "bias", "value": 1},
                  step=0.01)
    with pytest.raises(ValidationError, match="repeated: Cm_bias"):
        Library(candidates=(residual_candidate("Cm", "bias"), residual_candidate("Cm", "bias")))
