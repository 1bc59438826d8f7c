"""The replay objective of eq. 6.18 as a least-squares residual, batched over candidate parameter vectors.

J(theta) = sum_s (T_s / tau) mean_k ||y_sk^flight - y_sk^sim(theta)||²_Q + ||theta - theta_0||²_R

A record of duration T_s counts as T_s / tau independent samples (tau: the replay
error's correlation time, ReplayWeights.correlation_time_s), not as its ~200 frames
per second, which are far from independent. R = diag(1 / prior_sd²) is the prior that
keeps what the data cannot see near where it started.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.optimize import least_squares

from nausicaa.dynamics.plant import PlantParams
from nausicaa.dynamics.wind import WindField
from nausicaa.flight.records import ThrowRecord
from nausicaa.sysid.metrics import ReplayWeights, weighted_errors
from nausicaa.sysid.parameters import CalibrationParameter, apply, read_values
from nausicaa.sysid.replay import LATERAL, Replay, replay


class ReplayObjective:
    def __init__(self, records: Sequence[ThrowRecord], base: PlantParams, parameters: Sequence[CalibrationParameter],
                 weights: ReplayWeights = ReplayWeights(), wind: WindField | None = None,
                 lateral_weights: np.ndarray | None = None, channels: Sequence[int] = tuple(range(6))):
        self.records = list(records)
        self.channels = list(channels)
        self.lateral_weights = np.ones(len(self.records)) if lateral_weights is None else np.asarray(lateral_weights)
        self.base = base
        self.parameters = list(parameters)
        self.weights = weights
        self.wind = wind
        self.prior = read_values(base, self.parameters)
        self.sd = np.array([p.prior_sd for p in self.parameters])
        self.evaluations = 0

    def plants(self, thetas: np.ndarray) -> list[PlantParams]:
        return [apply(self.base, self.parameters, theta) for theta in np.atleast_2d(thetas)]

    def replays(self, thetas: np.ndarray) -> list[list[Replay]]:
        """Replays of every record for every candidate, in one batch: [candidate][record]."""
        plants = self.plants(thetas)
        n = len(self.records)
        flown = replay(self.records * len(plants), [plant for plant in plants for _ in range(n)], self.wind)
        self.evaluations += len(plants)
        return [flown[i * n : (i + 1) * n] for i in range(len(plants))]

    def data_residuals(self, replays: Sequence[Replay]) -> np.ndarray:
        rows = []
        for replay_, lateral_weight in zip(replays, self.lateral_weights):
            channel_weight = np.ones(6)
            channel_weight[list(LATERAL)] = np.sqrt(lateral_weight)
            evidence = max(replay_.record.duration_s, self.weights.correlation_time_s) / self.weights.correlation_time_s
            scale = channel_weight * np.sqrt(evidence / len(replay_.record.t_s))
            rows.append((weighted_errors(replay_, self.weights) * scale)[:, self.channels].ravel())
        return np.concatenate(rows)

    def residuals_many(self, thetas: np.ndarray) -> np.ndarray:
        thetas = np.atleast_2d(thetas)
        rows = [
            np.concatenate([self.data_residuals(flown), (theta - self.prior) / self.sd])
            for theta, flown in zip(thetas, self.replays(thetas))
        ]
        return np.stack(rows)

    def residuals(self, theta: np.ndarray) -> np.ndarray:
        return self.residuals_many(theta)[0]

    def jacobian(self, theta: np.ndarray, relative_step: float = 0.01) -> np.ndarray:
        """Forward differences, every perturbed candidate in the same batch as the base point."""
        steps = relative_step * self.sd
        thetas = np.vstack([theta, theta + np.diag(steps)])
        rows = self.residuals_many(thetas)
        return ((rows[1:] - rows[0]) / steps[:, None]).T

    def fit(self, max_evaluations: int = 30) -> tuple[np.ndarray, bool]:
        """Regularised least squares from the prior; returns (theta, converged)."""
        if not self.parameters:
            return self.prior.copy(), True
        lower = np.array([p.lower for p in self.parameters])
        upper = np.array([p.upper for p in self.parameters])
        start = np.clip(self.prior, lower + 1e-12 * self.sd, upper - 1e-12 * self.sd)
        solution = least_squares(self.residuals, start, jac=self.jacobian, bounds=(lower, upper), x_scale=self.sd,
                                 method="trf", max_nfev=max_evaluations, xtol=1e-4, ftol=1e-5)
        return solution.x, bool(solution.success)
