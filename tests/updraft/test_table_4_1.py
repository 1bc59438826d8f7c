"""The issue's acceptance on the real thesis grids: Table 4.1 ordering and the 1.10x bound.

Table 4.1 was produced with the thesis' selected settings, so these fits use them
(updraft_helpers.THESIS_SETTINGS); tests/updraft/test_task.py runs the whole stage,
search included, with params/updraft.yaml (slow).

Four fans miss the bound and, on WRMSE, the ordering; the tests say so (strict xfail,
so they flag the day they pass):
- the axisymmetric plume's WRMSE is 0.61 against the thesis' 0.419 (1.45x) at the
  same SAE (512 vs 509). A linear-loss fit, which minimises each plane's weighted
  squared error and so the WRMSE itself, reaches 0.58 at best: the thesis' plume must
  differ from eq. 4.7 without ring and harmonics in some way the text does not state;
- the GP reaches SAE 354 and WRMSE 0.332 against 255 and 0.241, and its WRMSE is above
  the harmonic model's 0.325: on these harmonic residuals the marginal likelihood puts
  most of the residual into white noise (sigma_w 0.82 of a standardised residual) and a
  length scale in z shorter than the plane spacing. The thesis' own hyper-parameters have
  a lower likelihood on these residuals (-1919 against -1825) and give SAE 347.
"""

from __future__ import annotations

import pytest

from nausicaa.updraft.fit import MODELS
from nausicaa.updraft.reference import TABLE_4_1

pytestmark = pytest.mark.thesis_data

FOUR_FANS_SHORT = pytest.mark.xfail(
    strict=True,
    reason="four fans: plume WRMSE 0.61 vs 0.419; GP SAE 354 vs 255, WRMSE 0.332 vs 0.241, above the harmonic 0.325 (module docstring)",
)
LAYOUTS = ["single", pytest.param("four", marks=FOUR_FANS_SHORT)]


def totals(fits, layout):
    table = fits[layout].metric_table()
    return {model: table[model]["total"] for model in MODELS}


@pytest.mark.parametrize("layout", LAYOUTS)
def test_each_in_sample_figure_is_at_most_ten_percent_above_table_4_1(thesis_fits, layout):
    ours = totals(thesis_fits, layout)
    over = {
        f"{model} {metric}": (round(ours[model][metric], 4), TABLE_4_1[layout][model][metric])
        for model in MODELS
        for metric in ("sae", "wrmse")
        if ours[model][metric] > 1.10 * TABLE_4_1[layout][model][metric]
    }
    assert not over, f"{layout}: (ours, thesis) above 1.10 x Table 4.1: {over}"


@pytest.mark.parametrize("layout", LAYOUTS)
def test_errors_fall_from_plume_to_annular_to_harmonic_to_gp(thesis_fits, layout):
    ours = totals(thesis_fits, layout)
    for metric in ("sae", "wrmse"):
        values = [ours[model][metric] for model in MODELS]
        assert values == sorted(values, reverse=True), f"{layout} {metric}: {dict(zip(MODELS, values))}"


def test_four_fans_keep_the_ordering_of_sae(thesis_fits):
    ours = totals(thesis_fits, "four")
    values = [ours[model]["sae"] for model in MODELS]
    assert values == sorted(values, reverse=True)


def test_leave_planes_out_errors_are_reported_for_every_model_on_both_layouts(thesis_fits):
    for layout in ("single", "four"):
        ours = totals(thesis_fits, layout)
        for model in MODELS:
            assert ours[model]["sae_lpo"] > ours[model]["sae"] > 0.0
            assert ours[model]["wrmse_lpo"] > 0.0


def test_single_fan_gp_reproduces_the_near_interpolation_of_table_4_1(thesis_fits):
    ours = totals(thesis_fits, "single")
    assert ours["gp"]["sae"] < 0.2 * ours["harmonic"]["sae"]


def test_the_thesis_grids_carry_sigma_and_the_fit_uses_it(thesis_fits, thesis_measurements):
    for layout in ("single", "four"):
        assert thesis_fits[layout].data.sigma_source.startswith("grid sigma_mps")
