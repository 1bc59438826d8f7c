"""Shared constants of the sysid tests (a uniquely named module: every test folder has its own conftest)."""

from __future__ import annotations

import os
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]

# Planted truth effects of the twin (nausicaa/twin/glider.py vocabulary).
PLANTED = {"pitch_moment_bias": 0.02, "cn_beta_error": 0.02, "rudder_effectiveness_scale": 0.7}


def thesis_data() -> Path:
    return Path(os.environ.get("NAUSICAA_THESIS_DATA", REPO.parent / "shared" / "data" / "thesis")).resolve()
