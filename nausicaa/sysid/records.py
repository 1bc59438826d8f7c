"""Which launch records a calibration may use, and what each one excites."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from nausicaa.flight.records import ThrowRecord

AXES = ("aileron", "elevator", "rudder")


class ReplayStartEnvelope(BaseModel):
    """Algorithm F.1 line 4: a record must start cleanly enough to be replayed."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    min_duration_s: float = Field(0.4, gt=0.0)
    max_start_gap_s: float = Field(0.05, ge=0.0, description="first sample at most this long after the gate crossing")
    max_sample_gap_s: float = Field(0.15, gt=0.0, description="longest tolerated gap between processed frames (dropouts)")


@dataclass(frozen=True)
class Rejected:
    id: str
    reason: str


def envelope_rejection(record: ThrowRecord, envelope: ReplayStartEnvelope) -> str | None:
    t = record.t_s
    if len(t) < 3 or record.duration_s < envelope.min_duration_s:
        return f"shorter than {envelope.min_duration_s} s ({record.duration_s:.2f} s)"
    if t[0] > envelope.max_start_gap_s:
        return f"first sample {t[0]:.3f} s after the launch crossing (limit {envelope.max_start_gap_s} s)"
    gap = float(np.max(np.diff(t)))
    if gap > envelope.max_sample_gap_s:
        return f"a {gap * 1000:.0f} ms gap between frames (limit {envelope.max_sample_gap_s * 1000:.0f} ms)"
    if not (np.isfinite(record.states[:, :12]).all() and np.isfinite(record.launch).all()):
        return "non-finite states"
    return None


def screen(records: Sequence[ThrowRecord], envelope: ReplayStartEnvelope) -> tuple[list[ThrowRecord], list[Rejected]]:
    kept, rejected = [], []
    for record in records:
        reason = envelope_rejection(record, envelope)
        if reason is None:
            kept.append(record)
        else:
            rejected.append(Rejected(record.id, reason))
    return kept, rejected


def pulse_axis(record: ThrowRecord) -> str | None:
    """The surface a record commands away from neutral; None for a neutral launch."""
    if len(record.commands) == 0:
        return None
    peak = np.max(np.abs(record.commands), axis=0)
    if peak.max() < 1e-9:
        return None
    return AXES[int(np.argmax(peak))]


def pulse_magnitude(record: ThrowRecord) -> float:
    index = np.argmax(np.max(np.abs(record.commands), axis=0))
    values = record.commands[:, index]
    return float(values[np.argmax(np.abs(values))])


def lateral_confidence(records: Sequence[ThrowRecord], scales=(0.8, 0.6, 0.6)) -> np.ndarray:
    """Weight of each record's lateral channels: launches with large v, p, r say less about lateral derivatives.

    w = exp(-½ Σ (x_j / s_j)²) over (v, p, r) at launch, normalised to mean 1. Ours:
    the thesis computes such a weight (Algorithm F.1 line 4) without giving its form.
    """
    launch = np.stack([r.launch for r in records])[:, [7, 9, 11]]
    weight = np.exp(-0.5 * np.sum((launch / np.asarray(scales)) ** 2, axis=1))
    return weight / weight.mean()
