"""The residual GP of eqs. 4.14-4.21 against scikit-learn's reference implementation."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import approx_fprime
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, Matern, RationalQuadratic, WhiteKernel

from nausicaa.updraft.gp import KERNELS, Kernel, fit_gp, gp_with_params, log_marginal_likelihood, noise_variances, polar_features


@pytest.fixture(scope="module")
def sample():
    rng = np.random.default_rng(0)
    x = rng.normal(size=(120, 4))
    y = np.sin(1.5 * x[:, 0]) * np.cos(x[:, 3]) + 0.05 * rng.normal(size=120)
    noise = 0.01 + 0.02 * rng.random(120)
    return x, y, noise


def sklearn_kernel(name, p):
    base = {
        "rbf": lambda: RBF(p["length_scales"]),
        "matern32": lambda: Matern(p["length_scales"], nu=1.5),
        "matern52": lambda: Matern(p["length_scales"], nu=2.5),
        "rq": lambda: RationalQuadratic(length_scale=float(p["length_scales"][0]), alpha=float(p["shape"])),
    }[name]()
    return ConstantKernel(p["signal_variance"]) * base + WhiteKernel(p["white_noise"])


@pytest.mark.parametrize("name", KERNELS)
def test_log_marginal_likelihood_equals_scikit_learns(sample, name):
    x, y, noise = sample
    kernel = Kernel(name)
    log_params = np.log(np.concatenate([[1.7], [0.8, 1.3, 2.0, 0.6] if name != "rq" else [0.9] * 4, [1.4] if name == "rq" else [], [0.02]]))
    reference = GaussianProcessRegressor(sklearn_kernel(name, kernel.unpack(log_params)), alpha=noise, optimizer=None).fit(x, y)
    value, _ = log_marginal_likelihood(kernel, log_params, x, y, noise)
    assert value == pytest.approx(reference.log_marginal_likelihood_value_, rel=1e-10)


@pytest.mark.parametrize("name", KERNELS)
def test_gradient_matches_finite_differences(sample, name):
    x, y, noise = sample
    kernel = Kernel(name)
    log_params = np.random.default_rng(1).normal(scale=0.3, size=kernel.n_params)
    _, gradient = log_marginal_likelihood(kernel, log_params, x, y, noise)
    numeric = approx_fprime(log_params, lambda t: log_marginal_likelihood(kernel, t, x, y, noise)[0], 1e-6)
    np.testing.assert_allclose(gradient, numeric, rtol=1e-4, atol=1e-4)


def test_prediction_equals_scikit_learns_with_standardised_target(sample):
    x, y, noise = sample
    y = 3.0 + 0.5 * y
    sigma = np.sqrt(noise)
    fitted = fit_gp(x, y, sigma, "matern52", alpha_scale=1.2, n_starts=2, seed=0)
    p = fitted.kernel.unpack(fitted.log_params)
    reference = GaussianProcessRegressor(sklearn_kernel("matern52", p), alpha=noise_variances(sigma, 1.2), optimizer=None, normalize_y=True)
    reference.fit(fitted.standardiser(x), y)
    query = x[:15] + 0.1
    mean, std = fitted.predict(query, return_std=True)
    ref_mean, ref_std = reference.predict(fitted.standardiser(query), return_std=True)
    np.testing.assert_allclose(mean, ref_mean, rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(std, ref_std, rtol=1e-5, atol=1e-8)


def test_multistart_fit_reaches_at_least_the_likelihood_of_its_first_start(sample):
    x, y, noise = sample
    first = fit_gp(x, y, np.sqrt(noise), "rbf", 1.0, n_starts=1, seed=0)
    several = fit_gp(x, y, np.sqrt(noise), "rbf", 1.0, n_starts=4, seed=0)
    assert several.log_likelihood >= first.log_likelihood - 1e-6


def test_noise_is_alpha_scale_sigma_squared_with_a_floor():
    np.testing.assert_allclose(noise_variances(np.array([0.1, 0.0]), 1.2), [0.012, 1e-8])


def test_polar_features_are_about_the_nearest_fan():
    centres = np.array([[3.0, 3.6], [5.4, 3.6]])
    features = polar_features(np.array([[3.0, 4.0], [5.0, 3.6], [3.0, 3.6]]), np.array([0.2, 0.35, 0.5]), centres)
    np.testing.assert_allclose(features, [[0.4, 0.0, 1.0, 0.2], [0.4, -1.0, 0.0, 0.35], [0.0, 1.0, 0.0, 0.5]], atol=1e-12)


def test_conditioning_on_given_hyperparameters_reproduces_the_fitted_gp(sample):
    x, y, noise = sample
    fitted = fit_gp(x, y, np.sqrt(noise), "matern32", 1.0, n_starts=1)
    again = gp_with_params(x, y, np.sqrt(noise), "matern32", 1.0, fitted.log_params)
    np.testing.assert_allclose(again.predict(x[:10]), fitted.predict(x[:10]))
