"""Controllers: logged schedules (replay) and the time-varying affine feedback law of the primitives."""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.dynamics import AffineFeedback, CommandSchedule, Controller, Faces, rollout, state_vector


def test_a_logged_schedule_holds_each_command_until_the_next():
    schedule = CommandSchedule([0.0, 0.1, 0.25], [[0, 0, 0], [0.2, -0.4, 0], [0, 1, -1]])
    t = np.array([-0.5, 0.0, 0.05, 0.1, 0.2, 0.25, 9.0])
    expected = [[0, 0, 0], [0, 0, 0], [0, 0, 0], [0.2, -0.4, 0], [0.2, -0.4, 0], [0, 1, -1], [0, 1, -1]]
    assert schedule.command(t, np.zeros((7, 15))) == pytest.approx(np.array(expected))


def test_schedules_can_differ_per_rollout():
    times = np.array([[0.0, 0.1], [0.0, np.inf]])  # the second row has one real sample
    commands = np.array([[[0, 0, 0], [1, 0, 0]], [[0, 0.6, 0], [9, 9, 9]]])
    out = CommandSchedule(times, commands).command(np.array([0.2, 0.2]), np.zeros((2, 15)))
    assert out == pytest.approx(np.array([[1, 0, 0], [0, 0.6, 0]]))


def test_affine_feedback_is_the_reference_minus_gain_times_the_state_error():
    rng = np.random.default_rng(3)
    times = np.array([0.0, 0.1, 0.2])
    nu_ref, x_ref, gains = rng.normal(size=(3, 3)), rng.normal(size=(3, 15)), rng.normal(size=(3, 3, 15))
    law = AffineFeedback(times, nu_ref, x_ref, gains)
    x_hat = rng.normal(size=(2, 15))
    out = law.command(np.array([0.1, 0.15]), x_hat)
    assert out[0] == pytest.approx(nu_ref[1] - gains[1] @ _wrapped_error(x_hat[0], x_ref[1]))
    middle = 0.5 * (x_ref[1] + x_ref[2])
    expected = 0.5 * (nu_ref[1] + nu_ref[2]) - 0.5 * (gains[1] + gains[2]) @ _wrapped_error(x_hat[1], middle)
    assert out[1] == pytest.approx(expected)


def _wrapped_error(x, ref):
    error = x - ref
    error[3:6] = (error[3:6] + np.pi) % (2 * np.pi) - np.pi
    return error


def test_heading_errors_are_wrapped_so_a_law_does_not_unwind_a_full_turn():
    gains = np.zeros((1, 3, 15))
    gains[0, 2, 5] = 1.0  # rudder on heading error
    law = AffineFeedback([0.0], np.zeros((1, 3)), state_vector(psi=np.pi - 0.05)[None], gains)
    out = law.command(np.array([0.0]), state_vector(psi=-np.pi + 0.05)[None])
    assert out[0, 2] == pytest.approx(-0.1)


def test_a_law_can_start_later_and_be_given_per_rollout():
    gains = np.zeros((2, 1, 3, 15))
    law = AffineFeedback([0.0], [[[0.2, 0, 0]], [[0, 0.4, 0]]], np.zeros((2, 1, 15)), gains, start_time=[0.0, 1.0])
    assert law.command(np.array([1.0, 1.0]), np.zeros((2, 15))) == pytest.approx(np.array([[0.2, 0, 0], [0, 0.4, 0]]))


def test_the_governor_can_switch_laws_behind_the_same_protocol(plant):
    class EveryTenthOfASecond:
        """A stand-in for the governor: picks a new law every 0.10 s (every fifth 50 Hz call)."""

        def __init__(self, laws):
            self.laws, self.calls, self.choices = laws, 0, []

        def command(self, t, x_hat):
            if self.calls % 5 == 0:
                self.choices.append(int(self.calls // 5) % len(self.laws))
            self.calls += 1
            return self.laws[self.choices[-1]].command(t, x_hat)

    laws = [AffineFeedback([0.0], [[0, 0.2, 0]], np.zeros((1, 15)), np.zeros((1, 3, 15))),
            AffineFeedback([0.0], [[0, -0.2, 0]], np.zeros((1, 15)), np.zeros((1, 3, 15)))]
    governor = EveryTenthOfASecond(laws)
    assert isinstance(governor, Controller)
    result = rollout(plant, state_vector(x=1.3, y=2.0, z=1.5, u=6.0), governor, duration=0.4,
                     faces=Faces.unbounded(), record_every=4)
    assert governor.choices == [0, 1, 0, 1]
    assert result.commands[0, :, 1] == pytest.approx([0.2] * 5 + [-0.2] * 5 + [0.2] * 5 + [-0.2] * 5)
