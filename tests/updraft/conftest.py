"""Shared fixtures of the updraft tests: the thesis' real grids, synthetic surveys, one shared fit."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from updraft_helpers import THESIS_SETTINGS

from nausicaa.updraft.fit import fit_layouts, pool_map
from nausicaa.updraft.measurements import Measurements, read_thesis_updraft

REPO_ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def thesis_updraft_dir() -> Path:
    """The thesis updraft folder (NAUSICAA_THESIS_DATA/updraft, default ../shared/data/thesis); skip when absent."""
    root = Path(os.environ.get("NAUSICAA_THESIS_DATA", REPO_ROOT / ".." / "shared" / "data" / "thesis")).resolve()
    folder = root / "updraft"
    if not folder.is_dir():
        pytest.skip(f"thesis updraft data not found at {folder} (set NAUSICAA_THESIS_DATA)")
    return folder


@pytest.fixture(scope="session")
def thesis_measurements(thesis_updraft_dir) -> Measurements:
    return read_thesis_updraft(thesis_updraft_dir)


@pytest.fixture(scope="session")
def thesis_fits(thesis_measurements):
    """Both thesis layouts fitted once, each with the thesis' own choices (see updraft_helpers)."""
    fits = {}
    for layout, config in THESIS_SETTINGS.items():
        fits.update(fit_layouts(thesis_measurements.for_layout(layout), config, pool_map(2)))
    return fits
