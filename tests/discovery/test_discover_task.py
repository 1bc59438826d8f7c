"""Stage `discover` through the pipeline runner: sysid's plant and split in, declared outputs and metrics out."""

from __future__ import annotations

import shutil

import pytest
import yaml

from nausicaa.core.artefact import load_artefact
from nausicaa.core.pipeline import Pipeline
from nausicaa.core.runner import Runner
from nausicaa.discovery.task import Discover, DiscoveryReport
from nausicaa.sysid.task import SysidParams
from discovery_support import REPO

STAGES = ("airframe", "throws", "sysid", "discover")
METRICS = {"found", "coefficients", "heldout_replay_error_before", "heldout_replay_error_after",
           "equation_rms_before", "equation_rms_after"}


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    root = tmp_path_factory.mktemp("discover-stage")
    stages = yaml.safe_load((REPO / "pipeline.yaml").read_text())["stages"]
    (root / "pipeline.yaml").write_text(yaml.safe_dump({"stages": {name: stages[name] for name in STAGES}}))
    (root / "params").mkdir()
    for name in STAGES:
        shutil.copy(REPO / "params" / f"{name}.yaml", root / "params" / f"{name}.yaml")
    manifest = Runner(Pipeline(root), profile="smoke").run("discover", log=lambda line: None)
    return root, manifest


def test_pipeline_declares_the_outputs_the_task_writes():
    spec = yaml.safe_load((REPO / "pipeline.yaml").read_text())["stages"]["discover"]
    assert spec["outputs"] == [output.name for output in Discover.outputs]
    assert spec["inputs"] == {"sysid": "sysid", "throws": "throws"}


def test_the_stage_reports_the_issue_metrics_with_errors_before_and_after(built):
    _, manifest = built
    metrics = manifest.metrics
    print("\nmetrics:", {k: metrics[k] for k in ("found", "heldout_replay_error_before", "heldout_replay_error_after")})
    assert METRICS <= set(metrics)
    assert set(metrics["equation_rms_before"]) == set(metrics["equation_rms_after"]) == {"X", "Y", "Z", "L", "M", "N"}
    for name in metrics["found"]:
        interval = metrics["coefficients"][name]
        assert interval["low"] <= interval["value"] <= interval["high"]
    assert metrics["heldout_replay_error_before"] > 0


def test_every_output_is_written_and_adopt_yaml_is_a_valid_sysid_params_patch(built):
    root, _ = built
    artefact = load_artefact(root / "artefacts" / "discover")
    report = artefact.json("effects.json", DiscoveryReport)
    patch = yaml.safe_load(artefact.file("adopt.yaml").read_text())
    adopted = SysidParams.model_validate(patch).plant["effects"]
    assert [e["name"] for e in adopted] == [f.effect["name"] for f in report.found]
    assert len(report.candidates) == report.settings["candidates"]
    assert artefact.file("residuals.csv").read_text().startswith("id,split,t_s,X_before")
    html = Discover.report_html(artefact)
    assert "Candidate effects" in html and "Table F.8" in html
    sysid = load_artefact(root / "artefacts" / "sysid").json("calibration.json")
    assert set(report.heldout) <= set(sysid["heldout"] + sysid["pulse_heldout"])
