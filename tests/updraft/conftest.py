"""Shared fixtures of the updraft tests: the thesis' real grids and one run of the whole stage on them."""

from __future__ import annotations

import csv
import os
from pathlib import Path

import pytest

import yaml
from updraft_helpers import project

from nausicaa.core.artefact import load_artefact
from nausicaa.core.pipeline import Pipeline
from nausicaa.core.runner import Runner
from nausicaa.updraft.measurements import Measurements, read_thesis_updraft
from nausicaa.updraft.surrogates import SurrogateSet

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
def thesis_stage(tmp_path_factory, thesis_updraft_dir):
    """The whole stage, search included, with params/updraft.yaml on the thesis grids (~2 min on 2 idle cores).

    Returns (metrics of the manifest, surrogates.json, search.csv rows).
    """
    root = project(tmp_path_factory.mktemp("updraft-thesis"), thesis_updraft_dir,
                   yaml.safe_load((REPO_ROOT / "params" / "updraft.yaml").read_text()))
    manifest = Runner(Pipeline(root)).run("updraft", log=lambda line: None)
    artefact = load_artefact(root / "artefacts" / "updraft")
    search = list(csv.DictReader(artefact.file("search.csv").open()))
    return manifest.metrics, artefact.json("surrogates.json", SurrogateSet), search
