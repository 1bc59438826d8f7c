"""params/updraft.yaml: loads under both profiles, holds the thesis' choices, refuses bad values."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from nausicaa.core.errors import ParamsError
from nausicaa.core.params import load_params
from nausicaa.updraft.reference import THESIS_CHOICES
from nausicaa.updraft.task import UpdraftFit

PARAMS = Path(__file__).resolve().parents[2] / "params" / "updraft.yaml"


@pytest.mark.parametrize("profile", ["thesis", "smoke"])
def test_params_file_loads(profile):
    assert load_params(UpdraftFit.Params, PARAMS, profile).workers <= 2


@pytest.mark.parametrize("layout", ["single", "four"])
def test_thesis_choices_are_inside_the_search_space(layout):
    params = load_params(UpdraftFit.Params, PARAMS, "thesis")
    choice = THESIS_CHOICES[layout]
    n_fans = len(choice["f_scale"])
    candidates = params.search.candidates("harmonic", layout, n_fans)
    matches = [
        c for c in candidates
        if c.loss == choice["loss"] and c.f_scale == choice["f_scale"]
        and c.gamma == choice["gamma"]
    ]
    assert matches, f"{layout}: thesis choice {choice} not among the {len(candidates)} harmonic candidates"
    assert choice["kernel"] in params.gp.kernels
    assert "polar" in params.gp.inputs  # eq. 4.15's inputs
    assert choice["alpha_scale"] in params.gp.alpha_scales
    assert set(params.search.losses) >= {"soft_l1", "huber", "cauchy"}


def test_unknown_field_is_named(tmp_path):
    data = yaml.safe_load(PARAMS.read_text())
    data["search"]["lossses"] = ["soft_l1"]
    path = tmp_path / "updraft.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ParamsError, match=r"search.lossses: unknown field"):
        load_params(UpdraftFit.Params, path)


def test_unknown_loss_and_bad_gamma_are_refused(tmp_path):
    data = yaml.safe_load(PARAMS.read_text())
    data["search"]["losses"] = ["l3"]
    data["search"]["gammas"] = [[0.05, 0.2, 0.7, 1.5, 0]]
    path = tmp_path / "updraft.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ParamsError, match=r"(?si)search.losses.0: .*found .l3.*search.gammas: .*N >= 1"):
        load_params(UpdraftFit.Params, path)


def test_fan_groups_must_cover_every_fan():
    params = load_params(UpdraftFit.Params, PARAMS)
    with pytest.raises(ValueError, match="must cover fans 0..3 exactly once"):
        params.search.model_copy(update={"fan_groups": {"four": ((0, 2), (1,))}}).candidates("harmonic", "four", 4)
