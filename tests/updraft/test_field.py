"""The continuous field API the simulator samples (section 4.3.2 height interpolation, eq. 4.21)."""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.dynamics.wind import WindField
from nausicaa.updraft.fit import MODELS, FitConfig, GPSearch, ParametricSearch, fit_layouts
from nausicaa.updraft.surrogates import (
    SurrogateSet,
    TableSettings,
    build_field,
    describe_layout,
    lattice_arrays,
    load_field,
    tabulate,
    write_npz,
)
from updraft_helpers import synthetic_survey

CONFIG = FitConfig(
    search=ParametricSearch(losses=("soft_l1",), f_scales=(1.5,), gammas=((0.05, 0.2, 0.7, 1.5, 1),), search_starts=1, n_starts=2),
    gp=GPSearch(kernels=("matern52",), alpha_scales=(1.0,), cv_folds=1, n_starts=1, max_iter=40, lpo_max_iter=3),
)
TABLES = TableSettings(gp_mean_step_m=(0.1, 0.1, 0.05), gp_std_step_m=(0.4, 0.4, 0.2), error_points=300)


@pytest.fixture(scope="module")
def fitted():
    survey = synthetic_survey(planes=(0.2, 0.5, 1.0, 1.6), sigma=0.05)
    fit = fit_layouts(survey, CONFIG)["single"]
    tables, error = tabulate(fit, TABLES)
    return fit, describe_layout(fit, error, True), tables


@pytest.mark.parametrize("model", MODELS)
def test_field_at_the_planes_reproduces_the_in_sample_fit(fitted, model):
    fit, layout, tables = fitted
    field = build_field(layout, model, tables)
    data = fit.data
    w = field.w(data.xy[:, 0], data.xy[:, 1], data.z_fan + data.outlet_height_m)
    np.testing.assert_allclose(w, fit.in_sample[model], atol=1e-4 if model == "gp" else 1e-9)


def test_gp_field_between_nodes_stays_within_the_reported_tabulation_error(fitted):
    fit, layout, tables = fitted
    field = build_field(layout, "gp", tables)
    harmonic = build_field(layout, "harmonic", tables)
    rng = np.random.default_rng(5)
    points = rng.uniform([2.6, 0.8, 0.53], [5.8, 4.0, 1.9], size=(400, 3))
    exact = fit.gp_residual(points[:, :2], points[:, 2] - 0.33)
    tabulated = field.w(*points.T) - harmonic.w(*points.T)
    assert np.sqrt(np.mean((tabulated - exact) ** 2)) <= 3 * layout.tabulation.mean_rms_mps + 1e-6


def test_velocity_is_vertical_and_shaped_like_the_points(fitted):
    _, layout, tables = fitted
    field = build_field(layout, "gp", tables)
    assert isinstance(field, WindField)
    points = np.random.default_rng(0).uniform([0, 0, 0], [8, 4.8, 3.5], size=(5, 24, 3))
    velocity = field.velocity(points, np.zeros(5))
    assert velocity.shape == (5, 24, 3)
    np.testing.assert_array_equal(velocity[..., :2], 0.0)
    np.testing.assert_allclose(velocity[..., 2], field.w(points[..., 0], points[..., 1], points[..., 2]))


def test_below_the_lowest_plane_the_field_holds_the_lowest_planes_shape(fitted):
    _, layout, tables = fitted
    field = build_field(layout, "harmonic", tables)
    x, y = np.full(3, 4.5), np.full(3, 2.4)
    np.testing.assert_allclose(field.w(x, y, np.array([0.0, 0.3, 0.53])), field.w(x, y, np.full(3, 0.53)))


def test_gp_sigma_adds_the_residual_uncertainty_to_sigma_i(fitted):
    _, layout, tables = fitted
    points = np.random.default_rng(2).uniform([2.6, 0.8, 0.5], [5.8, 4.0, 2.0], size=(200, 3)).T
    sigma_i = build_field(layout, "harmonic", tables).sigma(*points)
    total = build_field(layout, "gp", tables).sigma(*points)
    assert np.all(total >= sigma_i - 1e-6)
    np.testing.assert_allclose(sigma_i[sigma_i > 0], 0.05, rtol=1e-5)  # the survey's uniform sigma_i


def test_field_round_trips_through_the_artefact_files(fitted, tmp_path):
    fit, layout, tables = fitted
    (tmp_path / "surrogates.json").write_text(SurrogateSet(layouts={"single": layout}).model_dump_json())
    write_npz(tmp_path / "fields.npz", lattice_arrays("single", tables))
    loaded = load_field(tmp_path, "single", "gp")
    points = np.random.default_rng(3).uniform([2.6, 0.8, 0.3], [5.8, 4.0, 3.0], size=(100, 3)).T
    np.testing.assert_allclose(loaded.w(*points), build_field(layout, "gp", tables).w(*points), atol=1e-12)


def test_npz_bytes_depend_only_on_the_arrays(tmp_path):
    arrays = {"a": np.arange(5.0), "b": np.ones((2, 2), np.float32)}
    write_npz(tmp_path / "one.npz", arrays)
    write_npz(tmp_path / "two.npz", arrays)
    assert (tmp_path / "one.npz").read_bytes() == (tmp_path / "two.npz").read_bytes()
