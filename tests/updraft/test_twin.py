"""On the virtual arena's survey, the residual annular GP recovers the true mean field better than the plume.

The twin's fan field is richer than every surrogate (split-Gaussian rings, twisting
harmonics, swirl, merging, turbulence); the survey reads it with a noisy, floored
probe and leaves sigma_i to eq. 4.3 from its point records, as the thesis did.
"""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.twin.survey import FieldPhysics, SurveyCase, SurveyProcedure, survey
from nausicaa.updraft.fit import FitConfig, GPSearch, ParametricSearch, fit_layouts
from nausicaa.updraft.surrogates import TableSettings, build_field, describe_layout, tabulate

CONFIG = FitConfig(
    search=ParametricSearch(losses=("soft_l1",), f_scales=(1.5,), gammas=((0.05, 0.20, 0.70, 1.5, 2),), search_starts=1, n_starts=3),
    gp=GPSearch(kernels=("matern32",), alpha_scales=(1.2,), cv_folds=1, n_starts=1, max_iter=40, lpo_max_iter=3),
)


@pytest.fixture(scope="module")
def twin_fit():
    case = SurveyCase(fans="single")
    # Four of the thesis' seven planes keep the test quick; the held-out points are off the grid.
    measurements = survey({"single": case}, SurveyProcedure(planes_m=(0.2, 0.5, 1.1, 2.2)), seed=0)
    fit = fit_layouts(measurements, CONFIG)["single"]
    tables, error = tabulate(fit, TableSettings(gp_std_step_m=(0.4, 0.4, 0.2), error_points=200))
    layout = describe_layout(fit, error, True)
    truth = FieldPhysics().field(case, seed=0)  # survey() seeds case k's field with seed * 1000 + k
    return fit, layout, tables, truth


def held_out_points(fit, n=3000, seed=11):
    """Random points off the survey grid, within 1.2 m of the fan, at every surveyed height."""
    rng = np.random.default_rng(seed)
    centre = fit.data.centres[0]
    radius, angle = 1.2 * np.sqrt(rng.uniform(size=n)), rng.uniform(0, 2 * np.pi, n)
    xy = centre + np.column_stack([radius * np.cos(angle), radius * np.sin(angle)])
    z = rng.choice(fit.data.plane_heights, n) + fit.data.outlet_height_m
    return np.column_stack([xy, z])


def test_survey_sigma_comes_from_the_point_records(twin_fit):
    fit, *_ = twin_fit
    assert fit.data.sigma_source == "eq. 4.3 from the point time series"
    assert np.all(fit.data.sigma > 0)


def test_gp_recovers_the_true_mean_field_at_held_out_points_better_than_the_plume(twin_fit):
    fit, layout, tables, truth = twin_fit
    points = held_out_points(fit)
    true_w = truth.mean_velocity(points)[:, 2]
    rms = {
        model: float(np.sqrt(np.mean((build_field(layout, model, tables).w(*points.T) - true_w) ** 2)))
        for model in ("plume", "harmonic", "gp")
    }
    assert rms["gp"] < rms["plume"], rms
