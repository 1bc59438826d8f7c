"""The fluctuation field sigma_i of eq. 4.3 from point time series."""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.updraft.fluctuation import FluctuationSettings, assign_sigma, blend, build_profiles, radial_profiles
from nausicaa.updraft.measurements import Measurements, TimeSeries
from updraft_helpers import synthetic_survey


def records(points, sigmas, plane="z020", z=0.2, n=200, seed=0):
    rng = np.random.default_rng(seed)
    rows = {name: [] for name in TimeSeries.columns}
    for (x, y), s in zip(points, sigmas):
        rows["layout"] += ["single"] * n
        rows["plane"] += [plane] * n
        rows["z_fan_m"] += [z] * n
        rows["x_m"] += [x] * n
        rows["y_m"] += [y] * n
        rows["sample"] += list(range(n))
        rows["t_s"] += list(np.arange(n, dtype=float))
        rows["w_mps"] += list(2.0 + s * rng.standard_normal(n))
    return TimeSeries(**{k: np.asarray(v) for k, v in rows.items()})


def test_profile_is_the_mean_level_of_each_annulus_about_the_nearest_fan():
    xy = np.array([[4.2, 2.4], [4.5, 2.4], [4.2, 2.7], [4.8, 2.4]])
    profile = radial_profiles(xy, np.array([0.4, 0.2, 0.3, 0.1]), np.array([[4.2, 2.4]]), 0.3, 4)
    np.testing.assert_allclose(profile[0], [0.4, 0.25, 0.1, 0.1])


def test_inverse_distance_blend_of_two_fans_is_even_midway_and_own_at_a_centre():
    centres = np.array([[3.0, 2.4], [5.4, 2.4]])
    profiles = np.array([[0.2] * 6, [0.6] * 6])
    settings = FluctuationSettings()
    midway, at_left = blend(np.array([[4.2, 2.4], [3.0, 2.4]]), profiles, centres, 0.3, settings)
    assert midway == pytest.approx(0.4)
    assert at_left == pytest.approx(0.2, abs=0.01)


def test_sigma_from_time_series_recovers_the_records_fluctuation_levels():
    base = synthetic_survey(planes=(0.2, 0.5))
    grid = base.grid
    empty = grid.where(np.ones(len(grid), bool))
    object.__setattr__(empty, "sigma_mps", np.full(len(grid), np.nan))
    series = records([(4.2, 2.4), (4.6, 2.4), (5.4, 2.4)], [0.4, 0.3, 0.1], n=400)
    data = Measurements(empty, series, base.layouts)
    settings = FluctuationSettings()
    profiles = build_profiles(data, "single", settings)
    assert profiles.source == "point time series"
    assert profiles.borrowed_planes == {"z050": "z020"}  # the upper plane has no records: it takes the nearest one's
    sigma = assign_sigma(data, "single", profiles, settings)
    at = lambda x, y: sigma[(grid.plane == "z020") & np.isclose(grid.x_m, x) & np.isclose(grid.y_m, y)][0]  # noqa: E731
    assert at(4.2, 2.4) == pytest.approx(0.4, rel=0.1)
    assert at(5.4, 2.4) == pytest.approx(0.1, rel=0.1)
    assert np.all(np.isfinite(sigma)) and np.all(sigma > 0)


def test_given_sigma_is_used_as_it_is(thesis_measurements):
    settings = FluctuationSettings()
    profiles = build_profiles(thesis_measurements, "single", settings)
    assert profiles.source == "grid sigma_mps"
    sigma = assign_sigma(thesis_measurements, "single", profiles, settings)
    np.testing.assert_array_equal(sigma, thesis_measurements.grid.sigma_mps[thesis_measurements.grid.layout == "single"])
