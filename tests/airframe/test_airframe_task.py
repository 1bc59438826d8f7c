"""The airframe stage end to end: params in, sealed artefact with the issue's metrics out."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
import yaml

from nausicaa.core.artefact import load_artefact
from nausicaa.core.pipeline import Pipeline
from nausicaa.core.runner import Runner
from nausicaa.airframe.mass import MassProperties
from nausicaa.airframe.task import Airframe
from nausicaa.dynamics import PlantParams, StripTable

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture
def project(tmp_path: Path) -> Path:
    spec = yaml.safe_load((REPO / "pipeline.yaml").read_text())["stages"]["airframe"]
    (tmp_path / "pipeline.yaml").write_text(yaml.safe_dump({"stages": {"airframe": spec}}))
    (tmp_path / "params").mkdir()
    shutil.copy(REPO / "params" / "airframe.yaml", tmp_path / "params" / "airframe.yaml")
    return tmp_path


def test_pipeline_declares_the_outputs_the_task_writes():
    spec = yaml.safe_load((REPO / "pipeline.yaml").read_text())["stages"]["airframe"]
    assert sorted(spec["outputs"]) == sorted(output.name for output in Airframe.outputs)


def test_airframe_stage_writes_mass_properties_strips_and_the_issue_metrics(project):
    manifest = Runner(Pipeline(project), profile="smoke").run("airframe", log=lambda line: None)
    assert set(manifest.metrics) == {"mass_kg", "cg_x_from_le_m", "Ixx", "Iyy", "Izz", "Ixz"}
    assert manifest.metrics["mass_kg"] == pytest.approx(0.148558, abs=1e-9)
    artefact = load_artefact(project / "artefacts" / "airframe")
    mass = artefact.json("mass_properties.json", MassProperties)
    strips = artefact.json("strips.json", StripTable)
    assert len(strips.strips) == 24
    # The artefact is what the simulator loads a plant from.
    plant = PlantParams.from_airframe(artefact.file("mass_properties.json"), artefact.file("strips.json"))
    assert plant.mass_kg == mass.mass_kg and plant.inertia == mass.inertia
    assert "Table E.22" in Airframe.report_html(artefact)


def test_a_second_run_with_the_same_params_is_skipped(project):
    runner = Runner(Pipeline(project), profile="smoke")
    first = runner.run("airframe", log=lambda line: None)
    lines: list[str] = []
    second = runner.run("airframe", log=lines.append)
    assert second.id == first.id and any("skipped" in line for line in lines)
