"""Stage `updraft` through the pipeline runner: inputs from the measurements stage, declared outputs, metrics."""

from __future__ import annotations


import numpy as np
import pytest

from nausicaa.core.artefact import load_artefact
from nausicaa.core.pipeline import Pipeline
from nausicaa.core.runner import Runner
from nausicaa.updraft.fit import MODELS
from nausicaa.updraft.measurements import write_measurements
from nausicaa.updraft.surrogates import SurrogateSet, load_field
from nausicaa.updraft.task import UpdraftFit
from updraft_helpers import project, synthetic_survey


TINY = {
    "search": {"losses": ["soft_l1"], "f_scales": [1.5], "gammas": [[0.05, 0.2, 0.7, 1.5, 1]], "search_starts": 1, "n_starts": 1},
    "gp": {"kernels": ["matern52"], "alpha_scales": [1.0], "cv_folds": 1, "n_starts": 1, "max_iter": 20, "lpo_max_iter": 2},
    "tables": {"gp_mean_step_m": [0.2, 0.2, 0.1], "gp_std_step_m": [0.4, 0.4, 0.3], "error_points": 100},
    "workers": 1,
}


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    tmp_path = tmp_path_factory.mktemp("updraft-stage")
    source = write_measurements(synthetic_survey(planes=(0.2, 0.5, 1.0)), tmp_path / "survey")
    root = project(tmp_path, source, TINY)
    manifest = Runner(Pipeline(root)).run("updraft", log=lambda line: None)
    return root, manifest


def test_stage_writes_every_declared_output_and_the_issue_metric_keys(built):
    root, manifest = built
    artefact = load_artefact(root / "artefacts" / "updraft")
    assert set(manifest.files) == {output.name for output in UpdraftFit.outputs}
    assert set(manifest.metrics) == {"single"}
    assert set(manifest.metrics["single"]) == set(MODELS)
    for model in MODELS:
        assert set(manifest.metrics["single"][model]) == {"sae", "wrmse", "sae_lpo", "wrmse_lpo"}
    surrogates = artefact.json("surrogates.json", SurrogateSet)
    assert surrogates.layouts["single"].sigma_source == "grid sigma_mps (given per point)"


def test_report_shows_our_figures_beside_table_4_1(built):
    root, _ = built
    html = UpdraftFit.report_html(load_artefact(root / "artefacts" / "updraft"))
    assert "SAE thesis" in html and "128" in html  # the thesis' single-fan plume SAE


def test_simulator_loads_a_field_from_the_artefact(built):
    root, _ = built
    field = load_field(root / "artefacts" / "updraft", "single", "gp")
    w = field.w(np.array([4.2 + 0.4]), np.array([2.4]), np.array([0.33 + 0.5]))
    assert 0.5 < w[0] < 6.0


def test_search_table_records_every_candidate_and_one_selection_per_model(built):
    root, _ = built
    rows = (root / "artefacts" / "updraft" / "search.csv").read_text().splitlines()[1:]
    selected = [row.split(",")[1] for row in rows if row.endswith("True")]
    assert sorted(selected) == sorted(MODELS)


def test_rerun_with_unchanged_inputs_is_skipped(built):
    root, manifest = built
    lines = []
    again = Runner(Pipeline(root)).run("updraft", log=lines.append)
    assert again.id == manifest.id
    assert any("updraft: skipped, up to date" in line for line in lines)


