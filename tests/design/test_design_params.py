"""Bad params fail with a ParamsError naming the file and the field; the YAML is the thesis' numbers."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from nausicaa.core.errors import ParamsError
from nausicaa.core.params import load_params
from nausicaa.design.params import SizingParams

from design_support import ROOT


def write_params(tmp_path: Path, overrides: dict) -> Path:
    path = tmp_path / "sizing.yaml"
    path.write_text(yaml.safe_dump(overrides))
    return path


def test_a_bound_with_lower_above_upper_is_a_params_error_naming_the_field(tmp_path):
    path = write_params(tmp_path, {"bounds": {"chord_m": {"lower": 0.30, "upper": 0.10}}})
    with pytest.raises(ParamsError) as error:
        load_params(SizingParams, path)
    message = str(error.value)
    assert str(path) in message
    assert "bounds.chord_m" in message
    assert "lower bound 0.3 is greater than upper bound 0.1" in message


def test_a_negative_foam_density_is_a_params_error_naming_the_field(tmp_path):
    path = write_params(tmp_path, {"materials": {"wing_foam": {"density_kgm3": -33.0, "thickness_m": 0.006, "modulus_Pa": 1.5e6}}})
    with pytest.raises(ParamsError) as error:
        load_params(SizingParams, path)
    assert "materials.wing_foam.density_kgm3" in str(error.value)
    assert "-33.0" in str(error.value)


def test_scenario_families_must_add_up_to_the_scenario_count(tmp_path):
    path = write_params(tmp_path, {"robustness": {"n_scenarios": 100, "families": {"mild": 10, "harsh": 10, "gust": 10, "compound": 10}}})
    with pytest.raises(ParamsError, match="must equal n_scenarios"):
        load_params(SizingParams, path)


def test_retained_candidates_cannot_exceed_the_starts(tmp_path):
    path = write_params(tmp_path, {"solver": {"n_starts": 3, "n_keep": 5}})
    with pytest.raises(ParamsError, match="n_keep"):
        load_params(SizingParams, path)


def test_profiled_candidates_closer_than_the_table_E4_chord_tolerance_are_refused(tmp_path):
    path = write_params(tmp_path, {"profile": {"step_m": 0.004}})
    with pytest.raises(ParamsError, match=r"profile.step_m 0.004 must exceed the de-duplication tolerance of chord_m, 0.005 m"):
        load_params(SizingParams, path)
    assert load_params(SizingParams, write_params(tmp_path, {"profile": {"step_m": 0.004, "candidates": False}})).profile.step_m == 0.004


def test_unknown_fields_are_refused(tmp_path):
    path = write_params(tmp_path, {"mission": {"speed_kph": 23.4}})
    with pytest.raises(ParamsError, match="mission.speed_kph: unknown field"):
        load_params(SizingParams, path)


def test_the_yaml_holds_the_thesis_scale_of_tables_E4_and_E6(params):
    assert (params.solver.n_starts, params.solver.seed, params.solver.n_keep) == (30, 20, 10)
    assert (params.robustness.n_scenarios, params.robustness.seed) == (100, 30)
    assert params.solver.hessian == "limited-memory" and params.solver.max_iterations == 1000


def test_the_smoke_profile_scales_counts_down_and_nothing_else():
    thesis = load_params(SizingParams, ROOT / "params" / "sizing.yaml", "thesis")
    smoke = load_params(SizingParams, ROOT / "params" / "sizing.yaml", "smoke")
    assert smoke.solver.n_starts < thesis.solver.n_starts
    assert smoke.robustness.n_scenarios < thesis.robustness.n_scenarios
    workflow = {"solver": thesis.solver, "robustness": thesis.robustness, "sensitivity": thesis.sensitivity, "profile": thesis.profile}
    assert smoke.model_copy(update=workflow) == thesis
