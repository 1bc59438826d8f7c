"""SAE and WRMSE as eqs. 4.5-4.6 define them."""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.updraft import metrics


def test_sae_is_the_sum_of_absolute_errors():
    assert metrics.sae(np.array([1.0, -2.0, 0.5])) == pytest.approx(3.5)


def test_wrmse_weights_squared_errors_by_inverse_variance_and_normalises_by_their_sum():
    error, sigma = np.array([0.2, -0.4]), np.array([0.1, 0.2])
    expected = np.sqrt(((0.2 / 0.1) ** 2 + (0.4 / 0.2) ** 2) / (1 / 0.1**2 + 1 / 0.2**2))
    assert metrics.wrmse(error, sigma) == pytest.approx(expected)


def test_wrmse_of_uniform_sigma_is_the_plain_rmse():
    error = np.array([0.3, -0.1, 0.2, 0.0])
    assert metrics.wrmse(error, np.full(4, 0.7)) == pytest.approx(np.sqrt(np.mean(error**2)))


def test_totals_pool_every_point_rather_than_averaging_planes():
    error = np.array([1.0, 1.0, 0.0])
    sigma = np.array([1.0, 1.0, 0.1])
    plane = np.array(["a", "a", "b"])
    table = metrics.per_plane(error, sigma, plane)
    assert table["total"]["sae"] == pytest.approx(table["a"]["sae"] + table["b"]["sae"])
    assert table["total"]["wrmse"] == pytest.approx(metrics.wrmse(error, sigma))
    assert table["total"]["wrmse"] != pytest.approx((table["a"]["wrmse"] + table["b"]["wrmse"]) / 2)
