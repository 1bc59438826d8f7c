"""Twin launches with known truth, and the thesis lab's real calibration launches."""

from __future__ import annotations

import pytest

from nausicaa.flight.records import ThrowRecord, read_throws
from nausicaa.twin.airframe import thesis_glider
from nausicaa.twin.glider import TruthGlider
from nausicaa.twin.launches import ThrowCampaign, fly_campaign
from sysid_support import PLANTED


@pytest.fixture(scope="session")
def real_calibration_records(thesis_data) -> list:
    return [r for r in read_throws(thesis_data / "cal") if isinstance(r, ThrowRecord)]


@pytest.fixture(scope="session")
def twin_records() -> list[ThrowRecord]:
    blocks = {
        "n30": {"axis": "neutral", "throws": 20},
        "pr30": {"axis": "rudder", "amplitudes": [-0.4, 0.4], "throws": 8},
    }
    campaign = ThrowCampaign.exact(blocks=blocks, glider=TruthGlider(effects=PLANTED))
    return [r for r in fly_campaign(campaign, seed=3) if isinstance(r, ThrowRecord)]


@pytest.fixture(scope="session")
def prior_plant():
    return thesis_glider()
