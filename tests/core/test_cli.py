"""The command line: useful help everywhere, clear errors outside a project."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from cli.main import app

cli = CliRunner()


@pytest.mark.parametrize(
    "command", [[], ["run"], ["status"], ["show"], ["report"], ["pipeline"], ["pipeline", "sync"], ["pipeline", "check"], ["twin"], ["twin", "survey"], ["twin", "throws"], ["replay"], ["discover"], ["discover", "adopt"]]
)
def test_every_command_has_useful_help(command):
    result = cli.invoke(app, [*command, "--help"])
    assert result.exit_code == 0
    assert "Usage" in result.output and len(result.output.splitlines()) > 5


def test_outside_a_project_the_error_says_where_it_looked(tmp_path, monkeypatch):
    monkeypatch.delenv("NAUSICAA_PROJECT", raising=False)
    monkeypatch.chdir(tmp_path)
    result = cli.invoke(app, ["status"])
    assert result.exit_code == 2
    assert "no pipeline.yaml found" in result.output


def test_an_unknown_stage_names_the_declared_ones(project):
    result = cli.invoke(app, ["run", "sizingg"])
    assert result.exit_code == 2
    assert "unknown stage 'sizingg'" in result.output and "source" in result.output


def test_the_report_has_a_section_per_stage_with_its_metrics(project):
    assert cli.invoke(app, ["run", "double"]).exit_code == 0
    result = cli.invoke(app, ["report"])
    assert result.exit_code == 0
    page = (project / "reports/index.html").read_text()
    for stage in ("source", "double", "total", "future"):
        assert f"<h2>{stage}</h2>" in page
    assert "declared, not implemented yet" in page and "no artefact yet" in page
