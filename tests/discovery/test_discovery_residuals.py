"""Equation error: body forces and moments the plant does not explain, measured from the poses alone."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.signal import savgol_filter

from nausicaa.discovery.residuals import (
    Differentiation,
    acceleration_kernel,
    equation_errors,
    equation_rms,
    measure_motion,
    measure_motions,
    realised_surfaces,
    smoothed,
)
from nausicaa.dynamics.packing import pack_plant
from nausicaa.twin.glider import TruthGlider
from discovery_support import twin_throws

SETTINGS = Differentiation()


def pitching_moment_of(cm: float, speed: float, plant) -> float:
    """The pitching moment (N m) a C_m of `cm` makes at `speed`."""
    r = plant.reference
    return 0.5 * plant.aero.rho_kgpm3 * speed**2 * r.s_ref_m2 * r.c_ref_m * cm


def test_the_exact_plant_observed_perfectly_leaves_almost_no_equation_error(plant):
    records = twin_throws({}, seed=1, per_block=3, ideal_vicon=True)
    motions, skipped = measure_motions(records)
    rms = equation_rms(equation_errors(plant, motions))
    print("\nRMS per axis:", {k: f"{v:.2e}" for k, v in rms.items()})
    assert not skipped
    weight = plant.mass_kg * plant.gravity_mps2
    small_bias = pitching_moment_of(0.001, 5.0, plant)  # a C_m bias fifteen times below the smallest we plant
    assert max(rms["X"], rms["Y"], rms["Z"]) < 1e-3 * weight
    assert max(rms["L"], rms["M"], rms["N"]) < small_bias


def test_with_the_twins_vicon_the_equation_error_is_at_its_estimated_noise_level(plant):
    records = twin_throws({}, seed=1, per_block=3)
    errors = equation_errors(plant, measure_motions(records)[0])
    rms = np.array(list(equation_rms(errors).values()))
    noise = np.median([e.noise for e in errors], axis=0)
    print("\nRMS / estimated noise per axis:", np.round(rms / noise, 2))
    assert np.all(rms < 3.0 * noise)
    assert np.all(rms > 0.5 * noise)


def test_the_noise_estimate_follows_the_pose_noise():
    def estimate(position_noise: float, seed: int) -> float:
        from nausicaa.twin.instruments import Vicon
        from nausicaa.twin.launches import ThrowCampaign, fly_campaign
        from discovery_support import blocks

        campaign = ThrowCampaign.exact(blocks=blocks(2), vicon=Vicon(position_noise_m=position_noise))
        records = [r for r in fly_campaign(campaign, seed=seed) if hasattr(r, "states")]
        return float(np.median([measure_motion(r).noise[0] for r in records]))

    low, high = estimate(1e-4, 0), estimate(4e-4, 0)
    print(f"\nlinear acceleration noise: {low:.4f} and {high:.4f} m/s² for 0.1 and 0.4 mm of pose noise")
    assert 3.0 < high / low < 5.0


def test_the_realised_surfaces_are_the_simulators_for_a_plant_with_an_offset_and_a_delay(plant):
    planted = {"aileron_neutral_offset": 0.02, "extra_command_delay": 0.03}
    truth = TruthGlider(effects=planted).plant(plant)
    records = twin_throws(planted, seed=2, per_block=2, ideal_vicon=True)  # ideal: the record holds the true surfaces
    packed = pack_plant(truth)
    worst = max(np.abs(realised_surfaces(packed, r, r.t_s) - r.states[:, 12:15]).max() for r in records)
    print(f"\nlargest difference from the simulated surfaces: {worst:.2e} rad")
    assert worst < 1e-4


def test_the_filtered_velocity_and_rate_columns_of_a_record_are_not_used(plant):
    record = twin_throws({}, seed=1, per_block=1)[0]
    states = record.states.copy()
    states[:, 6:12] = 0.0
    blanked = dataclasses.replace(record, states=states)
    a, b = equation_errors(plant, [measure_motion(record), measure_motion(blanked)])
    np.testing.assert_array_equal(a.residual, b.residual)


def test_the_model_is_smoothed_by_the_kernel_the_second_derivative_filter_applies():
    h, window, order = 0.005, 31, 3
    t = np.arange(600) * h
    x = np.sin(7 * t) + 0.3 * np.tanh((t - 1.5) / 0.03)  # a smooth motion with a sharp event in it
    acceleration = -49 * np.sin(7 * t) - 0.6 * np.tanh((t - 1.5) / 0.03) / np.cosh((t - 1.5) / 0.03) ** 2 / 0.03**2
    kernel = acceleration_kernel(window, order, h)
    measured = savgol_filter(x, window, order, deriv=2, delta=h)
    inside = slice(window, -window)
    mismatch = np.abs(measured - smoothed(acceleration[:, None], kernel)[:, 0])[inside].max()
    naive = np.abs(measured - acceleration)[inside].max()
    print(f"\nlargest mismatch: {naive:.1f} against the true acceleration, {mismatch:.2f} against the smoothed one")
    assert kernel.sum() == pytest.approx(1.0, abs=1e-9)
    assert mismatch < 0.01 * naive


def test_a_throw_too_short_to_differentiate_is_left_out_with_its_reason():
    record = twin_throws({}, seed=1, per_block=1)[0]
    short = dataclasses.replace(record, t_s=record.t_s[:12], frame=record.frame[:12], states=record.states[:12])
    motions, skipped = measure_motions([record, short])
    assert len(motions) == 1
    assert "too short" in skipped[short.id]
