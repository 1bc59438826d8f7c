"""dvc.yaml is generated from pipeline.yaml, and `dvc repro` runs the DAG in a fresh clone."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from cli.main import app
from nausicaa.core.artefact import load_artefact
from nausicaa.core.dvc import drift, render_dvc_yaml, sync
from nausicaa.core.pipeline import Pipeline

REPO = Path(__file__).resolve().parents[2]
cli = CliRunner()


def test_the_committed_dvc_yaml_equals_the_regenerated_one():
    assert drift(Pipeline(REPO)) is None, "run `nausicaa pipeline sync` and commit dvc.yaml"


def test_dvc_stages_depend_on_params_inputs_and_source_and_output_the_artefact_folder(project):
    sync(Pipeline(project))
    text = (project / "dvc.yaml").read_text()
    assert "cmd: nausicaa run double" in text
    for dep in ("params/double.yaml", "artefacts/source", "toy_tasks.py"):
        assert f"- {dep}" in text
    assert "- artefacts/double" in text
    assert "future" in text.splitlines()[1]  # named as declared-but-not-implemented, left out of the stages


def test_pipeline_check_fails_when_dvc_yaml_has_drifted(project):
    sync(Pipeline(project))
    assert cli.invoke(app, ["pipeline", "check"]).exit_code == 0
    (project / "params/extra.yaml").write_text("label: y\n")
    pipeline_text = (project / "pipeline.yaml").read_text()
    (project / "pipeline.yaml").write_text(pipeline_text.replace("params/independent.yaml", "params/extra.yaml"))
    result = cli.invoke(app, ["pipeline", "check"])
    assert result.exit_code == 1 and "differs" in result.output
    assert render_dvc_yaml(Pipeline(project)) != (project / "dvc.yaml").read_text()


def git(cwd: Path, *args: str) -> None:
    subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True)


@pytest.mark.skipif(shutil.which("git") is None, reason="git not installed")
def test_dvc_repro_runs_the_pipeline_in_a_fresh_clone(project, tmp_path, monkeypatch):
    bin_dir = Path(sys.executable).parent
    env = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}", "DVC_NO_ANALYTICS": "1"}
    env.pop("NAUSICAA_PROJECT", None)
    monkeypatch.delenv("NAUSICAA_PROJECT")
    sync(Pipeline(project))
    git(project, "init", "-q")
    subprocess.run([str(bin_dir / "dvc"), "init", "-q"], cwd=project, check=True, env=env)
    git(project, "add", "-A")
    git(project, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "toy pipeline")
    clone = tmp_path / "clone"
    git(tmp_path, "clone", "-q", str(project), str(clone))
    result = subprocess.run([str(bin_dir / "dvc"), "repro"], cwd=clone, env=env, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    total = load_artefact(clone / "artefacts/total")
    assert total.metrics == {"total": 2 * sum(range(4))}
    assert (clone / "dvc.lock").exists()
