"""Replay scores and the held-out metrics of Table F.8.

Definitions (the thesis names the metrics, not their formulas; these are ours):

- the comparison time of a record is its last sample at which the replay still flies;
- Δx, Δy: |sim − flight| of x and y at the comparison time;
- altitude loss: z(0) − z(T) of each; its MAE is |loss_sim − loss_flight|;
- sink: altitude loss / T, the mean sink rate over the record;
- roll, pitch, yaw: the time-averaged |wrapped angle error| over the record;
- score: the replay objective of eq. 6.18 without its prior, per record, i.e. the
  mean over samples of the weighted squared error ||e||²_Q, averaged over records;
  longitudinal uses (x, z, θ), lateral (y, φ, ψ).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from nausicaa.sysid.replay import LATERAL, LONGITUDINAL, Replay


class ReplayWeights(BaseModel):
    """Q_y of eq. 6.18 as error scales: an error of one scale costs 1."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    position_m: float = Field(0.1, gt=0.0)
    angle_rad: float = Field(0.1, gt=0.0)
    failure_penalty: float = Field(25.0, gt=0.0, description="squared-error cost of a sample after a numerical failure")
    correlation_time_s: float = Field(
        0.1, gt=0.0,
        description="replay errors decorrelate over about this time: a record is worth duration / this many "
                    "independent samples in eq. 6.18 (every 5 ms frame would drown the prior, one per record "
                    "would let the prior drown the data)",
    )

    def scales(self) -> np.ndarray:
        return np.array([self.position_m] * 3 + [self.angle_rad] * 3)


def weighted_errors(replay: Replay, weights: ReplayWeights) -> np.ndarray:
    """(K, 6) errors divided by their scales; a sample the replay did not reach costs the failure penalty."""
    scaled = replay.errors / weights.scales()
    return np.where(np.isfinite(scaled), scaled, np.sqrt(weights.failure_penalty / 6.0))


def replay_scores(replays: Sequence[Replay], weights: ReplayWeights) -> dict[str, float]:
    if not replays:
        return {"score": float("nan"), "longitudinal": float("nan"), "lateral": float("nan")}
    per_record = np.array([np.mean(weighted_errors(r, weights) ** 2, axis=0) for r in replays])
    longitudinal = float(np.mean(per_record[:, list(LONGITUDINAL)].sum(axis=1)))
    lateral = float(np.mean(per_record[:, list(LATERAL)].sum(axis=1)))
    return {"score": longitudinal + lateral, "longitudinal": longitudinal, "lateral": lateral}


def record_metrics(replay: Replay) -> dict[str, float]:
    """The Table F.8 quantities of one record (see the module docstring)."""
    flying = np.flatnonzero(np.isfinite(replay.states[:, 0]))
    if len(flying) < 2:
        return {key: float("nan") for key in ("dx_m", "dy_m", "alt_loss_m", "sink_mps", "roll_deg", "pitch_deg", "yaw_deg")}
    last = flying[-1]
    sim, flight, t = replay.states, replay.record.states, replay.record.t_s
    duration = max(t[last] - t[0], 1e-6)
    loss_sim, loss_flight = sim[0, 2] - sim[last, 2], flight[0, 2] - flight[last, 2]
    angle_error = np.degrees(np.abs(replay.errors[flying, 3:6])).mean(axis=0)
    return {
        "dx_m": abs(sim[last, 0] - flight[last, 0]),
        "dy_m": abs(sim[last, 1] - flight[last, 1]),
        "alt_loss_m": abs(loss_sim - loss_flight),
        "sink_mps": abs(loss_sim - loss_flight) / duration,
        "roll_deg": angle_error[0],
        "pitch_deg": angle_error[1],
        "yaw_deg": angle_error[2],
    }


def table_f8(replays: Sequence[Replay], weights: ReplayWeights) -> dict[str, float]:
    """Held-out metrics in the form of Table F.8 (MAE over records) with the scores."""
    rows = [record_metrics(r) for r in replays]
    scores = replay_scores(replays, weights)
    table = {
        "heldout_score": scores["score"],
        "longitudinal_score": scores["longitudinal"],
        "lateral_score": scores["lateral"],
    }
    for key, name in [("dx_m", "dx_mae_m"), ("dy_m", "dy_mae_m"), ("alt_loss_m", "alt_loss_mae_m"),
                      ("sink_mps", "sink_mae_mps"), ("roll_deg", "roll_mae_deg"), ("pitch_deg", "pitch_mae_deg"),
                      ("yaw_deg", "yaw_mae_deg")]:
        values = np.array([row[key] for row in rows], dtype=float)
        table[name] = float(np.nanmean(values)) if np.isfinite(values).any() else float("nan")
    return table


# The thesis' accepted calibration on its 14 held-out records (Table F.8).
THESIS_TABLE_F8 = {
    "heldout_score": 9.1195, "longitudinal_score": 6.9168, "lateral_score": 2.2027,
    "dx_mae_m": 0.2988, "dy_mae_m": 0.5866, "alt_loss_mae_m": 0.3260, "sink_mae_mps": 0.2814,
    "roll_mae_deg": 8.1588, "pitch_mae_deg": 3.8974, "yaw_mae_deg": 3.9455,
}
