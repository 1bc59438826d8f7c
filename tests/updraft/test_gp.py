"""The residual GP of eqs. 4.14-4.21 against scikit-learn's reference implementation."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import approx_fprime
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, Matern, RationalQuadratic, WhiteKernel

from nausicaa.updraft.fit import CVScore, select_gp
from nausicaa.updraft.gp import (
    KERNELS, Kernel, fan_blend, fit_gp, gp_with_params, input_sets, log_marginal_likelihood, noise_variances, polar_features,
    residual_inputs,
)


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


def test_fan_resolved_inputs_tell_two_fans_apart_where_polar_inputs_alias_them():
    centres = np.array([[3.0, 3.6], [5.4, 3.6]])
    xy = np.array([[3.0, 4.0], [5.4, 4.0]])  # the same (r, theta) about each fan
    polar = residual_inputs(xy, np.full(2, 0.35), centres, "polar")
    resolved = residual_inputs(xy, np.full(2, 0.35), centres, "polar_fan")
    np.testing.assert_allclose(polar.x[0], polar.x[1])
    np.testing.assert_allclose(resolved.x[:, 4:], centres)
    assert input_sets(("polar", "polar_fan"), n_fans=1) == ("polar",)


def test_fan_blend_is_a_partition_of_unity_that_is_hard_away_from_the_boundaries():
    centres = np.array([[3.0, 3.6], [5.4, 3.6]])
    weights = fan_blend(np.array([[4.2, 3.0], [4.25, 3.0], [3.5, 3.0]]), centres)
    np.testing.assert_allclose(weights.sum(axis=1), 1.0)
    np.testing.assert_allclose(weights[0], [0.5, 0.5])
    assert 0.0 < weights[1, 1] - 0.5 < 0.5 and weights[2, 0] == 1.0


@pytest.fixture(scope="module")
def blended():
    """Forty points about two fans, some near the boundary between them, and a residual that differs by fan."""
    rng = np.random.default_rng(3)
    centres = np.array([[3.0, 3.6], [5.4, 3.6]])
    xy = np.column_stack([rng.uniform(2.5, 5.9, 40), rng.uniform(3.0, 4.2, 40)])
    xy[:8, 0] = 4.2 + rng.uniform(-0.15, 0.15, 8)
    z = rng.choice([0.35, 0.75, 1.1], 40)
    inputs = residual_inputs(xy, z, centres, "polar_fan")
    y = np.where(xy[:, 0] < 4.2, 0.3, -0.2) * np.cos(xy[:, 1]) + 0.02 * rng.normal(size=40)
    return centres, xy, z, inputs, y, np.full(40, 0.05)


def test_blended_inputs_give_the_likelihood_gradient_of_finite_differences(blended):
    *_, inputs, y, sigma = blended
    assert not inputs.is_direct
    kernel = Kernel("matern52", dim=6)
    log_params = np.random.default_rng(2).normal(scale=0.3, size=kernel.n_params)
    noise = noise_variances(sigma, 1.0)
    _, gradient = log_marginal_likelihood(kernel, log_params, inputs, y, noise)
    numeric = approx_fprime(log_params, lambda t: log_marginal_likelihood(kernel, t, inputs, y, noise)[0], 1e-6)
    np.testing.assert_allclose(gradient, numeric, rtol=1e-4, atol=1e-4)


def test_blended_residual_is_continuous_across_the_boundary_between_fans(blended):
    centres, xy, z, inputs, y, sigma = blended
    fitted = fit_gp(inputs, y, sigma, "matern32", 1.0, n_starts=1, max_iter=50)
    ys = np.linspace(3.0, 4.2, 7)
    left, right = (np.column_stack([np.full(7, 4.2 + side), ys]) for side in (-1e-7, 1e-7))
    at = lambda points: fitted.predict(residual_inputs(points, np.full(7, 0.75), centres, "polar_fan"), return_std=True)
    (mean_l, std_l), (mean_r, std_r) = at(left), at(right)
    np.testing.assert_allclose(mean_l, mean_r, atol=1e-5)
    np.testing.assert_allclose(std_l, std_r, atol=1e-5)
    assert np.all(std_l > 0.0)


def test_blended_prediction_equals_the_gp_posterior_written_out(blended):
    """Mean and variance from the covariance S K0 S^T written out densely."""
    centres, xy, z, inputs, y, sigma = blended
    fitted = fit_gp(inputs, y, sigma, "rbf", 1.0, n_starts=1, max_iter=30)
    query = residual_inputs(xy[:10] + 0.03, z[:10], centres, "polar_fan")

    def dense(a, b):
        k0 = fitted.kernel.cross(fitted.standardiser(a.x), fitted.standardiser(b.x), fitted.log_params)
        return a.spread() @ k0 @ b.spread().T.toarray()

    white = float(fitted.kernel.unpack(fitted.log_params)["white_noise"])
    target = (y - fitted.y_mean) / fitted.y_scale
    K = dense(inputs, inputs) + np.diag(fitted.noise + white)
    k_star = dense(query, inputs)
    mean = fitted.y_mean + fitted.y_scale * k_star @ np.linalg.solve(K, target)
    variance = np.diag(dense(query, query)) + white - np.einsum("ij,ji->i", k_star, np.linalg.solve(K, k_star.T))
    got_mean, got_std = fitted.predict(query, return_std=True)
    np.testing.assert_allclose(got_mean, mean, rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(got_std, fitted.y_scale * np.sqrt(variance), rtol=1e-6)


def cv(wrmse: float, train_wrmse: float, blocks) -> CVScore:
    return CVScore(sae=0.0, wrmse=wrmse, train_wrmse=train_wrmse, block_sse=np.asarray(blocks, dtype=float))


def test_gp_selection_breaks_a_held_out_tie_by_the_training_fit_and_never_takes_a_worse_candidate():
    best = cv(0.100, 0.090, [0.010, 0.020, 0.012, 0.015])
    noisy_tie = cv(0.101, 0.010, [0.013, 0.018, 0.014, 0.015])  # worse on two blocks, better on one
    clearly_worse = cv(0.120, 0.001, [0.014, 0.026, 0.016, 0.020])  # worse on every block
    choice, tied = select_gp({"best": best, "tie": noisy_tie, "worse": clearly_worse})
    assert tied == {"best", "tie"} and choice == "tie"


def test_conditioning_on_given_hyperparameters_reproduces_the_fitted_gp(sample):
    x, y, noise = sample
    fitted = fit_gp(x, y, np.sqrt(noise), "matern32", 1.0, n_starts=1)
    again = gp_with_params(x, y, np.sqrt(noise), "matern32", 1.0, fitted.log_params)
    np.testing.assert_allclose(again.predict(x[:10]), fitted.predict(x[:10]))
