"""The issue's acceptance on the real thesis grids: the whole stage, search included, beside Table 4.1.

One figure is out of reach and the test says so (strict xfail, so it flags the day it passes):
the four-fan axisymmetric plume's WRMSE. Ours is 0.61 against the thesis' 0.419 at the same SAE
(512 against 509). WRMSE is what a linear-loss, sigma-weighted fit of each plane minimises, and
that fit reaches 0.58 at best; freeing the fan centres as well reaches 0.56
(test_no_plume_of_eq_4_7_reaches_the_thesis_four_fan_wrmse). The thesis' plume must differ from
eq. 4.7 without ring and harmonics in some way the text does not state.
"""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.updraft import metrics
from nausicaa.updraft.annular import FitSettings, RingModel, fit_plane
from nausicaa.updraft.fit import MODELS
from nausicaa.updraft.gp import GPInputs
from nausicaa.updraft.surrogates import rebuild_gp
from nausicaa.updraft.reference import TABLE_4_1

pytestmark = pytest.mark.thesis_data

PLUME_FLOOR = "four-fan plume WRMSE 0.61 vs 0.419: no plume of eq. 4.7 gets below 0.58 on these grids (module docstring)"
BOUND_CASES = [
    pytest.param(layout, model, metric, marks=pytest.mark.xfail(strict=True, reason=PLUME_FLOOR))
    if (layout, model, metric) == ("four", "plume", "wrmse")
    else (layout, model, metric)
    for layout in ("single", "four")
    for model in MODELS
    for metric in ("sae", "wrmse")
]


@pytest.mark.parametrize(("layout", "model", "metric"), BOUND_CASES)
def test_each_in_sample_figure_is_at_most_ten_percent_above_table_4_1(thesis_stage, layout, model, metric):
    ours, thesis = thesis_stage[0][layout][model][metric], TABLE_4_1[layout][model][metric]
    assert ours <= 1.10 * thesis, f"{layout} {model} {metric}: ours {ours:.4g}, thesis {thesis:.4g} ({ours / thesis:.3f}x)"


@pytest.mark.parametrize("layout", ["single", "four"])
@pytest.mark.parametrize("metric", ["sae", "wrmse"])
def test_errors_fall_from_plume_to_annular_to_harmonic_to_gp(thesis_stage, layout, metric):
    values = [thesis_stage[0][layout][model][metric] for model in MODELS]
    assert values == sorted(values, reverse=True), f"{layout} {metric}: {dict(zip(MODELS, values))}"


def test_leave_planes_out_errors_are_reported_for_every_model_on_both_layouts(thesis_stage):
    for layout in ("single", "four"):
        for model in MODELS:
            totals = thesis_stage[0][layout][model]
            assert totals["sae_lpo"] > totals["sae"] > 0.0
            assert totals["wrmse_lpo"] > 0.0


def test_single_fan_gp_reproduces_the_near_interpolation_of_table_4_1(thesis_stage):
    single = thesis_stage[0]["single"]
    assert single["gp"]["sae"] < 0.2 * single["harmonic"]["sae"]


def test_the_selected_gp_generalises_no_worse_than_the_best_candidate_on_held_out_planes(thesis_stage):
    rows = [row for row in thesis_stage[2] if row["model"] == "gp"]
    for layout in ("single", "four"):
        candidates = [row for row in rows if row["layout"] == layout]
        selected = [row for row in candidates if row["selected"] == "True"]
        assert len(selected) == 1 and selected[0]["tied"] == "True"
        best = min(float(row["wrmse"]) for row in candidates)
        assert float(selected[0]["wrmse"]) <= 1.02 * best


def test_the_thesis_grids_carry_sigma_and_the_fit_uses_it(thesis_stage):
    for layout in ("single", "four"):
        assert thesis_stage[1].layouts[layout].sigma_source.startswith("grid sigma_mps")


def test_no_plume_of_eq_4_7_reaches_the_thesis_four_fan_wrmse(thesis_measurements):
    """A linear-loss fit minimises each plane's weighted squared error, so its WRMSE bounds every plume's from below."""
    grid = thesis_measurements.grid.where(thesis_measurements.grid.layout == "four")
    centres = thesis_measurements.layouts["four"].centres
    model = RingModel.named("plume", centres, 0)
    error = np.empty(len(grid.w_mean_mps))
    for plane in np.unique(grid.plane):
        rows = grid.plane == plane
        fit = fit_plane(model, grid.xy[rows], grid.w_mean_mps[rows], grid.sigma_mps[rows],
                        FitSettings(loss="linear", f_scale=(1.0,)), n_starts=8)
        error[rows] = model.evaluate(fit.theta, grid.xy[rows]) - grid.w_mean_mps[rows]
    assert metrics.wrmse(error, grid.sigma_mps) > 1.10 * TABLE_4_1["four"]["plume"]["wrmse"]


@pytest.mark.parametrize("layout", ["single", "four"])
def test_the_gp_rebuilt_from_the_artefact_reproduces_the_reported_in_sample_sae(thesis_stage, layout):
    recorded = thesis_stage[1].layouts[layout].gp
    gp = rebuild_gp(recorded)
    inputs = GPInputs(np.asarray(recorded.features), np.asarray(recorded.owner), np.asarray(recorded.weight), len(recorded.residual))
    error = gp.predict(inputs) - np.asarray(recorded.residual)  # = (harmonic + GP) - measured
    assert metrics.sae(error) == pytest.approx(thesis_stage[0][layout]["gp"]["sae"], rel=1e-6)
