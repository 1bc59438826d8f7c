"""Physics of the model: conservation without air, glides, symmetry, and the response to an updraft."""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.dynamics import (
    CommandSchedule,
    ConstantCommand,
    Faces,
    GaussianUpdraft,
    UniformWind,
    linearise,
    rollout,
    specific_energy,
    state_vector,
    trim_glide,
)
from nausicaa.dynamics.state import D_Z, LATERAL, body_to_arena

ATTACHED_GLIDE_COMMAND = (0.0, -0.2, 0.0)  # the lattice elevator command whose trim is an attached glide


def _vacuum_flight(plant, dt: float):
    x0 = state_vector(x=1.0, y=2.0, z=3.0, phi=0.3, theta=0.2, psi=-0.4, u=6.0, v=0.5, w=-0.8, p=2.0, q=-1.0, r=1.5)
    return rollout(plant.in_vacuum(), x0, duration=3.0, dt=dt, command_period=0.02, faces=Faces.unbounded(),
                   record_every=1).states[0]


def test_energy_is_conserved_with_the_aerodynamics_off_up_to_the_rk4_error(plant):
    drift = {}
    for dt in (0.005, 0.0025):
        states = _vacuum_flight(plant, dt)
        energy = specific_energy(states, plant.gravity_mps2)
        drift[dt] = np.abs(energy - energy[0]).max()
    states = _vacuum_flight(plant, 0.005)
    # Torque-free rotation also keeps the rotational kinetic energy and |I ω|.
    inertia = plant.inertia.matrix()
    omega = states[:, 9:12]
    rotational = 0.5 * np.einsum("ti,ij,tj->t", omega, inertia, omega)
    momentum = np.linalg.norm(omega @ inertia.T, axis=1)
    print(f"\nspecific-energy drift over 3 s: {drift[0.005]:.2e} m at 200 Hz, {drift[0.0025]:.2e} m at 400 Hz")
    assert drift[0.005] < 1e-7
    assert drift[0.005] / drift[0.0025] > 12.0  # fourth order: what drifts is the integrator, not the model
    assert np.abs(rotational / rotational[0] - 1).max() < 1e-7
    assert np.abs(momentum / momentum[0] - 1).max() < 1e-7


def test_neutral_command_glide_is_a_bounded_post_stall_oscillation_as_in_the_thesis_throws(plant, launch_state):
    # Under neutral commands the calibrated glider pitches up to a stall (as its neutral throws do,
    # see test_thesis_throws.py). Its only nearby equilibrium is a deep-stall glide that is weakly
    # unstable, and the flight settles on an oscillation around it rather than on a steady glide.
    equilibrium = trim_glide(plant, (0.0, 0.0, 0.0), speed_guess_mps=3.8, alpha_guess_deg=30.0)
    keep = [3, 4, 6, 7, 8, 9, 10, 11, 12, 13, 14]  # everything but position and heading
    eigenvalues = np.linalg.eigvals(linearise(plant, equilibrium.state, equilibrium.nu).A[np.ix_(keep, keep)])
    result = rollout(plant, launch_state, duration=60.0, faces=Faces.unbounded(), record_every=20)
    late = result.t >= 40.0
    states = result.states[0, late]
    speed = np.linalg.norm(states[:, 6:9], axis=1)
    alpha = np.degrees(np.arctan2(states[:, 8], states[:, 6]))
    sink = -(states[-1, 2] - states[0, 2]) / (result.t[late][-1] - result.t[late][0])
    distance = np.hypot(*(states[-1, :2] - states[0, :2]))
    print(f"\nneutral equilibrium: {equilibrium.airspeed_mps:.2f} m/s, alpha {equilibrium.alpha_deg:.1f} deg, "
          f"sink {equilibrium.sink_rate_mps:.2f} m/s, L/D {equilibrium.lift_to_drag:.2f}; "
          f"least stable mode {eigenvalues[np.argmax(eigenvalues.real)]:.3f} /s")
    print(f"simulated 40-60 s: speed {speed.min():.2f}-{speed.max():.2f} m/s, alpha {alpha.min():.1f}-{alpha.max():.1f} deg, "
          f"mean sink {sink:.2f} m/s, mean glide ratio {distance / (sink * 20.0):.2f}")
    assert result.outcome[0] == "in_flight"
    assert equilibrium.residual < 1e-8 and equilibrium.alpha_deg > 20.0
    assert eigenvalues.real.max() > 0.0  # no steady neutral glide to settle on
    assert alpha.min() > 15.0 and alpha.max() < 50.0 and speed.max() < 6.0
    assert sink == pytest.approx(equilibrium.sink_rate_mps, rel=0.15)


def test_attached_glide_on_the_command_lattice_settles_after_a_disturbance(plant):
    glide = trim_glide(plant, ATTACHED_GLIDE_COMMAND, speed_guess_mps=3.7, alpha_guess_deg=13.0)
    disturbed = glide.state.copy()
    disturbed[2] = 3.0
    disturbed[6] += 0.2
    disturbed[4] += np.radians(1.0)
    result = rollout(plant, disturbed, ConstantCommand(glide.nu), duration=60.0, faces=Faces.unbounded())
    final = result.final_state[0]
    print(f"\nsteady glide at nu_e = {glide.nu[1]:+.1f}: {glide.airspeed_mps:.2f} m/s, alpha {glide.alpha_deg:.1f} deg, "
          f"sink {glide.sink_rate_mps:.2f} m/s, L/D {glide.lift_to_drag:.2f} "
          f"(sizing: 0.67 m/s sink at 6.5 m/s, L/D 9.7, for 117.5 g)")
    assert glide.residual < 1e-8
    assert np.linalg.norm(final[6:9]) == pytest.approx(glide.airspeed_mps, rel=0.01)
    assert abs(final[10]) < 1e-3
    assert 2.0 < glide.lift_to_drag < 12.0 and 0.3 < glide.sink_rate_mps < 2.5


def test_symmetric_inputs_give_no_lateral_motion(plant, launch_state):
    pulses = CommandSchedule([0.0, 0.3, 0.6, 0.9], [[0, 0, 0], [0, -0.6, 0], [0, 0.4, 0], [0, 0, 0]])
    result = rollout(plant, launch_state, pulses, duration=3.0, faces=Faces.unbounded(), record_every=1)
    states = result.states[0]
    lateral = states[:, list(LATERAL)] - launch_state[list(LATERAL)]
    print(f"\nlargest lateral excursion: {np.abs(lateral).max():.1e}; pitch range "
          f"{np.degrees(states[:, 4]).min():.0f} to {np.degrees(states[:, 4]).max():.0f} deg")
    assert np.abs(lateral).max() < 1e-9
    assert np.ptp(states[:, 4]) > 0.3  # while the longitudinal motion is large


def _fly_past_updraft(plant, side: float):
    glide = trim_glide(plant, ATTACHED_GLIDE_COMMAND, speed_guess_mps=3.7, alpha_guess_deg=13.0)
    x0 = glide.state.copy()
    x0[:3] = (2.0, 2.0, 1.5)
    updraft = GaussianUpdraft(centre_xy=(2.7, 2.0 + side * 0.25), peak_mps=2.0, radius_m=0.12)
    return rollout(plant, x0, ConstantCommand(glide.nu), updraft, duration=0.45, faces=Faces.unbounded(),
                   record_every=1)


def test_an_updraft_under_one_wing_rolls_the_glider_away_from_it(plant):
    starboard = _fly_past_updraft(plant, +1.0).states[0]
    port = _fly_past_updraft(plant, -1.0).states[0]
    print(f"\nroll after passing an updraft under the starboard wing: {np.degrees(starboard[-1, 3]):+.1f} deg, "
          f"under the port wing: {np.degrees(port[-1, 3]):+.1f} deg")
    assert starboard[:, 9].min() < -0.3 and starboard[-1, 3] < np.radians(-1.0)  # left wing down, away from the lift
    assert port[-1, 3] == pytest.approx(-starboard[-1, 3], rel=1e-6)


def test_wind_sampled_only_at_the_cg_cannot_roll_the_glider(plant):
    # The same plant with the CG-only wind variant: data, not a code path.
    at_cg = plant.model_copy(update={"wind_sampling": "cg"})
    states = _fly_past_updraft(at_cg, +1.0).states[0]
    assert np.abs(states[:, 3]).max() < 1e-9


def test_a_uniform_wind_only_carries_the_glider_along(plant, launch_state):
    # Galilean invariance: in a steady uniform wind W the glider flies as in still air relative to
    # the air mass, so attitude and rates are unchanged and the position drifts by W t.
    wind = np.array([-1.5, 0.4, 0.3])
    carried = launch_state.copy()
    carried[6:9] += body_to_arena(launch_state[3:6]).T @ (D_Z * wind)
    still = rollout(plant, launch_state, duration=1.5, faces=Faces.unbounded(), record_every=1).states[0]
    windy = rollout(plant, carried, wind=UniformWind(wind), duration=1.5, faces=Faces.unbounded(),
                    record_every=1).states[0]
    t = np.arange(still.shape[0]) * 0.005
    # Equal in exact arithmetic; rounding differs (the wind is subtracted at every strip) and the
    # stall that follows the launch amplifies it to ~1e-9 in 1.5 s.
    assert windy[:, 3:6] == pytest.approx(still[:, 3:6], abs=1e-7)
    assert windy[:, 9:15] == pytest.approx(still[:, 9:15], abs=1e-7)
    assert windy[:, :3] - still[:, :3] == pytest.approx(t[:, None] * wind[None, :], abs=1e-7)
