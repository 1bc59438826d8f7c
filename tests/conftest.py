"""Fixtures every test folder shares: where the thesis lab's measured data lives."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def thesis_data_folder() -> Path:
    """NAUSICAA_THESIS_DATA, default ../shared/data/thesis beside the repository."""
    return Path(os.environ.get("NAUSICAA_THESIS_DATA", REPO / ".." / "shared" / "data" / "thesis")).resolve()


@pytest.fixture(scope="session")
def thesis_data() -> Path:
    """The thesis lab data folder; the test is skipped when it is absent."""
    folder = thesis_data_folder()
    if not folder.is_dir():
        pytest.skip(f"thesis data not found at {folder} (set NAUSICAA_THESIS_DATA)")
    return folder
