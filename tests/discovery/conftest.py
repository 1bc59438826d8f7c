"""Fixtures of the discovery tests: the prior plant as the 'calibrated' one, and the thesis lab's throws."""

from __future__ import annotations

import pytest

from nausicaa.flight.records import ThrowRecord, read_throws
from nausicaa.twin.airframe import thesis_glider
from discovery_support import thesis_data


@pytest.fixture(scope="session")
def plant():
    """The twin's prior plant (Appendix F): the twin flies exactly it, plus whatever a test plants."""
    return thesis_glider()


@pytest.fixture(scope="session")
def thesis_calibration_throws() -> list[ThrowRecord]:
    folder = thesis_data() / "cal"
    if not folder.is_dir():
        pytest.skip(f"thesis data not found at {folder} (set NAUSICAA_THESIS_DATA)")
    return [r for r in read_throws(folder) if isinstance(r, ThrowRecord)]
