"""Linearisation for LQR design: exact Jacobians, the command slope, discretisation, and trim."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

from nausicaa.dynamics import ConstantCommand, Faces, linearise, rollout, state_vector, trim_glide
from nausicaa.dynamics.linearise import command_targets, derivative, symbolic_dynamics
from nausicaa.dynamics.packing import pack_plant


def central_differences(plant, x, dcmd, h=1e-6):
    a = np.zeros((15, 15))
    b = np.zeros((15, 3))
    for j in range(15):
        e = np.zeros(15)
        e[j] = h
        a[:, j] = (derivative(plant, x + e, dcmd) - derivative(plant, x - e, dcmd)) / (2 * h)
    for j in range(3):
        e = np.zeros(3)
        e[j] = h
        b[:, j] = (derivative(plant, x, dcmd + e) - derivative(plant, x, dcmd - e)) / (2 * h)
    return a, b


@pytest.mark.parametrize("alpha_deg", [4.0, 16.0, 30.0])  # attached, in the stall blend, post-stall
def test_casadi_jacobians_match_central_differences_of_the_compiled_kernel(plant, alpha_deg):
    alpha = math.radians(alpha_deg)
    x = state_vector(x=2.0, y=2.0, z=1.5, phi=0.15, theta=0.1, psi=0.2, u=5.0 * math.cos(alpha), v=0.3,
                     w=5.0 * math.sin(alpha), p=0.4, q=-0.3, r=0.2, delta_a=0.05, delta_e=-0.08, delta_r=0.03)
    nu = np.array([0.4, -0.2, 0.2])  # away from the kink of the surface map at zero
    lin = linearise(plant, x, nu)
    a_fd, b_fd = central_differences(plant, x, command_targets(pack_plant(plant), nu))
    slopes = np.radians([19.3, 21.5, 33.0]) * np.array([1, 1, 1])
    slopes[1] = math.radians(32.0)  # nu_e < 0 uses the -1 limit
    assert lin.A == pytest.approx(a_fd, rel=1e-5, abs=1e-5)
    assert lin.B == pytest.approx(b_fd * slopes[None, :], rel=1e-5, abs=1e-6)
    assert lin.f_ref == pytest.approx(derivative(plant, x, command_targets(pack_plant(plant), nu)), abs=1e-12)


def test_the_symbolic_model_is_the_compiled_model(plant):
    packed = pack_plant(plant)
    f = symbolic_dynamics(packed, np.zeros((25, 3)))
    rng = np.random.default_rng(5)
    for _ in range(20):
        x = rng.normal(0, 0.3, 15)
        x[6] += 5.0
        d = rng.normal(0, 0.1, 3)
        assert np.array(f(x, d)).ravel() == pytest.approx(derivative(plant, x, d), rel=1e-12, abs=1e-12)


def test_zero_order_hold_discretisation(plant):
    glide = trim_glide(plant, (0.0, -0.2, 0.0), speed_guess_mps=3.7, alpha_guess_deg=13.0)
    lin = linearise(plant, glide.state, glide.nu, dt=0.02)
    assert lin.Ad == pytest.approx(scipy.linalg.expm(lin.A * 0.02), rel=1e-9, abs=1e-12)
    # Bd = integral of expm(A s) ds B over one command period (trapezoidal on a fine grid).
    s = np.linspace(0.0, 0.02, 401)
    integrand = np.array([scipy.linalg.expm(lin.A * si) @ lin.B for si in s])
    assert lin.Bd == pytest.approx(np.trapezoid(integrand, s, axis=0), rel=1e-5, abs=1e-9)


def test_the_linear_model_predicts_a_small_perturbation_of_the_trimmed_glide(plant):
    glide = trim_glide(plant, (0.0, -0.2, 0.0), speed_guess_mps=3.7, alpha_guess_deg=13.0)
    lin = linearise(plant, glide.state, glide.nu)
    assert np.abs(lin.f_ref[[6, 8, 10]]).max() < 1e-8  # an equilibrium of the longitudinal states
    perturbation = state_vector(u=0.05, w=-0.02, q=0.05, theta=0.01, p=0.05, v=0.02)
    x0 = glide.state + perturbation
    x0[:3] = (0.0, 0.0, 50.0)
    trim0 = glide.state.copy()
    trim0[:3] = x0[:3]
    horizon = 0.2
    flown = rollout(plant, np.array([x0, trim0]), ConstantCommand(glide.nu), duration=horizon, faces=Faces.unbounded())
    nonlinear = flown.final_state[0] - flown.final_state[1]
    linear = scipy.linalg.expm(lin.A * horizon) @ perturbation
    keep = [3, 4, 6, 7, 8, 9, 10, 11]
    assert nonlinear[keep] == pytest.approx(linear[keep], abs=0.05 * np.abs(perturbation).max())


def test_b_uses_the_one_sided_slope_of_the_surface_map(plant):
    glide = trim_glide(plant, (0.0, -0.2, 0.0), speed_guess_mps=3.7, alpha_guess_deg=13.0)
    up = linearise(plant, glide.state, (0.2, -0.2, 0.0)).B[12, 0]
    down = linearise(plant, glide.state, (-0.2, -0.2, 0.0)).B[12, 0]
    at_zero = linearise(plant, glide.state, (0.0, -0.2, 0.0)).B[12, 0]
    tau = plant.timing.actuator_tau_s[0]
    assert up == pytest.approx(math.radians(19.3) / tau)
    assert down == pytest.approx(math.radians(21.5) / tau)
    assert at_zero == pytest.approx(0.5 * (up + down))


def test_effect_loads_enter_the_jacobian_by_finite_differences(plant):
    x = state_vector(z=1.5, u=5.0, w=0.5, theta=0.1)
    base = linearise(plant, x, (0.0, -0.2, 0.0))
    biased = linearise(plant.with_effects({"name": "test_pitch_moment_bias", "newton_metres": 0.003}), x, (0.0, -0.2, 0.0))
    assert biased.A == pytest.approx(base.A, abs=1e-6)
    assert biased.f_ref[10] - base.f_ref[10] == pytest.approx(0.003 / plant.inertia.Iyy)
