"""The `measurements` and `throws` stages: the twin by default, real data from a path."""

from __future__ import annotations

import csv
import textwrap
from pathlib import Path

import pytest

from nausicaa.core import InputError, ParamsError
from nausicaa.core.params import load_params
from nausicaa.core.pipeline import Pipeline
from nausicaa.core.runner import Runner
from nausicaa.core.task import RunContext
from nausicaa.flight.records import ThrowRecord, read_mcap, read_throws, write_mcap
from nausicaa.lab.task import Measurements, MeasurementsParams, Throws, ThrowsParams
from nausicaa.twin.survey import SurveyCase
from nausicaa.updraft.measurements import read_measurements

REPO_ROOT = Path(__file__).resolve().parents[2]
SMALL_TWIN = {"cases": {"single": SurveyCase(fans="single")}}


def run_task(task, params, tmp_path: Path, name: str = "out") -> tuple[dict, Path]:
    out = tmp_path / name
    out.mkdir()
    ctx = RunContext(stage=name, out_dir=out, project_root=tmp_path)
    return task.run(params, {}, ctx), out


def test_the_measurements_stage_surveys_the_twin_by_default(tmp_path):
    metrics, out = run_task(Measurements(), MeasurementsParams(**SMALL_TWIN), tmp_path)
    data = read_measurements(out)
    assert metrics["source"] == "twin" and metrics["grid_rows"] == 1365 == len(data.grid)
    assert metrics["peak_w_mps_single"] == pytest.approx(data.grid.w_mean_mps.max())
    assert len(data.timeseries) == 6 * 7 * 15


def test_the_measurements_stage_reads_a_measurements_folder_unchanged(tmp_path):
    _, first = run_task(Measurements(), MeasurementsParams(**SMALL_TWIN), tmp_path, "first")
    _, again = run_task(Measurements(), MeasurementsParams(source=str(first)), tmp_path, "again")
    for name in ("grid.csv", "timeseries.csv", "layouts.json"):
        assert (again / name).read_bytes() == (first / name).read_bytes()


def test_the_measurements_stage_reads_the_thesis_updraft_folder(thesis_data, tmp_path):
    metrics, out = run_task(Measurements(), MeasurementsParams(source=str(thesis_data / "updraft")), tmp_path)
    assert metrics["grid_rows"] == 2730 and metrics["peak_w_mps_single"] == pytest.approx(5.729)
    assert set(read_measurements(out).layouts) == {"single", "four"}


def test_a_source_path_that_does_not_exist_is_named_in_the_error(tmp_path):
    with pytest.raises(InputError, match="no_such_folder.*does not exist"):
        run_task(Measurements(), MeasurementsParams(source="no_such_folder"), tmp_path)


def test_a_folder_without_measurements_says_what_it_expected(tmp_path):
    (tmp_path / "empty").mkdir()
    with pytest.raises(InputError, match="grid.csv"):
        run_task(Measurements(), MeasurementsParams(source="empty"), tmp_path)


@pytest.mark.parametrize("stage", ["measurements", "throws"])
@pytest.mark.parametrize("profile", ["thesis", "smoke"])
def test_the_params_files_validate(stage, profile):
    model = {"measurements": MeasurementsParams, "throws": ThrowsParams}[stage]
    params = load_params(model, REPO_ROOT / "params" / f"{stage}.yaml", profile)
    assert params.source == "twin"


def test_a_misspelt_params_field_fails_naming_the_file_and_field(tmp_path):
    path = tmp_path / "measurements.yaml"
    path.write_text("source: twin\ncases:\n  single: {fans: single, outlet_heigth_m: 0.3}\n")
    with pytest.raises(ParamsError, match=r"(?s)measurements.yaml.*cases.single.outlet_heigth_m: unknown field"):
        load_params(MeasurementsParams, path)


def test_the_pipeline_accepts_both_stage_declarations():
    pipeline = Pipeline(REPO_ROOT)
    assert pipeline.task("measurements") is Measurements
    assert pipeline.task("throws") is Throws


def test_the_runner_seals_a_twin_measurements_artefact(tmp_path):
    (tmp_path / "params").mkdir()
    (tmp_path / "params" / "measurements.yaml").write_text("source: twin\ncases:\n  single: {fans: single}\n")
    (tmp_path / "pipeline.yaml").write_text(textwrap.dedent("""\
        stages:
          measurements:
            task: nausicaa.lab.task:Measurements
            params: params/measurements.yaml
            outputs: [grid.csv, timeseries.csv, layouts.json]
        """))
    manifest = Runner(Pipeline(tmp_path), profile="smoke").run("measurements", log=lambda _: None)
    assert set(manifest.files) == {"grid.csv", "timeseries.csv", "layouts.json"}
    again = Runner(Pipeline(tmp_path), profile="smoke").run("measurements", force=True, log=lambda _: None)
    assert again.id == manifest.id, "seeded: the same params give the same artefact"


# -- throws ------------------------------------------------------------------------------------


def read_index(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def test_the_throws_stage_imports_the_lab_folders_into_mcap_and_an_index(thesis_data, tmp_path):
    metrics, out = run_task(Throws(), ThrowsParams(source=str(thesis_data)), tmp_path)
    rows = read_index(out / "index.csv")
    direct = read_throws(thesis_data)
    assert len(rows) == len(direct)
    accepted = [r for r in rows if r["status"] == "accepted"]
    rejected = [r for r in rows if r["status"] == "rejected"]
    assert metrics["records"] == len(accepted) and metrics["rejected"] == len(rejected)
    assert all(r["reason"] for r in rejected)
    records = read_mcap(out / "throws.mcap")
    expected = [r for r in direct if isinstance(r, ThrowRecord)]
    assert [r.id for r in records] == [r.id for r in expected]
    assert all(a.same_as(b) for a, b in zip(records, expected))


def test_the_throws_stage_reads_an_mcap_source(thesis_data, tmp_path):
    records = [r for r in read_throws(thesis_data / "flights") if isinstance(r, ThrowRecord)]
    source = write_mcap(records, tmp_path / "flights.mcap")
    metrics, out = run_task(Throws(), ThrowsParams(source=str(source)), tmp_path)
    assert metrics["records"] == len(records) and metrics["rejected"] == 0
    assert all(a.same_as(b) for a, b in zip(read_mcap(out / "throws.mcap"), records))


def test_the_throws_stage_flies_the_twin_by_default(tmp_path):
    from nausicaa.twin.launches import ThrowBlock, ThrowCampaign

    campaign = ThrowCampaign(blocks={"n30": ThrowBlock(throws=3), "pa30": ThrowBlock(axis="aileron", amplitudes=(0.4,), throws=2)})
    metrics, out = run_task(Throws(), ThrowsParams(campaign=campaign), tmp_path)
    rows = read_index(out / "index.csv")
    assert metrics["source"] == "twin" and len(rows) == 5
    assert metrics["records"] + metrics["rejected"] == 5
    records = read_mcap(out / "throws.mcap")
    assert {r.case for r in records} <= {"n30/c0_neu", "pa30/c1_a_p04"}
    assert [r["id"] for r in rows if r["status"] == "accepted"] == [r.id for r in records]


def test_a_throws_source_without_any_throw_says_so(tmp_path):
    (tmp_path / "nothing").mkdir()
    with pytest.raises(InputError, match="no throw folders"):
        run_task(Throws(), ThrowsParams(source="nothing"), tmp_path)
