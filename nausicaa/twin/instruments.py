"""The virtual arena's motion capture and command chain (thesis 3.2-3.3, App. B).

- ``Vicon``: 200 Hz poses with noise, the capture-to-report latency of Table 3.4 /
  B.5, dropped frames (singly and in occlusion bursts, as in the lab's throw logs)
  and occasional duplicate deliveries; then the lab's processing of App. B.2 into
  the 15-state stream (finite-difference velocity and SO(3) body rates, both
  through the 8 Hz one-pole filter; surface states propagated from the logged
  commands with the nominal actuator model, eq. B.26).
- ``CommandChain``: the ground-to-surface timing of the COTS RC path (Table 3.3)
  and the per-surface response times (Table 3.4, instruments/latency_summary.csv)
  as the simulator's timing parameters.

``ideal()`` instruments pass the truth through unchanged: no noise, no latency,
no dropped frames, the plant's own timing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from nausicaa.dynamics.commands import surface_targets
from nausicaa.dynamics.plant import PlantParams, TimingParams
from nausicaa.dynamics.state import body_to_arena

Vec3 = tuple[float, float, float]


class Frozen(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


@dataclass(frozen=True)
class Observation:
    """What the lab's logger would have written: host time, Vicon frame number, processed state."""

    host_t: np.ndarray  # (K,) s, on the simulation clock
    frame: np.ndarray  # (K,) int
    states: np.ndarray  # (K, 15)


class Vicon(Frozen):
    """Motion capture and the lab's state processing (Table B.4 constants)."""

    rate_hz: float = Field(200.0, gt=0.0)
    position_noise_m: float = Field(1e-4, ge=0.0, description="static reference phase: 0.02-0.04 mm, rounded up for motion")
    attitude_noise_rad: float = Field(3.5e-4, ge=0.0, description="about 0.02 deg")
    latency_median_s: float = Field(0.0149, ge=0.0, description="Table 3.4 T_V,l median")
    latency_sigma_s: float = Field(0.0009, ge=0.0)
    latency_spike_probability: float = Field(0.005, ge=0.0, le=1.0, description="rare slow reports, up to the Table 3.4 max")
    latency_spike_max_s: float = Field(0.0369, ge=0.0)
    drop_probability: float = Field(0.2, ge=0.0, lt=1.0, description="frames the host does not process (about 1 in 5 in the lab logs)")
    burst_probability: float = Field(0.01, ge=0.0, le=1.0, description="chance per frame that an occlusion burst starts")
    burst_frames: tuple[int, int] = (5, 10)
    duplicate_probability: float = Field(0.002, ge=0.0, le=1.0)
    processing: str = Field("estimator", pattern="^(estimator|truth)$",
                            description="estimator: App. B.2 processing of the noisy poses; truth: the true state")
    filter_cutoff_hz: float = Field(8.0, gt=0.0)
    rate_clip_radps: float = Field(6.0, gt=0.0)

    @classmethod
    def ideal(cls) -> "Vicon":
        return cls(position_noise_m=0.0, attitude_noise_rad=0.0, latency_median_s=0.0, latency_sigma_s=0.0,
                   latency_spike_probability=0.0, drop_probability=0.0, burst_probability=0.0,
                   duplicate_probability=0.0, processing="truth")

    def stream(self, t: np.ndarray, states: np.ndarray, t_end: float, rng: np.random.Generator,
               first_frame: int = 1_000_000) -> tuple[Observation, np.ndarray]:
        """The frames as the Vicon delivers them (duplicates included), and the true states at their capture times.

        ``t`` (T,) and ``states`` (T, 15) are a trajectory valid up to ``t_end``.
        """
        period = 1.0 / self.rate_hz
        phase = 0.0 if self.processing == "truth" and self.latency_median_s == 0.0 else rng.uniform(0.0, period)
        capture = phase + period * np.arange(int(math.floor((t_end - phase) / period)) + 1)
        frame = first_frame + np.arange(len(capture))
        keep = self._received(len(capture), rng)
        capture, frame = capture[keep], frame[keep]
        truth = _interpolate_states(t, states, capture)
        host_t = _strictly_increasing(capture + self._latency(len(capture), rng))  # the host reports in order
        poses = truth.copy()
        if self.processing != "truth":
            poses[:, 0:3] += rng.normal(0.0, self.position_noise_m, (len(capture), 3))
            poses[:, 3:6] += rng.normal(0.0, self.attitude_noise_rad, (len(capture), 3))
        again = np.flatnonzero(rng.random(len(frame)) < self.duplicate_probability)
        order = np.sort(np.concatenate([np.arange(len(frame)), again]))
        delivered = Observation(host_t=_strictly_increasing(host_t[order]), frame=frame[order].astype(np.int64),
                                states=poses[order])
        return delivered, truth[order]

    def observe(self, t: np.ndarray, states: np.ndarray, t_end: float, delta_estimate, rng: np.random.Generator,
                first_frame: int = 1_000_000) -> Observation:
        """The processed stream the lab's logger writes: one row per frame, the 15 states of eq. 6.1."""
        delivered, truth = self.stream(t, states, t_end, rng, first_frame)
        first = np.concatenate([[True], np.diff(delivered.frame) > 0])  # a repeated frame is not used (App. B.2.2)
        host_t, frame = delivered.host_t[first], delivered.frame[first]
        if self.processing == "truth":
            return Observation(host_t=host_t, frame=frame, states=truth[first])
        processed = self._process(delivered.states[first], truth[0], frame, 1.0 / self.rate_hz)
        processed[:, 12:15] = delta_estimate(host_t)
        return Observation(host_t=host_t, frame=frame, states=processed)

    def _received(self, n: int, rng: np.random.Generator) -> np.ndarray:
        keep = rng.random(n) >= self.drop_probability
        starts = np.flatnonzero(rng.random(n) < self.burst_probability)
        for start in starts:
            length = rng.integers(self.burst_frames[0], self.burst_frames[1] + 1)
            keep[start + 1:start + 1 + length] = False
        keep[:2] = True  # the handoff frames: the lab's record starts at a processed frame
        return keep

    def _latency(self, n: int, rng: np.random.Generator) -> np.ndarray:
        latency = self.latency_median_s + self.latency_sigma_s * rng.standard_normal(n)
        spikes = rng.random(n) < self.latency_spike_probability
        latency[spikes] = rng.uniform(self.latency_median_s, max(self.latency_spike_max_s, self.latency_median_s), spikes.sum())
        return np.maximum(latency, 0.0)

    def _process(self, poses: np.ndarray, warm: np.ndarray, frame: np.ndarray, period: float) -> np.ndarray:
        """App. B.2: velocity and body rates from successive poses, one-pole filtered, in body axes.

        The lab's estimator runs through the hand-held approach before the launch,
        so its filters start warm: here, at the true velocity and rates of the first frame.
        """
        out = poses.copy()
        c = body_to_arena(poses[:, 3:6])
        velocity = np.diag([1.0, 1.0, -1.0]) @ _dcm_single(warm[3:6]) @ warm[6:9]  # arena-frame velocity (B.9 inverted)
        rates = warm[9:12].copy()
        out[0, 6:9], out[0, 9:12] = warm[6:9], warm[9:12]
        for k in range(1, len(poses)):
            dt = (frame[k] - frame[k - 1]) * period
            alpha = 1.0 - math.exp(-2.0 * math.pi * self.filter_cutoff_hz * dt)
            raw_velocity = (poses[k, 0:3] - poses[k - 1, 0:3]) / dt
            velocity = velocity + alpha * (raw_velocity - velocity)
            raw_rates = np.clip(_log_so3(c[k - 1].T @ c[k]) / dt, -self.rate_clip_radps, self.rate_clip_radps)
            rates = rates + alpha * (raw_rates - rates)
            out[k, 6:9] = c[k].T @ (np.array([1.0, 1.0, -1.0]) * velocity)
            out[k, 9:12] = rates
        return out


class CommandChain(Frozen):
    """Ground command to surface motion through the COTS RC path, as the simulator's timing.

    The simulator delays each command by command_delay_s plus U(0, jitter_s); the
    measured chain (Table 3.3: median 33.9 ms, P95 57.8 ms) is matched in median and
    P95 by U(7.4, 60.4) ms, after which the servo starts to move 38.9 ms later (the
    median t10 of 72.8 ms, Table 3.4, less the chain median) and follows a first-order
    lag whose time constant is each surface's (t50 - t10) / ln 2 from the bench test.
    """

    chain_latency_s: tuple[float, float] = (0.0074, 0.0604)
    servo_onset_s: float = Field(0.0389, ge=0.0)
    actuator_tau_s: Vec3 = (0.0466, 0.0376, 0.0586)  # aileron (mean of L and R), elevator, rudder
    bridge_timeout_s: float = Field(0.25, gt=0.0, description="the bridge's fallback to neutral; open-loop throws never reach it")
    ideal_chain: bool = False

    @classmethod
    def ideal(cls) -> "CommandChain":
        return cls(ideal_chain=True)

    def timing(self, plant: PlantParams) -> TimingParams:
        """The timing the truth flies with (the plant's own for an ideal chain)."""
        if self.ideal_chain:
            return plant.timing
        low, high = self.chain_latency_s
        return plant.timing.model_copy(update={
            "command_delay_s": self.servo_onset_s + low,
            "jitter_s": high - low,
            "actuator_tau_s": self.actuator_tau_s,
        })


def nominal_surface_estimate(plant: PlantParams, command_t: np.ndarray, commands: np.ndarray):
    """The lab's estimate of the surface states from the logged commands (eq. B.26, nominal timing).

    Returns a function of host times -> (K, 3) deflections in rad.
    """
    timing = plant.timing
    targets = surface_targets(commands, plant.control.limits_rad()) + np.asarray(plant.control.neutral_trim_rad)
    tau = np.asarray(timing.actuator_tau_s)
    arrive = command_t + timing.command_delay_s

    def estimate(times: np.ndarray) -> np.ndarray:
        out = np.zeros((len(times), 3))
        delta, t_prev = np.zeros(3), None
        for k, t in enumerate(times):
            if t_prev is not None:
                index = np.searchsorted(arrive, t_prev, side="right") - 1
                target = targets[index] if index >= 0 else np.zeros(3)
                delta = delta + (1.0 - np.exp(-(t - t_prev) / tau)) * (target - delta)
            out[k] = delta
            t_prev = t
        return out

    return estimate


# -- small geometry helpers ----------------------------------------------------------------------


def _strictly_increasing(times: np.ndarray, step: float = 1e-5) -> np.ndarray:
    out = times.copy()
    for k in range(1, len(out)):
        out[k] = max(out[k], out[k - 1] + step)
    return out


def _interpolate_states(t: np.ndarray, states: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Linear interpolation of each state component (exact at the recorded times)."""
    index = np.clip(np.searchsorted(t, at, side="right") - 1, 0, len(t) - 2)
    span = t[index + 1] - t[index]
    weight = np.clip((at - t[index]) / span, 0.0, 1.0)[:, None]
    return (1.0 - weight) * states[index] + weight * states[index + 1]


def _dcm_single(angles: np.ndarray) -> np.ndarray:
    return body_to_arena(np.asarray(angles)[:3])


def _log_so3(q: np.ndarray) -> np.ndarray:
    """Rotation vector of a rotation matrix (the vee of its logarithm)."""
    cos_angle = np.clip((np.trace(q) - 1.0) / 2.0, -1.0, 1.0)
    angle = math.acos(cos_angle)
    axis = np.array([q[2, 1] - q[1, 2], q[0, 2] - q[2, 0], q[1, 0] - q[0, 1]])
    if angle < 1e-9:
        return 0.5 * axis
    return angle / (2.0 * math.sin(angle)) * axis
