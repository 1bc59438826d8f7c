"""Shared fixtures for the virtual arena tests: where the thesis' measured data lives."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def thesis_data() -> Path:
    """The thesis lab data folder (NAUSICAA_THESIS_DATA, default ../shared/data/thesis); skip when absent."""
    folder = Path(os.environ.get("NAUSICAA_THESIS_DATA", REPO_ROOT / ".." / "shared" / "data" / "thesis")).resolve()
    if not folder.is_dir():
        pytest.skip(f"thesis data not found at {folder} (set NAUSICAA_THESIS_DATA)")
    return folder
