"""From controller output to surface targets and servo packets (thesis App. B.3.1, B.3.3).

- :func:`quantise`: saturate to [-1, 1] and round to the 0.2 command lattice (eq. B.16);
- :func:`surface_targets`: executable aggregate command -> surface deflection targets in
  radians with the asymmetric measured limits (eq. B.25);
- :func:`servo_commands` and :func:`packet_codes`: the four receiver channels
  [aileron R, aileron L, rudder, elevator] with installation signs (eqs. B.17–B.18) and
  their 16-bit packet values (eq. B.19); :func:`decode_packet_codes` inverts them.

All functions are vectorised over leading axes: commands are (..., 3) in the order
[aileron, elevator, rudder].
"""

from __future__ import annotations

import numpy as np

# Eq. B.17: aggregate [a, e, r] -> physical surfaces in receiver channel order [aR, aL, r, e].
CHANNEL_MIXING = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]])
# Eq. B.18: servo installation signs per channel.
SERVO_SIGNS = np.array([-1.0, 1.0, 1.0, -1.0])
PACKET_FULL_SCALE = 2**16 - 1
CHANNELS = ("aileron_right", "aileron_left", "rudder", "elevator")


def quantise(command: np.ndarray, step: float | np.ndarray = 0.2) -> np.ndarray:
    """Q_step(sat(u)): clip to [-1, 1], round to the nearest multiple of ``step`` (step 0 = no rounding).

    ``step`` may be an array broadcasting against the leading axes (one lattice per rollout).
    """
    u = np.clip(np.asarray(command, dtype=float), -1.0, 1.0)
    step = np.asarray(step, dtype=float)
    if step.ndim:
        step = step[..., None]
    safe = np.where(step > 0.0, step, 1.0)
    rounded = safe * np.round(u / safe)
    # Rounding to a lattice can overshoot +/-1 only when 1 is not a multiple of the step.
    return np.where(step > 0.0, np.clip(rounded, -1.0, 1.0), u)


def surface_targets(nu: np.ndarray, limits_rad: np.ndarray) -> np.ndarray:
    """R_delta(nu) of eq. B.25: piecewise-linear map with the deflection at +1 and at -1 per axis.

    ``limits_rad`` is (3, 2) or (..., 3, 2): [deflection at +1, deflection at -1].
    """
    nu = np.asarray(nu, dtype=float)
    limits = np.asarray(limits_rad, dtype=float)
    positive, negative = limits[..., 0], limits[..., 1]
    return np.where(nu >= 0.0, nu * positive, -nu * negative)


def surface_target_slopes(nu: np.ndarray, limits_rad: np.ndarray) -> np.ndarray:
    """d R_delta / d nu; at nu = 0 exactly, the mean of the two one-sided slopes."""
    nu = np.asarray(nu, dtype=float)
    limits = np.asarray(limits_rad, dtype=float)
    positive, negative = limits[..., 0], -limits[..., 1]
    return np.where(nu > 0.0, positive, np.where(nu < 0.0, negative, 0.5 * (positive + negative)))


def servo_commands(nu: np.ndarray) -> np.ndarray:
    """(..., 3) aggregate -> (..., 4) normalised servo commands [aR, aL, r, e] with installation signs."""
    return SERVO_SIGNS * (np.asarray(nu, dtype=float) @ CHANNEL_MIXING.T)


def packet_codes(servo: np.ndarray) -> np.ndarray:
    """(..., 4) servo commands in [-1, 1] -> 16-bit packet values (eq. B.19)."""
    s = np.clip(np.asarray(servo, dtype=float), -1.0, 1.0)
    return np.round((s + 1.0) / 2.0 * PACKET_FULL_SCALE).astype(np.uint16)


def decode_packet_codes(codes: np.ndarray) -> np.ndarray:
    """(..., 4) packet values -> the aggregate command (..., 3) they encode (least squares over channels)."""
    servo = np.asarray(codes, dtype=float) / PACKET_FULL_SCALE * 2.0 - 1.0
    physical = servo * SERVO_SIGNS
    return physical @ np.linalg.pinv(CHANNEL_MIXING).T
