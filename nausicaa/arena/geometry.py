"""Arena geometry (thesis 3.1, 6.1.1, Table F.15). Arena frame: x along the mission, y lateral, z up; metres."""

from __future__ import annotations

from enum import Enum

import numpy as np
from pydantic import BaseModel, ConfigDict


class Box(BaseModel):
    """An axis-aligned box in the arena frame."""

    model_config = ConfigDict(frozen=True)

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]

    def contains(self, points: np.ndarray) -> np.ndarray:
        """points (..., 3) -> bool (...)."""
        p = np.asarray(points, dtype=float)
        return np.all((p >= np.asarray(self.lo)) & (p <= np.asarray(self.hi)), axis=-1)

    def margins(self, points: np.ndarray) -> np.ndarray:
        """Signed distance to each of the six faces, (..., 6): [x-lo, x-hi, y-lo, y-hi, z-lo, z-hi]; positive inside."""
        p = np.asarray(points, dtype=float)
        lo, hi = np.asarray(self.lo), np.asarray(self.hi)
        below, above = p - lo, hi - p
        return np.stack([below[..., 0], above[..., 0], below[..., 1], above[..., 1], below[..., 2], above[..., 2]], axis=-1)


# The hall, the net-protected volume and the controller's flight volume X_safe (eq. 6.2).
HALL = Box(lo=(0.0, 0.0, 0.0), hi=(10.0, 6.2, 5.5))
NET_VOLUME = Box(lo=(0.0, 0.0, 0.0), hi=(8.0, 4.8, 3.5))
SAFE_VOLUME = Box(lo=(1.2, 0.0, 0.4), hi=(6.6, 4.4, 3.5))
EXIT_X = 6.6  # the downstream face of X_safe: crossing it is mission success
LAUNCH_PLANE_X = 1.3  # the launch trigger is interpolated to this plane


class LaunchGate(BaseModel):
    """X_launch of eq. 6.3: bounds on the 12 rigid-body states."""

    model_config = ConfigDict(frozen=True)

    position: Box = Box(lo=(1.2, 1.8, 1.3), hi=(1.4, 2.2, 1.8))
    max_abs_phi_deg: float = 20.0
    theta_range_deg: tuple[float, float] = (-10.0, 20.0)
    max_abs_psi_deg: float = 20.0
    u_range_mps: tuple[float, float] = (4.0, 8.0)
    max_abs_v_mps: float = 1.5
    max_abs_w_mps: float = 0.9
    max_abs_pq_radps: float = 1.2
    max_abs_r_radps: float = 1.8

    def violations(self, state: np.ndarray) -> list[str]:
        """Names of the bounds a 15- (or 12-) state vector breaks; empty when inside the gate."""
        x = np.asarray(state, dtype=float)
        phi, theta, psi = np.degrees(x[3:6])
        u, v, w, p, q, r = x[6:12]
        checks = {
            "position": bool(self.position.contains(x[:3])),
            "phi": abs(phi) <= self.max_abs_phi_deg,
            "theta": self.theta_range_deg[0] <= theta <= self.theta_range_deg[1],
            "psi": abs(psi) <= self.max_abs_psi_deg,
            "u": self.u_range_mps[0] <= u <= self.u_range_mps[1],
            "v": abs(v) <= self.max_abs_v_mps,
            "w": abs(w) <= self.max_abs_w_mps,
            "p": abs(p) <= self.max_abs_pq_radps,
            "q": abs(q) <= self.max_abs_pq_radps,
            "r": abs(r) <= self.max_abs_r_radps,
        }
        return [name for name, ok in checks.items() if not (ok and np.isfinite(x[:12]).all())]

    def contains(self, state: np.ndarray) -> bool:
        return not self.violations(state)


LAUNCH_GATE = LaunchGate()


class Outcome(str, Enum):
    """How a flight segment ends (DESIGN.md section 5)."""

    EXIT = "exit"  # reached the exit face: success
    FLOOR = "floor"
    CEILING = "ceiling"
    WALL = "wall"
    NO_VIABLE_PRIMITIVE = "no_viable_primitive"
    TRACKING_LOSS = "tracking_loss"
    RUNTIME_LIMIT = "runtime_limit"
    NUMERICAL_FAILURE = "numerical_failure"
    IN_FLIGHT = "in_flight"  # horizon reached without an event


# Fan layouts, arena frame (Table F.15).
SINGLE_FAN_LAYOUT = ((4.2, 2.4),)
FOUR_FAN_LAYOUT = ((3.0, 3.6), (5.4, 3.6), (3.0, 1.2), (5.4, 1.2))


def random_fan_layout(n_fans: int, rng: np.random.Generator, min_spacing_m: float = 0.5,
                      extent: tuple[float, float] = (8.0, 4.8), max_tries: int = 10_000) -> np.ndarray:
    """Fan centres uniform over [0, 8] x [0, 4.8] m, at least `min_spacing_m` apart (rejection sampling)."""
    centres: list[np.ndarray] = []
    for _ in range(max_tries):
        candidate = rng.uniform((0.0, 0.0), extent)
        if all(np.hypot(*(candidate - c)) >= min_spacing_m for c in centres):
            centres.append(candidate)
            if len(centres) == n_fans:
                return np.array(centres)
    raise ValueError(f"could not place {n_fans} fans {min_spacing_m} m apart in {extent} after {max_tries} tries")
