"""Command lattice, surface limits, servo packets and the latency model (thesis 3.3.2, App. B.3)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from nausicaa.dynamics import (
    CommandSchedule,
    ConstantCommand,
    Faces,
    TimingParams,
    decode_packet_codes,
    packet_codes,
    quantise,
    rollout,
    servo_commands,
    state_vector,
    surface_targets,
)


def test_commands_are_saturated_then_rounded_to_the_02_lattice():
    raw = np.array([0.07, 0.11, -0.29, 0.71, 1.7, -3.0, -0.95])
    assert quantise(raw) == pytest.approx([0.0, 0.2, -0.2, 0.8, 1.0, -1.0, -1.0])
    assert quantise(raw, step=0.0) == pytest.approx(np.clip(raw, -1, 1))  # a plant without a lattice


def test_surface_targets_use_the_measured_asymmetric_limits(plant):
    limits = plant.control.limits_rad()
    full = surface_targets(np.array([[1.0, 1.0, 1.0], [-1.0, -1.0, -1.0], [0.5, -0.5, 0.2]]), limits)
    assert np.degrees(full[0]) == pytest.approx([19.3, 23.7, 33.0])
    assert np.degrees(full[1]) == pytest.approx([-21.5, -32.0, -33.0])
    assert np.degrees(full[2]) == pytest.approx([9.65, -16.0, 6.6])


def test_aggregate_commands_map_to_the_four_servo_channels_and_packet_codes():
    # Eq. B.17-B.19: full right aileron, neutral elevator and rudder.
    servo = servo_commands(np.array([1.0, 0.0, 0.0]))
    assert servo == pytest.approx([1.0, 1.0, 0.0, 0.0])  # aR mixed -1, then servo sign -1; aL +1
    assert packet_codes(servo).tolist() == [65535, 65535, 32768, 32768]
    assert servo_commands(np.array([0.0, 1.0, -1.0])) == pytest.approx([0.0, 0.0, -1.0, -1.0])
    nu = np.array([[0.4, -0.6, 0.2], [-1.0, 1.0, 0.8]])
    assert decode_packet_codes(packet_codes(servo_commands(nu))) == pytest.approx(nu, abs=1e-4)


def _step_response(plant, timing, duration=0.3):
    return rollout(plant.in_vacuum(), state_vector(z=100.0, u=6.0), ConstantCommand((1.0, 0.0, 0.0)),
                   duration=duration, timing=timing, faces=Faces.unbounded(), record_every=1)


@pytest.mark.parametrize("case, t50_ms", [("median", 107.6), ("conservative", 150.8)])
def test_a_step_command_reaches_half_travel_at_the_measured_t50(plant, case, t50_ms):
    timing = getattr(TimingParams, case)()
    result = _step_response(plant, timing)
    travel = result.states[0, :, 12] / math.radians(19.3)
    crossing = np.interp(0.5, travel, result.t)
    # The delay is resolved to the 5 ms integration step; the first-order lag does the rest (eq. 3.5).
    model_t50 = timing.command_delay_s + timing.actuator_tau_s[0] * math.log(2)
    print(f"\n{case}: half travel at {1000 * crossing:.1f} ms (model {1000 * model_t50:.1f}, measured {t50_ms} ms)")
    assert model_t50 == pytest.approx(t50_ms / 1000, abs=0.5e-3)
    assert crossing == pytest.approx(model_t50, abs=0.005)
    assert np.all(result.states[0, result.t < timing.command_delay_s, 12] == 0.0)


class Recorder:
    """A controller that remembers what it was shown."""

    def __init__(self):
        self.seen: list[tuple[float, np.ndarray]] = []

    def command(self, t, x_hat):
        self.seen.append((float(t[0]), x_hat[0].copy()))
        return np.zeros((t.shape[0], 3))


def test_the_controller_sees_the_state_from_the_state_feedback_delay_ago(plant, launch_state):
    recorder = Recorder()
    result = rollout(plant, launch_state, recorder, duration=0.5, faces=Faces.unbounded(), record_every=1)
    delay = plant.timing.state_delay_s
    for t, seen in recorder.seen:
        if t < delay:
            assert seen == pytest.approx(launch_state)
        else:
            expected = [np.interp(t - delay, result.t, result.states[0, :, j]) for j in range(15)]
            assert seen == pytest.approx(expected, rel=1e-12, abs=1e-12)
    assert [t for t, _ in recorder.seen[:3]] == pytest.approx([0.0, 0.02, 0.04])


def test_command_jitter_delays_arrivals_reproducibly_and_independently_of_the_batch(plant):
    jittery = plant.timing.model_copy(update={"jitter_s": 0.015})
    x0 = state_vector(z=100.0, u=6.0)
    times = np.arange(0.0, 0.3, 0.02)
    flapping = CommandSchedule(times, [[(-1.0) ** k, 0.0, 0.0] for k in range(times.size)])

    def fly(n, timing):
        return rollout(plant.in_vacuum(), np.tile(x0, (n, 1)), flapping, duration=0.3, timing=timing,
                       faces=Faces.unbounded(), record_every=1, seed=7).states

    alone, batch, steady = fly(1, jittery), fly(4, jittery), fly(1, plant.timing)
    assert np.array_equal(alone[0], batch[0])
    assert not np.array_equal(batch[0], batch[1])  # each rollout draws its own jitter
    first_motion = lambda states: np.argmax(states[:, 12] != 0)  # noqa: E731
    assert all(first_motion(batch[n]) >= first_motion(steady[0]) for n in range(4))


def test_the_conservative_timing_case_is_the_thesis_one():
    conservative = TimingParams.conservative()
    assert conservative.state_delay_s == pytest.approx(0.0369)
    assert conservative.actuator_tau_s == pytest.approx((0.1125,) * 3)
    assert TimingParams.median().state_delay_s == pytest.approx(0.0349)
