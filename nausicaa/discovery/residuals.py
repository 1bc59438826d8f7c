"""Equation-error residuals of a plant against measured throws: body forces and moments it does not explain.

For one throw, the measured motion is reconstructed from the motion-capture poses alone
(:func:`measure_motion`):

- time is the Vicon frame clock (frame number / frame rate, aligned to the record's
  clock by the median offset), because the host's receive times jitter by about 2 ms —
  at 5 m/s that is 10 mm of position, a hundred times the pose noise;
- the poses are resampled onto every frame of that clock (cubic interpolation over the
  dropped frames) and differentiated with a Savitzky–Golay filter: position to arena
  velocity and acceleration, Euler angles to their rates and accelerations, and from those
  the body velocity, body rates and their derivatives (u̇, v̇, ẇ, ṗ, q̇, ṙ);
- the velocity and rate columns of the record are not used: the lab's estimator (and the
  virtual arena's copy of it, App. B.2) passes them through an 8 Hz one-pole filter whose
  20 ms lag would show up as a spurious damping or delay;
- the noise of each channel is estimated from the scatter of the observed poses about the
  smooth fit, corrected for the fit's own share of the noise, and carried to the second
  derivative through the filter's coefficients.

A second-derivative filter is a low-pass filter of the true acceleration: its coefficients
factor as the second difference times a kernel ``g``, so the measured acceleration is
``h² g * ẍ``. Fast events — a strip sweeping through its stall blend, a surface step — are
smeared by it, so the model's prediction is passed through the same kernel before the two
are compared (:func:`acceleration_kernel`): the residual then measures what the model
misses, not what the filter cannot resolve, and a wider, quieter window costs no bias.

The model's prediction (:func:`model_loads`) is the plant's state derivative at the measured
state with the surface state *the plant's own actuator model realises from the logged
commands* (:func:`realised_surfaces`) — the record's own δ columns are the nominal estimate,
which is exactly what an actuator effect changes. Commands are realised as the simulator
realises them in a replay (``nausicaa.sysid.replay``): the schedule sampled at the 50 Hz
command instants from the launch, lattice, surface map and neutral offsets, the command
delay (plus half the jitter) resolved to the 200 Hz step, then the first-order lag, from
the launch state's surfaces. So the equation error and the output error describe one model.

The residual in load units is ``m (a_meas − a_model)`` for X, Y, Z (N), a the CG's inertial
acceleration in body axes (``v̇ + ω × v``, so at the same state this is ``m (v̇_meas − v̇_model)``),
and ``I (ω̇_meas − ω̇_model)`` for L, M, N (N m).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator
from scipy.interpolate import CubicSpline
from scipy.signal import deconvolve, savgol_coeffs, savgol_filter

from nausicaa.core.errors import InputError
from nausicaa.dynamics.commands import quantise, surface_targets
from nausicaa.dynamics.linearise import state_derivatives
from nausicaa.dynamics.packing import PackedPlant, pack_plant
from nausicaa.dynamics.plant import PlantParams
from nausicaa.dynamics.state import D_Z, body_to_arena
from nausicaa.flight.records import ThrowRecord
from nausicaa.sysid.replay import logged_commands

AXES = ("X", "Y", "Z", "L", "M", "N")


class Differentiation(BaseModel):
    """How the poses are turned into accelerations."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    window_s: float = Field(0.15, gt=0.0, le=1.0, description="Savitzky-Golay window of the accelerations "
                            "(rounded to an odd frame count)")
    state_window_s: float = Field(0.05, gt=0.0, le=1.0, description="Savitzky-Golay window of the states the model "
                                  "is evaluated at: short, because their noise costs little and their lag a lot")
    polyorder: int = Field(3, ge=2, le=6, description="Savitzky-Golay polynomial order")
    frame_rate_hz: float | None = Field(None, gt=0.0, description="Vicon frame rate; None estimates it from the record")
    max_gap_s: float = Field(0.03, gt=0.0, description="a longer run of dropped frames masks the samples whose window spans it")
    min_valid_samples: int = Field(20, ge=1, description="a throw with fewer usable samples is left out")
    command_period_s: float = Field(0.02, gt=0.0, description="the replay's command rate (50 Hz)")
    step_s: float = Field(0.005, gt=0.0, description="the simulator's step: command arrivals are resolved to it")

    def window_frames(self, rate_hz: float, window_s: float | None = None) -> int:
        frames = max(int(round((window_s or self.window_s) * rate_hz)), self.polyorder + 2)
        return frames + 1 if frames % 2 == 0 else frames

    @model_validator(mode="after")
    def _step_divides_the_command_period(self) -> "Differentiation":
        ratio = self.command_period_s / self.step_s
        if abs(ratio - round(ratio)) > 1e-9:
            raise ValueError(f"command_period_s ({self.command_period_s}) must be a whole multiple of step_s ({self.step_s})")
        return self


@dataclass(frozen=True)
class MeasuredMotion:
    """One throw's motion on a uniform frame grid, from the poses alone."""

    record: ThrowRecord
    t: np.ndarray  # (K,) s on the record's clock
    kinematics: np.ndarray  # (K, 12) x, y, z, phi, theta, psi, u, v, w, p, q, r
    accelerations: np.ndarray  # (K, 6) the CG's inertial acceleration in body axes (m/s²), ṗ, q̇, ṙ (rad/s²)
    valid: np.ndarray  # (K,) bool: inside the record, away from its ends and from long dropouts
    noise: np.ndarray  # (2,) standard deviation of a linear (m/s²) and an angular (rad/s²) acceleration sample
    kernel: np.ndarray  # the low-pass filter the differentiation applies to the true acceleration (sums to 1)

    @property
    def id(self) -> str:
        return self.record.id


@dataclass(frozen=True)
class EquationError:
    """Measured minus predicted body loads of one throw."""

    motion: MeasuredMotion
    residual: np.ndarray  # (K, 6) X, Y, Z (N), L, M, N (N m)
    noise: np.ndarray  # (6,) standard deviation of one sample of each axis, from the measurement noise

    @property
    def id(self) -> str:
        return self.motion.id

    @property
    def valid(self) -> np.ndarray:
        return self.motion.valid


# -- the measured side ------------------------------------------------------------------------------


def measure_motion(record: ThrowRecord, settings: Differentiation = Differentiation()) -> MeasuredMotion:
    """Reconstruct the throw's kinematics and accelerations from its poses; see the module docstring."""
    frames, t0, h, poses = _frame_clock(record, settings)
    rate = 1.0 / h
    window = settings.window_frames(rate)
    if frames[-1] - frames[0] + 1 < window + 2:
        raise InputError(f"record {record.id}: too short to differentiate ({len(frames)} frames, window {window})")
    grid = np.arange(frames[0], frames[-1] + 1)
    t = t0 + (grid - frames[0]) * h
    angles = np.unwrap(poses[:, 3:6], axis=0)
    spline = CubicSpline(frames, np.column_stack([poses[:, 0:3], angles]), axis=0)
    resampled = spline(grid)
    smooth, first, second = (savgol_filter(resampled, window, settings.polyorder, deriv=k, delta=h, axis=0)
                             for k in range(3))
    accelerations = _body_accelerations(smooth, first, second)
    short = settings.window_frames(rate, settings.state_window_s)
    kinematics = _body_kinematics(*(savgol_filter(resampled, short, settings.polyorder, deriv=k, delta=h, axis=0)
                                    for k in range(2)))
    observed = np.isin(grid, frames)
    noise = _acceleration_noise(resampled[observed] - smooth[observed], window, settings.polyorder, h)
    valid = _valid_samples(grid, frames, t, window, settings.max_gap_s * rate)
    if valid.sum() < settings.min_valid_samples:
        raise InputError(f"record {record.id}: only {int(valid.sum())} usable samples "
                         f"(need {settings.min_valid_samples}); too short or too many dropped frames")
    return MeasuredMotion(record=record, t=t, kinematics=kinematics, accelerations=accelerations, valid=valid,
                          noise=noise, kernel=acceleration_kernel(window, settings.polyorder, h))


def measure_motions(records: Sequence[ThrowRecord], settings: Differentiation = Differentiation()
                    ) -> tuple[list[MeasuredMotion], dict[str, str]]:
    """Every record that can be differentiated, and why the others cannot (id -> reason)."""
    motions, skipped = [], {}
    for record in records:
        try:
            motions.append(measure_motion(record, settings))
        except InputError as exc:
            skipped[record.id] = str(exc)
    return motions, skipped


def _frame_clock(record: ThrowRecord, settings: Differentiation) -> tuple[np.ndarray, float, float, np.ndarray]:
    """Unique frame numbers, the record-clock time of the first, the frame period, and the frames' poses.

    The frame clock is aligned to the record's by the median offset between the two.
    """
    frames, first = np.unique(np.asarray(record.frame, dtype=np.int64), return_index=True)
    poses, host_t = record.states[first, 0:6], record.t_s[first]
    if len(frames) < 3:
        raise InputError(f"record {record.id}: too short to differentiate ({len(frames)} frames)")
    if not np.isfinite(poses).all():
        raise InputError(f"record {record.id}: non-finite poses")
    if settings.frame_rate_hz is not None:
        period = 1.0 / settings.frame_rate_hz
    else:
        period = (host_t[-1] - host_t[0]) / (frames[-1] - frames[0])
        if not period > 0.0:
            raise InputError(f"record {record.id}: frame numbers and times do not both increase")
        period = 1.0 / round(1.0 / period)  # Vicon runs at a whole number of frames per second
    elapsed = (frames - frames[0]) * period
    return frames, float(np.median(host_t - elapsed)), period, poses


def _body_kinematics(smooth: np.ndarray, first: np.ndarray) -> np.ndarray:
    """(K, 12) pose, body velocity and body rates from arena positions and Euler angles with their rates."""
    return np.column_stack([smooth[:, 0:6], arena_to_body(smooth[:, 3:6], first[:, 0:3]),
                            _body_rates(smooth[:, 3:6], first[:, 3:6])])


def _body_rates(angles: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """Euler-angle rates to body rates: the inverse of the attitude kinematics of eq. F.3."""
    phi, theta = angles[:, 0], angles[:, 1]
    dphi, dtheta, dpsi = rates[:, 0], rates[:, 1], rates[:, 2]
    sf, cf, st, ct = np.sin(phi), np.cos(phi), np.sin(theta), np.cos(theta)
    return np.column_stack([dphi - dpsi * st, dtheta * cf + dpsi * ct * sf, dpsi * ct * cf - dtheta * sf])


def _body_accelerations(smooth: np.ndarray, first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """(K, 6): the CG's acceleration in body axes and the derivative of the body rates."""
    phi, theta = smooth[:, 3], smooth[:, 4]
    dphi, dtheta, dpsi = first[:, 3], first[:, 4], first[:, 5]
    ddphi, ddtheta, ddpsi = second[:, 3], second[:, 4], second[:, 5]
    sf, cf, st, ct = np.sin(phi), np.cos(phi), np.sin(theta), np.cos(theta)
    dp = ddphi - ddpsi * st - dpsi * dtheta * ct
    dq = ddtheta * cf - dtheta * dphi * sf + ddpsi * ct * sf - dpsi * dtheta * st * sf + dpsi * dphi * ct * cf
    dr = ddpsi * ct * cf - dpsi * dtheta * st * cf - dpsi * dphi * ct * sf - ddtheta * sf - dtheta * dphi * cf
    return np.column_stack([arena_to_body(smooth[:, 3:6], second[:, 0:3]), dp, dq, dr])


def arena_to_body(attitude: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """(K, 3) arena-frame (z up) vectors in body axes: C^T D_z a."""
    return np.einsum("kji,kj->ki", body_to_arena(attitude), D_Z * vectors)


def body_to_arena_vectors(attitude: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """(K, 3) body-axis vectors in the arena frame (z up): D_z C b."""
    return D_Z * np.einsum("kij,kj->ki", body_to_arena(attitude), vectors)


def acceleration_kernel(window: int, order: int, h: float) -> np.ndarray:
    """g h² with c₂ = [1, -2, 1] * g: the second-derivative filter seen as a smoothing of the acceleration."""
    quotient, remainder = deconvolve(savgol_coeffs(window, order, deriv=2, delta=h), [1.0, -2.0, 1.0])
    assert np.abs(remainder).max() < 1e-6 * np.abs(quotient).max(), "a second-derivative filter annihilates lines"
    return quotient * h * h


def smoothed(values: np.ndarray, kernel: np.ndarray) -> np.ndarray:
    """Each column of (K, n) values through the kernel, centred (the kernel has odd length)."""
    return np.column_stack([np.convolve(values[:, j], kernel, mode="same") for j in range(values.shape[1])])


def _acceleration_noise(scatter: np.ndarray, window: int, order: int, h: float) -> np.ndarray:
    """(linear, angular) acceleration noise from the scatter of the observed poses about the fit.

    For white noise of variance σ², the scatter about a Savitzky–Golay fit has variance
    σ² (1 - c₀), c₀ the filter's centre weight; the second derivative's noise is σ ‖c₂‖.
    """
    centre = savgol_coeffs(window, order)[window // 2]
    gain = np.linalg.norm(savgol_coeffs(window, order, deriv=2, delta=h))
    sigma_position = float(np.sqrt(np.mean(scatter[:, 0:3] ** 2) / (1.0 - centre))) if len(scatter) else 0.0
    sigma_angle = float(np.sqrt(np.mean(scatter[:, 3:6] ** 2) / (1.0 - centre))) if len(scatter) else 0.0
    return np.array([sigma_position * gain, sigma_angle * gain])


def _valid_samples(grid: np.ndarray, frames: np.ndarray, t: np.ndarray, window: int, max_gap_frames: float) -> np.ndarray:
    """Samples after the launch whose filter window lies inside the record and spans no long dropout."""
    half = window // 2
    valid = (t >= 0.0) & (np.arange(len(grid)) >= half) & (np.arange(len(grid)) < len(grid) - half)
    gaps = np.flatnonzero(np.diff(frames) > max_gap_frames + 1)
    for g in gaps:
        start, stop = frames[g] - grid[0], frames[g + 1] - grid[0]
        valid[max(start - half, 0):stop + half + 1] = False
    return valid


def measured_loads(plant: PlantParams, motion: MeasuredMotion) -> np.ndarray:
    """(K, 6) m a and I ω̇ of the measured motion, body axes."""
    return _inertial(plant, motion.accelerations)


def _inertial(plant: PlantParams, accelerations: np.ndarray) -> np.ndarray:
    return np.column_stack([plant.mass_kg * accelerations[:, 0:3], accelerations[:, 3:6] @ plant.inertia.matrix().T])


# -- the model's side -------------------------------------------------------------------------------


def realised_surfaces(packed: PackedPlant, record: ThrowRecord, t: np.ndarray,
                      settings: Differentiation = Differentiation()) -> np.ndarray:
    """(K, 3) surface deflections at times ``t`` as the plant's actuator model realises the logged commands.

    As in a replay: the schedule sampled at the command instants from t = 0, quantised to the
    lattice, mapped to surface targets plus the neutral offsets, arriving after the command
    delay (and half the jitter) at the next simulator step, then the first-order lag from the
    launch state's surfaces (which also hold before the launch).
    """
    t = np.asarray(t, dtype=float)
    actuator = packed.actuator
    horizon = max(float(t.max(initial=0.0)), 0.0)
    instants = np.arange(int(math.floor(horizon / settings.command_period_s)) + 1) * settings.command_period_s
    raw = logged_commands([record]).command(instants, np.zeros((len(instants), 15)))
    targets = surface_targets(quantise(raw, packed.lattice_step), packed.surface_limits) + actuator.neutral_offset_rad
    delay = actuator.command_delay_s + 0.5 * actuator.jitter_s
    step = settings.step_s
    switch = np.ceil((instants + delay) / step - 1e-9) * step
    # Several arrivals within one step: the simulator applies the latest.
    switch, last = np.unique(switch[::-1], return_index=True)
    targets = targets[::-1][last]
    start = np.asarray(record.launch[12:15], dtype=float)
    return _first_order_response(t, switch, targets, start, actuator.tau_s)


def _first_order_response(t: np.ndarray, switch: np.ndarray, targets: np.ndarray, start: np.ndarray,
                          tau: np.ndarray) -> np.ndarray:
    """δ(t) of δ̇ = (target - δ) / τ with the target stepping at ``switch`` times, δ = start before the first."""
    at_switch = np.empty_like(targets)
    delta, previous, target = start.copy(), switch[0], start.copy()
    for k, time in enumerate(switch):
        delta = target + (delta - target) * np.exp(-(time - previous) / tau)
        at_switch[k], previous, target = delta, time, targets[k]
    segment = np.searchsorted(switch, t, side="right") - 1
    out = np.tile(start, (len(t), 1))
    live = segment >= 0
    k = segment[live]
    elapsed = (t[live] - switch[k])[:, None]
    out[live] = targets[k] + (at_switch[k] - targets[k]) * np.exp(-elapsed / tau)
    return out


def model_loads(plant: PlantParams, motions: Sequence[MeasuredMotion], settings: Differentiation = Differentiation()
                ) -> list[np.ndarray]:
    """Per throw, the (K, 6) body loads m v̇, I ω̇ the plant predicts at the measured states (still air),
    through the differentiation's acceleration kernel."""
    packed = pack_plant(plant)
    states = []
    for motion in motions:
        delta = realised_surfaces(packed, motion.record, motion.t, settings)
        states.append(np.column_stack([motion.kinematics, delta]))
    if not states:
        return []
    stacked = np.vstack(states)
    rates = state_derivatives(packed, stacked, stacked[:, 12:15], t=np.concatenate([m.t for m in motions]))
    split = np.cumsum([len(s) for s in states])[:-1]
    return [_filtered_loads(plant, motion, r) for motion, r in zip(motions, np.split(rates, split))]


def _filtered_loads(plant: PlantParams, motion: MeasuredMotion, rates: np.ndarray) -> np.ndarray:
    """The model's inertial loads at the measured states, smoothed as the measurement is.

    The CG acceleration is filtered in the arena frame, where the position's second derivative
    is taken, and then turned into body axes with the measured attitude, as the measurement is.
    """
    attitude, velocity, body_rates = motion.kinematics[:, 3:6], motion.kinematics[:, 6:9], motion.kinematics[:, 9:12]
    inertial = rates[:, 6:9] + np.cross(body_rates, velocity)  # v̇_b + ω × v_b: the CG's acceleration, body axes
    arena = smoothed(body_to_arena_vectors(attitude, inertial), motion.kernel)
    angular = smoothed(rates[:, 9:12], motion.kernel)
    return _inertial(plant, np.column_stack([arena_to_body(attitude, arena), angular]))


def equation_errors(plant: PlantParams, motions: Sequence[MeasuredMotion],
                    settings: Differentiation = Differentiation()) -> list[EquationError]:
    """Measured minus predicted body loads of every throw, with each axis' noise level."""
    predicted = model_loads(plant, motions, settings)
    inertia = np.diag(plant.inertia.matrix())
    errors = []
    for motion, model in zip(motions, predicted):
        linear, angular = motion.noise
        noise = np.concatenate([np.full(3, plant.mass_kg * linear), inertia * angular])
        errors.append(EquationError(motion=motion, residual=measured_loads(plant, motion) - model, noise=noise))
    return errors


def equation_rms(errors: Sequence[EquationError]) -> dict[str, float]:
    """RMS of each axis over every valid sample of the throws (N, N m)."""
    if not errors:
        return {axis: float("nan") for axis in AXES}
    stacked = np.vstack([e.residual[e.valid] for e in errors])
    return {axis: float(np.sqrt(np.mean(stacked[:, i] ** 2))) for i, axis in enumerate(AXES)}
