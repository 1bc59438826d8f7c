"""Adopting a found effect is a declarative params change; the refit reuses sysid's calibration."""

from __future__ import annotations

import textwrap

import pytest
import yaml

from nausicaa.core.errors import ParamsError
from nausicaa.core.params import load_params
from nausicaa.discovery.adopt import adopt_into, adoption_patch, adoption_yaml, prior_plant
from nausicaa.sysid.parameters import apply, by_name, thesis_parameters
from nausicaa.sysid.task import SysidParams
from discovery_support import REPO

FOUND = [{"name": "aileron_neutral_offset", "value": 0.0262}, {"name": "residual_coefficient", "target": "Cn",
                                                                 "feature": "beta", "regime": "all", "value": 0.02}]


def test_adopt_yaml_is_the_sysid_params_patch_that_puts_the_effects_in_the_plant(plant):
    patch = yaml.safe_load(adoption_yaml(FOUND, existing=[{"name": "extra_command_delay", "value": 0.01}]))
    assert patch == adoption_patch(FOUND, [{"name": "extra_command_delay", "value": 0.01}])
    assert [e["name"] for e in patch["plant"]["effects"]] == ["extra_command_delay", *[e["name"] for e in FOUND]]
    params = SysidParams.model_validate(patch)
    adopted = plant.with_updates(params.plant)
    assert [e.name for e in adopted.effects] == ["extra_command_delay", "aileron_neutral_offset", "residual_coefficient"]


def test_adopt_into_keeps_the_rest_of_the_params_file_and_is_idempotent(tmp_path):
    path = tmp_path / "sysid.yaml"
    original = (REPO / "params" / "sysid.yaml").read_text()
    path.write_text(original)
    data = adopt_into(path, FOUND)
    text = path.read_text()
    assert data["plant"]["effects"] == FOUND
    assert text.startswith(original.split("calibration:")[0])  # the header comments are untouched
    assert "profiles:" in text and "# Q_y of eq. 6.18" in text
    assert load_params(SysidParams, path, "smoke").plant["effects"] == FOUND
    adopt_into(path, FOUND)  # the same effects again: nothing changes
    assert path.read_text() == text


def test_adopt_into_appends_to_an_existing_plant_block_and_leaves_the_next_key_alone(tmp_path):
    path = tmp_path / "sysid.yaml"
    path.write_text(textwrap.dedent("""\
        # top comment
        plant:
          # built with an earlier discovery
          effects:
            - {name: extra_command_delay, value: 0.01}
          wind_sampling: cg

        calibration:
          seed: 7  # keep me
        """))
    data = adopt_into(path, FOUND[:1])
    text = path.read_text()
    assert data["plant"]["effects"] == [{"name": "extra_command_delay", "value": 0.01}, FOUND[0]]
    assert data["plant"]["wind_sampling"] == "cg"
    assert text.startswith("# top comment\n") and "seed: 7  # keep me" in text
    assert yaml.safe_load(text)["calibration"] == {"seed": 7}


def test_adopt_into_names_the_file_and_field_when_the_plant_block_is_not_a_mapping(tmp_path):
    path = tmp_path / "sysid.yaml"
    path.write_text("plant: [1, 2]\n")
    with pytest.raises(ParamsError, match=r"sysid.yaml: field 'plant' must be a mapping"):
        adopt_into(path, FOUND)
    with pytest.raises(ParamsError, match="params file not found"):
        adopt_into(tmp_path / "missing.yaml", FOUND)


def test_the_prior_plant_is_recovered_from_a_calibrated_plant_and_its_estimates(plant):
    family = thesis_parameters()
    chosen = by_name(family, ["Cm_att", "Cn_beta_attached", "gamma_r_attached"])
    calibrated = apply(plant, chosen, [0.13, -0.02, 0.6])
    estimates = {"Cm_att": (0.1131, 0.13), "Cn_beta_attached": (-0.0343, -0.02), "gamma_r_attached": (0.85, 0.6)}
    assert prior_plant(calibrated, estimates) == plant
    with pytest.raises(ParamsError, match="Cm_fancy"):
        prior_plant(calibrated, {"Cm_fancy": (0.0, 1.0)})
