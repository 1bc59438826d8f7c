"""The batched rollout: events, per-rollout termination, batching, recording, summaries, errors."""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.arena import EXIT_X, SAFE_VOLUME
from nausicaa.core.errors import InputError, ParamsError
from nausicaa.dynamics import (
    ConstantCommand,
    Faces,
    GaussianUpdraft,
    StillAir,
    rollout,
    specific_energy,
    state_vector,
)


def launch(**overrides) -> np.ndarray:
    values = dict(x=1.3, y=2.0, z=1.5, u=6.0, w=0.3)
    values.update(overrides)
    return state_vector(**values)


def test_each_face_of_the_flight_volume_ends_a_rollout_with_its_outcome(plant):
    x0 = np.array([
        launch(z=0.6, theta=-0.6),  # dives into the floor
        launch(z=3.3, theta=0.7, u=7.5),  # climbs into the ceiling
        launch(y=0.3, psi=-0.8),  # turns into the y = 0 wall
        launch(x=6.3),  # crosses the exit face
        launch(x=1.3, psi=np.pi),  # flies back out through the upstream face
    ])
    result = rollout(plant, x0, duration=2.0)
    assert list(result.outcome) == ["floor", "ceiling", "wall", "exit", "wall"]
    final = result.final_state
    # The rollout stops on the face (crossing interpolated within the step).
    assert final[0, 2] == pytest.approx(SAFE_VOLUME.lo[2], abs=1e-9)
    assert final[1, 2] == pytest.approx(SAFE_VOLUME.hi[2], abs=1e-9)
    assert final[2, 1] == pytest.approx(SAFE_VOLUME.lo[1], abs=1e-9)
    assert final[3, 0] == pytest.approx(EXIT_X, abs=1e-9)
    assert final[4, 0] == pytest.approx(SAFE_VOLUME.lo[0], abs=1e-9)
    assert result.t_end[3] == pytest.approx(0.3 / 6.0, abs=0.01)
    assert np.all(result.t_end < 2.0)


def test_a_rollout_that_starts_outside_the_volume_ends_at_once(plant):
    result = rollout(plant, np.array([launch(z=0.2), launch()]), duration=0.2)
    assert result.outcome[0] == "floor" and result.t_end[0] == 0.0
    assert result.outcome[1] == "in_flight" and result.t_end[1] == pytest.approx(0.2)


def test_a_non_finite_state_is_a_numerical_failure_and_the_rest_of_the_batch_flies_on(plant):
    broken = plant.with_effects({"name": "test_blow_up_after", "t": 0.1})
    result = rollout([broken, plant, plant], np.array([launch(), launch(), launch(x=np.nan)]), duration=0.3,
                     faces=Faces.unbounded())
    assert list(result.outcome) == ["numerical_failure", "in_flight", "numerical_failure"]
    assert result.t_end[0] == pytest.approx(0.1, abs=0.006)
    assert np.isfinite(result.final_state[0]).all()  # the last good state, not the blown-up one
    assert result.t_end[1] == pytest.approx(0.3) and result.t_end[2] == 0.0


def test_a_rollout_in_a_batch_flies_exactly_as_it_does_alone(plant):
    x0 = np.array([launch(), launch(phi=0.2, p=0.5), launch(z=2.0, theta=0.1)])
    heavy = plant.scaled(mass_scale=1.05, cg_offset_m=(0.005, 0.0, 0.0))
    updraft = GaussianUpdraft(centre_xy=(2.5, 2.1), peak_mps=1.5, radius_m=0.3)
    plants, winds = [plant, heavy, plant], [StillAir(), updraft, updraft]
    together = rollout(plants, x0, wind=winds, duration=1.0, record_every=1)
    for n in range(3):
        alone = rollout(plants[n], x0[n], wind=winds[n], duration=1.0, record_every=1)
        assert np.array_equal(together.states[n], alone.states[0]), f"rollout {n}"
        assert together.outcome[n] == alone.outcome[0]


def test_one_wind_object_can_describe_a_different_field_for_every_rollout(plant):
    x0 = np.array([launch(), launch()])
    centres = np.array([[2.5, 2.2], [2.5, 1.8]])
    batched = GaussianUpdraft(centre_xy=centres, peak_mps=np.array([1.5, 2.0]), radius_m=0.3)
    separate = [GaussianUpdraft(centre_xy=centres[0], peak_mps=1.5, radius_m=0.3),
                GaussianUpdraft(centre_xy=centres[1], peak_mps=2.0, radius_m=0.3)]
    a = rollout(plant, x0, wind=batched, duration=0.8, record_every=1)
    b = rollout(plant, x0, wind=separate, duration=0.8, record_every=1)
    assert np.array_equal(a.states, b.states)


def test_recording_is_decimated_and_blank_after_termination(plant):
    x0 = np.array([launch(x=6.3), launch()])
    result = rollout(plant, x0, ConstantCommand((0.33, -0.07, 0.91)), duration=0.4, record_every=4)
    assert result.t == pytest.approx(np.arange(21) * 0.02)
    assert result.states.shape == (2, 21, 15)
    ended = result.t > result.t_end[0] + 0.02
    assert np.isnan(result.states[0, ended]).all() and np.isfinite(result.states[1]).all()
    assert result.t_command == pytest.approx(np.arange(20) * 0.02)
    assert result.commands[1] == pytest.approx(np.tile([0.4, 0.0, 1.0], (20, 1)))  # executed on the lattice
    issued = result.t_command <= result.t_end[0]
    assert np.isfinite(result.commands[0, issued]).all() and np.isnan(result.commands[0, ~issued]).all()


def test_summaries_report_energy_change_margin_and_time_in_lift(plant):
    x0 = np.array([launch(), launch()])
    updraft = GaussianUpdraft(centre_xy=(3.0, 2.0), peak_mps=3.0, radius_m=0.5)
    result = rollout(plant, x0, wind=[StillAir(), updraft], duration=0.8, record_every=1, useful_lift_mps=0.5)
    g = plant.gravity_mps2
    assert result.energy_change == pytest.approx(specific_energy(result.final_state, g) - specific_energy(x0, g))
    margins = np.minimum.reduce([result.states[..., 0] - SAFE_VOLUME.lo[0], result.states[..., 1] - SAFE_VOLUME.lo[1],
                                 SAFE_VOLUME.hi[1] - result.states[..., 1], result.states[..., 2] - SAFE_VOLUME.lo[2],
                                 SAFE_VOLUME.hi[2] - result.states[..., 2]])
    assert result.min_margin == pytest.approx(margins.min(axis=1))
    assert result.time_in_lift[0] == 0.0 and result.time_in_lift[1] > 0.1
    assert result.energy_change[1] > result.energy_change[0]  # the updraft pays for height
    assert result.counts() == {"in_flight": 2}


class WrongShape:
    def command(self, t, x_hat):
        return np.zeros(3)


def test_bad_arguments_are_reported_clearly(plant):
    with pytest.raises(InputError, match=r"x0: expected \(N, 15\)"):
        rollout(plant, np.zeros((2, 12)))
    with pytest.raises(ParamsError, match="whole multiple of dt"):
        rollout(plant, launch(), command_period=0.013)
    with pytest.raises(InputError, match="plants: expected one per rollout"):
        rollout([plant, plant], np.array([launch()] * 3))
    with pytest.raises(InputError, match=r"command\(\) returned shape \(3,\); expected \(1, 3\)"):
        rollout(plant, launch(), WrongShape(), duration=0.1)


def test_faces_default_to_the_arena_safe_volume():
    faces = Faces.arena()
    assert faces.lo == SAFE_VOLUME.lo and faces.hi == SAFE_VOLUME.hi and faces.exit_x == EXIT_X
