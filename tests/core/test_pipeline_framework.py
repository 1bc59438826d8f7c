"""The pipeline kernel: staleness, content addressing, integrity, bad input, interruption."""

from __future__ import annotations

import json
import shutil

import pytest
from typer.testing import CliRunner

from cli.main import app
from nausicaa.core.artefact import load_artefact, read_manifest
from nausicaa.core.errors import ArtefactError, ParamsError, StageNotImplemented
from nausicaa.core.pipeline import Pipeline
from nausicaa.core.runner import Runner

cli = CliRunner()


def quiet(_line: str) -> None:
    pass


def runner_for(root, profile="thesis") -> Runner:
    return Runner(Pipeline(root), profile=profile)


def build(root, *stages, profile="thesis"):
    runner = runner_for(root, profile)
    for stage in stages:
        runner.run(stage, log=quiet)
    return runner


def states(root, profile="thesis") -> dict[str, str]:
    return {name: status.state for name, status in runner_for(root, profile).status().items()}


def test_changing_one_params_field_marks_exactly_that_stage_and_its_downstream_stale(project):
    build(project, "total", "independent", "interrupted")
    assert {s for s, state in states(project).items() if state == "stale"} == set()
    (project / "params/double.yaml").write_text("factor: 3\n")
    status = runner_for(project).status()
    stale = {name for name, st in status.items() if st.state == "stale"}
    assert stale == {"double", "total"}
    assert "params changed" in status["double"].reasons
    assert any("input doubled (double) is stale" in r for r in status["total"].reasons)


def test_a_rerun_rebuilds_only_the_stale_stages(project):
    build(project, "total", "independent", "interrupted")
    before = {name: read_manifest(project / "artefacts" / name).created_utc for name in ("source", "independent")}
    ids_before = {n: read_manifest(project / "artefacts" / n).id for n in ("source", "double", "total")}
    (project / "params/double.yaml").write_text("factor: 5\n")
    lines: list[str] = []
    runner_for(project).run_all(log=lines.append)
    ran = {line.split(":")[0] for line in lines if ": running " in line}
    assert ran == {"double", "total"}
    assert any("source: skipped, up to date" in line for line in lines)
    assert read_manifest(project / "artefacts/source").id == ids_before["source"]
    assert read_manifest(project / "artefacts/total").id != ids_before["total"]
    assert read_manifest(project / "artefacts/independent").created_utc == before["independent"]
    assert json.loads((project / "artefacts/total/total.json").read_text())["total"] == 5 * sum(range(4))


def test_force_reruns_an_up_to_date_stage(project):
    build(project, "source")
    lines: list[str] = []
    runner_for(project).run("source", force=True, log=lines.append)
    assert any("source: running" in line for line in lines)


def test_the_same_inputs_in_another_directory_give_the_same_artefact_id(project, another_project):
    build(project, "total")
    other = another_project
    build(other, "total")
    for stage in ("source", "double", "total"):
        assert read_manifest(project / "artefacts" / stage).id == read_manifest(other / "artefacts" / stage).id


def test_a_flipped_byte_in_an_artefact_file_is_caught_on_load(project):
    build(project, "source")
    target = project / "artefacts/source/big.bin"
    data = bytearray(target.read_bytes())
    data[1000] ^= 0x01
    target.write_bytes(bytes(data))
    with pytest.raises(ArtefactError, match="big.bin"):
        load_artefact(project / "artefacts/source")


def test_a_rerun_rebuilds_a_corrupted_artefact_instead_of_skipping_it(project):
    build(project, "source")
    (project / "artefacts/source/counts.json").write_text('{"values": [9]}')
    lines: list[str] = []
    runner_for(project).run("source", log=lines.append)
    assert any("fails verification, rebuilding" in line for line in lines)
    load_artefact(project / "artefacts/source")


def test_a_declared_but_unimplemented_stage_fails_with_exit_code_3(project):
    with pytest.raises(StageNotImplemented, match="stage future is declared but not implemented"):
        runner_for(project).run("future", log=quiet)
    result = cli.invoke(app, ["run", "future"])
    assert result.exit_code == 3
    assert "stage future is declared but not implemented" in result.output


@pytest.mark.parametrize(
    "text, field, expected",
    [
        ("n: many\n", "n", "integer"),
        ("n: 4\nsamples: 10\n", "samples", "unknown field"),
        ("n: 0\n", "n", "greater than or equal to 1"),
    ],
    ids=["wrong type", "unknown key", "out of range"],
)
def test_bad_params_give_one_clear_error_and_leave_the_artefact_untouched(project, text, field, expected):
    build(project, "source")
    manifest_before = (project / "artefacts/source/manifest.json").read_text()
    (project / "params/source.yaml").write_text(text)
    with pytest.raises(ParamsError) as caught:
        runner_for(project).run("source", force=True, log=quiet)
    message = str(caught.value)
    assert "params/source.yaml" in message and field in message and expected in message
    result = cli.invoke(app, ["run", "source", "--force"])
    assert result.exit_code == 2
    assert "Traceback" not in result.output
    assert (project / "artefacts/source/manifest.json").read_text() == manifest_before
    load_artefact(project / "artefacts/source")


def test_an_interrupted_stage_leaves_no_partial_artefact(project):
    build(project, "interrupted")
    manifest_before = (project / "artefacts/interrupted/manifest.json").read_text()
    (project / "params/interrupted.yaml").write_text("interrupt: true\n")
    with pytest.raises(KeyboardInterrupt):
        runner_for(project).run("interrupted", log=quiet)
    leftovers = [p.name for p in (project / "artefacts").iterdir() if p.name.startswith(".")]
    assert leftovers == []
    assert (project / "artefacts/interrupted/manifest.json").read_text() == manifest_before
    shutil.rmtree(project / "artefacts/interrupted")
    result = cli.invoke(app, ["run", "interrupted"])
    assert result.exit_code == 130
    assert not (project / "artefacts/interrupted").exists()


def test_the_profile_is_recorded_so_a_smoke_artefact_never_passes_for_a_thesis_one(project):
    build(project, "source", profile="smoke")
    manifest = read_manifest(project / "artefacts/source")
    assert manifest.profile == "smoke" and manifest.metrics == {"n": 2}
    assert states(project, "smoke")["source"] == "up to date"
    status = runner_for(project, "thesis").status()["source"]
    assert status.state == "stale" and "profile changed" in status.reasons[0]


def test_status_reports_missing_and_unimplemented_stages(project):
    result = cli.invoke(app, ["status"])
    assert result.exit_code == 0
    assert "not implemented" in result.output and "missing" in result.output


def test_show_prints_the_verified_manifest_and_metrics(project):
    build(project, "double")
    result = cli.invoke(app, ["show", "double"])
    assert result.exit_code == 0
    assert '"total": 12' in result.output and "params_sha256" in result.output


def test_run_all_runs_what_exists_and_names_what_is_missing(project):
    result = cli.invoke(app, ["run", "--all"])
    assert result.exit_code == 0, result.output
    assert "not run: future" in result.output
    assert read_manifest(project / "artefacts/total") is not None


def test_a_json_output_that_breaks_its_schema_is_refused(project, monkeypatch):
    import toy_tasks

    def bad_run(self, params, inputs, ctx):
        ctx.write_json("counts.json", {"values": "not a list"})
        ctx.path("big.bin").write_bytes(b"x")
        return {}

    monkeypatch.setattr(toy_tasks.Source, "run", bad_run)
    with pytest.raises(ArtefactError, match="counts.json does not match Counts"):
        runner_for(project).run("source", log=quiet)
    assert read_manifest(project / "artefacts/source") is None


def test_a_stage_reading_lab_data_goes_stale_when_that_data_changes(project, monkeypatch, tmp_path):
    import toy_tasks

    data = tmp_path / "lab"
    data.mkdir()
    (data / "grid.csv").write_text("a,b\n1,2\n")
    monkeypatch.setattr(toy_tasks.Independent, "external_data", classmethod(lambda cls, params, root: {"lab": data}))
    build(project, "independent")
    assert states(project)["independent"] == "up to date"
    (data / "grid.csv").write_text("a,b\n1,3\n")
    status = runner_for(project).status()["independent"]
    assert status.state == "stale" and "data:lab changed" in status.reasons


def test_a_corrupted_manifest_shows_as_stale_and_is_rebuilt(project):
    build(project, "source")
    (project / "artefacts/source/manifest.json").write_text("{not json")
    status = runner_for(project).status()["source"]
    assert status.state == "stale" and "manifest unreadable" in status.reasons[0]
    lines: list[str] = []
    runner_for(project).run("source", log=lines.append)
    assert any("unreadable, rebuilding" in line for line in lines)
    load_artefact(project / "artefacts/source")
