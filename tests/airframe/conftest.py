"""Fixtures for the airframe tests: the as-built params file and what the stage computes from it."""

from __future__ import annotations

from pathlib import Path

import pytest

from nausicaa.airframe import mass_properties, strip_table
from nausicaa.airframe.task import AirframeParams
from nausicaa.core.params import load_params

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def airframe_params_path() -> Path:
    return REPO / "params" / "airframe.yaml"


@pytest.fixture(scope="session")
def airframe_params(airframe_params_path) -> AirframeParams:
    return load_params(AirframeParams, airframe_params_path)


@pytest.fixture(scope="session")
def as_built(airframe_params):
    return mass_properties(airframe_params.components)


@pytest.fixture(scope="session")
def strips(airframe_params, as_built):
    return strip_table(airframe_params.surfaces, as_built.cg_build_m)
