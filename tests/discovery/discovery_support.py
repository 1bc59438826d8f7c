"""Shared helpers of the discovery tests (a uniquely named module: every test folder has its own conftest)."""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

from nausicaa.flight.records import ThrowRecord
from nausicaa.sysid.split import stratified_split
from nausicaa.twin.glider import TruthGlider
from nausicaa.twin.instruments import Vicon
from nausicaa.twin.launches import ThrowCampaign, fly_campaign

REPO = Path(__file__).resolve().parents[2]


def blocks(per_block: int) -> dict:
    """The lab's four blocks (neutral, aileron, elevator, rudder pulses) with `per_block` launches each."""
    return {
        "n30": {"axis": "neutral", "throws": per_block},
        "pa30": {"axis": "aileron", "amplitudes": [-0.8, -0.4, -0.2, 0.2, 0.4, 0.8], "throws": per_block},
        "pe30": {"axis": "elevator", "amplitudes": [-0.4, -0.2, 0.2, 0.4], "throws": per_block},
        "pr30": {"axis": "rudder", "amplitudes": [-0.6, -0.4, 0.4, 0.6], "throws": per_block},
    }


@lru_cache(maxsize=16)
def _campaign(effects: tuple, seed: int, per_block: int, ideal_vicon: bool) -> tuple[ThrowRecord, ...]:
    vicon = Vicon.ideal() if ideal_vicon else Vicon()
    campaign = ThrowCampaign.exact(blocks=blocks(per_block), glider=TruthGlider(effects=dict(effects)), vicon=vicon)
    return tuple(r for r in fly_campaign(campaign, seed=seed) if isinstance(r, ThrowRecord))


def twin_throws(effects: dict, seed: int = 0, per_block: int = 12, ideal_vicon: bool = False) -> list[ThrowRecord]:
    """Launches of the plant itself plus the planted truth effects, ideal command chain, the twin's Vicon.

    The default Vicon is the twin's realistic one (noise, latency, dropped frames, the lab's
    filtered estimator): the noise is what makes the significance test mean something.
    """
    return list(_campaign(tuple(sorted(effects.items())), seed, per_block, ideal_vicon))


def split(records: list[ThrowRecord], seed: int = 606) -> tuple[list[ThrowRecord], list[ThrowRecord]]:
    """Train / held-out, 40 % of every case held out (sysid's stratified split)."""
    train, heldout = stratified_split([r.case for r in records], 0.4, seed)
    return [records[i] for i in train], [records[i] for i in heldout]


# The virtual arena's truth effect -> (the candidate that names it, its coefficient for a truth value v).
TRUTH_TO_CANDIDATE = {
    "aileron_neutral_offset": ("aileron_neutral_offset", lambda v: v),
    "elevator_neutral_offset": ("elevator_neutral_offset", lambda v: v),
    "rudder_neutral_offset": ("rudder_neutral_offset", lambda v: v),
    "rudder_effectiveness_scale": ("rudder_effectiveness_scale", lambda v: v - 1.0),
    "extra_command_delay": ("extra_command_delay", lambda v: v),
    "extra_drag": ("CD_bias", lambda v: v),
    "pitch_moment_bias": ("Cm_bias", lambda v: v),
    "cn_beta_error": ("Cn_beta", lambda v: v),
    "cl_beta_error": ("Cl_beta", lambda v: v),
    "cl_p_error": ("Cl_p_hat", lambda v: v),
    "cn_r_error": ("Cn_r_hat", lambda v: v),
    "ground_effect": ("ground_effect", lambda v: v),
}


def expected(planted: dict) -> dict[str, float]:
    """Candidate name -> the coefficient discovery should find for the planted truth."""
    return {TRUTH_TO_CANDIDATE[name][0]: TRUTH_TO_CANDIDATE[name][1](value) for name, value in planted.items()}


def thesis_data() -> Path:
    return Path(os.environ.get("NAUSICAA_THESIS_DATA", REPO.parent / "shared" / "data" / "thesis")).resolve()
