"""`nausicaa replay` replays every real throw folder and prints its divergence."""

from __future__ import annotations

import shutil

import pytest
from typer.testing import CliRunner

from cli.main import app
from nausicaa.flight.records import find_throw_folders

from sysid_support import REPO, thesis_data

cli = CliRunner()


@pytest.fixture
def replay_project(tmp_path, monkeypatch, prior_plant):
    root = tmp_path / "project"
    root.mkdir()
    shutil.copy(REPO / "pipeline.yaml", root / "pipeline.yaml")
    monkeypatch.setenv("NAUSICAA_PROJECT", str(root))
    plant = tmp_path / "plant.json"
    plant.write_text(prior_plant.model_dump_json())
    return root, plant


def flight_folders():
    folder = thesis_data() / "flights"
    return find_throw_folders(folder) if folder.is_dir() else []


@pytest.mark.thesis_data
@pytest.mark.skipif(not flight_folders(), reason="thesis flight data not found (set NAUSICAA_THESIS_DATA)")
@pytest.mark.parametrize("folder", flight_folders(), ids=lambda p: "/".join(p.parts[-3:]))
def test_replay_works_on_every_real_flight_throw(replay_project, folder):
    root, plant = replay_project
    result = cli.invoke(app, ["replay", str(folder), "--plant", str(plant), "--output", str(root / "out")])
    assert result.exit_code == 0, result.output
    assert "energy height" in result.output and "pitch" in result.output
    assert len(list((root / "out").glob("*.png"))) == 1


def test_replay_of_a_missing_throw_is_a_clear_error(replay_project, tmp_path):
    root, plant = replay_project
    result = cli.invoke(app, ["replay", str(tmp_path / "nowhere"), "--plant", str(plant)])
    assert result.exit_code == 2 and "no such MCAP file or throw folder" in result.output


def test_replay_without_any_plant_says_what_to_run(replay_project, tmp_path):
    root, _ = replay_project
    folder = tmp_path / "throw"
    record = flight_folders()[0] if flight_folders() else None
    if record is None:
        pytest.skip("thesis flight data not found")
    result = cli.invoke(app, ["replay", str(record)])
    assert result.exit_code == 2 and "nausicaa run sysid" in result.output
