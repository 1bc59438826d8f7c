"""The parametric family of eqs. 4.7-4.13: Jacobian, penalties, and recovery of a known field."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import approx_fprime

from nausicaa.updraft.annular import FitSettings, PlaneProblem, RingModel, fit_plane, initial_guesses
from updraft_helpers import ring_plane

CENTRES = np.array([[4.2, 2.4], [5.4, 3.6]])


def grid(step=0.2):
    xs, ys = np.arange(2.6, 6.6, step), np.arange(0.8, 4.8, step)
    return np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)


@pytest.mark.parametrize("name", ["plume", "annular", "harmonic"])
@pytest.mark.parametrize("loss", ["linear", "soft_l1", "huber", "cauchy"])
def test_analytic_jacobian_matches_finite_differences(name, loss):
    xy = grid(0.4)
    model = RingModel.named(name, CENTRES, order=2)
    w = ring_plane(xy) + ring_plane(xy, centre=(5.4, 3.6), a0=2.0)
    settings = FitSettings(loss=loss, f_scale=(1.5, 1.0), lambda_ridge=0.3, lambda_cap=2.0, kappa=0.2, eta=1.5, order=2)
    problem = PlaneProblem(model, xy, w, np.full(len(xy), 0.2), settings)
    theta = initial_guesses(model, xy, w, 3, np.random.default_rng(3))[2]
    numeric = np.array([approx_fprime(theta, lambda t, i=i: problem.residuals(t)[i], 1e-7) for i in range(len(problem.residuals(theta)))])
    np.testing.assert_allclose(problem.jacobian(theta), numeric, atol=2e-4 * np.abs(numeric).max())


def test_robust_residuals_square_to_the_robust_cost():
    xy = grid(0.4)
    model = RingModel.named("annular", CENTRES[:1])
    w = ring_plane(xy)
    settings = FitSettings(loss="soft_l1", f_scale=(1.5,))
    problem = PlaneProblem(model, xy, w, np.full(len(xy), 0.2), settings)
    theta = model.pack(0.0, [3.0], [0.2], [0.4])
    u = (model.evaluate(theta, xy) - w) / (1.5 * 0.2)
    assert problem.cost(theta) == pytest.approx(np.sum(2.0 * (np.sqrt(1.0 + u**2) - 1.0)))


def test_harmonic_fit_recovers_a_known_asymmetric_ring():
    xy = grid(0.2)
    truth = dict(a0=4.0, r_ring=0.35, delta=0.25, a1=0.8, b1=-0.5, w0=0.05)
    w = ring_plane(xy, **truth)
    model = RingModel.named("harmonic", CENTRES[:1], order=1)
    fit = fit_plane(model, xy, w, np.full(len(xy), 0.1), FitSettings(loss="linear", order=1), n_starts=4)
    p = model.unpack(fit.theta)
    assert p["a0"][0] == pytest.approx(4.0, rel=1e-3)
    assert p["r_ring"][0] == pytest.approx(0.35, abs=1e-3)
    assert p["delta"][0] == pytest.approx(0.25, abs=1e-3)
    assert (p["a"][0, 0], p["b"][0, 0]) == pytest.approx((0.8, -0.5), abs=1e-3)


def test_ring_shaped_field_is_fitted_better_by_each_richer_model():
    xy = grid(0.2)
    w = ring_plane(xy)
    sigma = np.full(len(xy), 0.1)
    costs = []
    for name in ("plume", "annular", "harmonic"):
        model = RingModel.named(name, CENTRES[:1], order=1)
        theta = fit_plane(model, xy, w, sigma, FitSettings(loss="linear", order=1), n_starts=4).theta
        costs.append(np.sum((model.evaluate(theta, xy) - w) ** 2))
    assert costs[0] > costs[1] > costs[2]


def test_bounds_hold_the_ring_thickness_and_background_of_eq_4_11():
    model = RingModel.named("harmonic", CENTRES, order=2)
    lo, hi = model.bounds(w_min=0.0, w_max=5.0)
    p_lo, p_hi = model.unpack(lo), model.unpack(hi)
    assert (p_lo["delta"] == 0.12).all() and (p_hi["delta"] == 1.0).all()
    assert (p_lo["a0"] == 0.0).all()
    assert (float(p_lo["w0"]), float(p_hi["w0"])) == (-1.0, 6.0)


def test_ridge_penalty_grows_with_harmonic_order_as_n_to_the_eta():
    model = RingModel.named("harmonic", CENTRES[:1], order=2)
    xy = grid(0.4)
    settings = FitSettings(loss="linear", lambda_ridge=1.0, lambda_cap=0.0, eta=2.0, order=2)
    problem = PlaneProblem(model, xy, np.zeros(len(xy)), np.ones(len(xy)), settings)
    first = model.pack(0.0, [1.0], [0.3], [0.3], a=[[1.0, 0.0]])
    second = model.pack(0.0, [1.0], [0.3], [0.3], a=[[0.0, 1.0]])
    penalty = lambda theta: np.sum(problem._penalties(theta)[0] ** 2)  # noqa: E731
    assert penalty(second) == pytest.approx(4.0 * penalty(first))
