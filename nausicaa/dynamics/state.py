"""The 15-state vector (eq. 6.1) and small helpers on it.

Order, always: [x, y, z, phi, theta, psi, u, v, w, p, q, r, delta_a, delta_e, delta_r] —
arena-frame position (z up, m), Euler angles (rad), body-axis velocity (FRD, m/s),
body rates (rad/s), realised surface deflections (rad).
"""

from __future__ import annotations

import numpy as np

STATE_NAMES = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "delta_a", "delta_e", "delta_r")
X, Y, Z, PHI, THETA, PSI, U, V, W, P, Q, R, DELTA_A, DELTA_E, DELTA_R = range(15)
N_STATES = 15
POSITION = slice(0, 3)
ATTITUDE = slice(3, 6)
VELOCITY = slice(6, 9)
RATES = slice(9, 12)
SURFACES = slice(12, 15)
LATERAL = (Y, PHI, PSI, V, P, R, DELTA_A, DELTA_R)  # zero in a symmetric flight


def state_vector(**values: float) -> np.ndarray:
    """A state from named entries, the rest zero: ``state_vector(x=1.3, z=1.5, u=6.0)``."""
    unknown = sorted(set(values) - set(STATE_NAMES))
    if unknown:
        raise KeyError(f"unknown state names {unknown}; expected some of {', '.join(STATE_NAMES)}")
    x = np.zeros(N_STATES)
    for name, value in values.items():
        x[STATE_NAMES.index(name)] = value
    return x


def specific_energy(states: np.ndarray, gravity: float = 9.81) -> np.ndarray:
    """H = z + |v|² / 2g (m): height plus kinetic energy per unit weight."""
    s = np.asarray(states, dtype=float)
    return s[..., Z] + np.sum(s[..., VELOCITY] ** 2, axis=-1) / (2.0 * gravity)


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Map to [-pi, pi) (eq. B.5)."""
    a = np.asarray(angle, dtype=float)
    return a - 2.0 * np.pi * np.floor((a + np.pi) / (2.0 * np.pi))


def state_difference(x: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """x - reference with the three Euler angle differences wrapped to [-pi, pi)."""
    d = np.asarray(x, dtype=float) - np.asarray(reference, dtype=float)
    d[..., ATTITUDE] = wrap_angle(d[..., ATTITUDE])
    return d


def body_to_arena(attitude: np.ndarray) -> np.ndarray:
    """C_wb of eq. B.10 for Euler angles (..., 3): body FRD vectors -> the z-down arena axes.

    An arena-frame (z-up) vector a is ``C_wb.T @ (D_Z * a)`` in body axes, with D_Z = (1, 1, -1).
    """
    phi, theta, psi = np.moveaxis(np.asarray(attitude, dtype=float), -1, 0)
    sf, cf, st, ct, sp, cp = np.sin(phi), np.cos(phi), np.sin(theta), np.cos(theta), np.sin(psi), np.cos(psi)
    return np.stack([
        np.stack([ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp], -1),
        np.stack([ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp], -1),
        np.stack([-st, sf * ct, cf * ct], -1),
    ], -2)


D_Z = np.array([1.0, 1.0, -1.0])
