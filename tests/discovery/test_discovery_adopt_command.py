"""`nausicaa discover adopt` turns the found effects into a params change that makes sysid stale."""

from __future__ import annotations

import shutil
from pathlib import Path

import yaml
from typer.testing import CliRunner

from cli.main import app
from nausicaa.core.artefact import ArtefactWriter, Manifest

REPO = Path(__file__).resolve().parents[2]
cli = CliRunner()


def fake_discover_artefact(root: Path, effects: list[dict]) -> None:
    with ArtefactWriter(root / "artefacts" / "discover") as writer:
        (writer.tmp / "adopt.yaml").write_text(yaml.safe_dump({"plant": {"effects": effects}}))
        writer.seal(Manifest(stage="discover", task="nausicaa.discovery.task:Discover", profile="smoke",
                             params_sha256="sha256:0", code_sha256="sha256:0", inputs={}, files={}))


def test_adopting_writes_the_found_effects_into_the_sysid_params(tmp_path, monkeypatch):
    root = tmp_path / "project"
    (root / "params").mkdir(parents=True)
    shutil.copy(REPO / "pipeline.yaml", root / "pipeline.yaml")
    shutil.copy(REPO / "params" / "sysid.yaml", root / "params" / "sysid.yaml")
    monkeypatch.setenv("NAUSICAA_PROJECT", str(root))
    fake_discover_artefact(root, [{"name": "aileron_neutral_offset", "value": 0.026}])
    result = cli.invoke(app, ["discover", "adopt"])
    assert result.exit_code == 0, result.output
    params = yaml.safe_load((root / "params" / "sysid.yaml").read_text())
    assert params["plant"]["effects"] == [{"name": "aileron_neutral_offset", "value": 0.026}]
    assert params["calibration"]["seed"] == 606  # the rest of the file is kept


def test_adopting_when_nothing_was_found_says_so(tmp_path, monkeypatch):
    root = tmp_path / "project"
    root.mkdir()
    shutil.copy(REPO / "pipeline.yaml", root / "pipeline.yaml")
    monkeypatch.setenv("NAUSICAA_PROJECT", str(root))
    fake_discover_artefact(root, [])
    result = cli.invoke(app, ["discover", "adopt"])
    assert result.exit_code == 2 and "found no effect to adopt" in result.output
