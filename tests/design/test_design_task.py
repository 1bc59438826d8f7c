"""The stage adapter: declared outputs, schema-valid design.json, the issue's metric keys, the report table."""

from __future__ import annotations

import csv
import json
import shutil

import pytest

from nausicaa.core.pipeline import Pipeline
from nausicaa.core.runner import Runner
from nausicaa.core.task import RunContext
from nausicaa.design import task as sizing_task
from nausicaa.design.analysis import describe
from nausicaa.design.schema import SelectedDesign
from nausicaa.design.thesis import compare
from nausicaa.design.workflow import SizingOutcome

from design_support import ROOT

ISSUE_METRICS = [
    "span_projected_m", "chord_m", "tail_arm_m", "htail_span_m", "vtail_height_m", "mass_kg", "wing_loading_Nm2",
    "LD", "static_margin", "sink_mps", "alpha_trim_deg", "CLa", "Cma", "Clb", "Cnb", "Clp", "Cmq", "feasible_fraction",
]


def test_the_task_declares_exactly_the_outputs_pipeline_yaml_lists():
    task = Pipeline(ROOT).task("sizing")
    assert task is sizing_task.Sizing
    assert sorted(Pipeline(ROOT).stage("sizing").outputs) == sorted(o.name for o in task.outputs)
    assert set(task.figures()) == {"robustness_map.png", "three_view.png", "objective_profile.png"}


@pytest.fixture(scope="module")
def outcome(selection, selected, selected_sensitivities, chord_profile, params):
    """The thesis-scale selection over the optimum and the chord profile's near-optimal designs."""
    return SizingOutcome(
        selection.multistart, selection.scenarios, selection.audits, params, describe(selected.z, params),
        selected_sensitivities, chord_profile,
    )


@pytest.fixture(scope="module")
def stage_folder(outcome, tmp_path_factory):
    folder = tmp_path_factory.mktemp("sizing")
    ctx = RunContext(stage="sizing", out_dir=folder, profile="smoke")
    original = sizing_task.run_sizing
    sizing_task.run_sizing = lambda params, **options: outcome
    try:
        metrics = sizing_task.Sizing().run(outcome.params, {}, ctx)
    finally:
        sizing_task.run_sizing = original
    return folder, metrics, ctx


def test_the_stage_writes_every_declared_output(stage_folder):
    folder, _, _ = stage_folder
    for output in sizing_task.Sizing.outputs:
        assert (folder / output.name).is_file(), output.name


def test_the_manifest_metrics_are_exactly_the_issue_s_keys(stage_folder):
    _, metrics, _ = stage_folder
    assert list(metrics) == ISSUE_METRICS
    assert all(isinstance(v, float) for v in metrics.values())


def test_design_json_matches_its_schema_and_carries_the_mass_budget(stage_folder):
    folder, metrics, _ = stage_folder
    design = SelectedDesign.model_validate_json((folder / "design.json").read_text())
    assert [g.group for g in design.mass.groups][0] == "Wing and tail surfaces"
    assert sum(g.mass_g for g in design.mass.groups) == pytest.approx(design.mass.mass_g)
    assert design.geometry.chord_m == metrics["chord_m"]


def test_the_comparison_lists_every_thesis_figure_with_its_relative_difference(stage_folder):
    folder, metrics, _ = stage_folder
    with open(folder / "comparison.csv", newline="") as handle:
        rows = {row["symbol"]: row for row in csv.DictReader(handle)}
    for symbol in ("b_y", "c", "l_t", "b_H", "h_V", "m", "W/S", "L/D", "SM", "V_sink", "alpha_trim", "C_La", "C_ma", "C_lb", "C_nb", "C_lp", "C_mq"):
        assert rows[symbol]["relative_difference"] != ""
    assert float(rows["b_y"]["ours"]) == metrics["span_projected_m"]
    assert rows["C_nb"]["check"] == "sign" and rows["V_sink"]["check"] == "5%"
    for row in rows.values():
        if row["passes"] == "false":
            assert row["note"], f"{row['symbol']} is off without a named modelling assumption"


def test_the_chord_row_says_why_the_robust_ranking_chose_a_near_optimal_design(stage_folder):
    folder, _, ctx = stage_folder
    with open(folder / "comparison.csv", newline="") as handle:
        chord = next(row for row in csv.DictReader(handle) if row["symbol"] == "c")
    assert chord["passes"] == "true"
    assert "J is within 0.1% of its optimum for c in" in chord["note"]
    assert "The robust ranking (Algorithm E.2) chose the profiled design c = " in chord["note"]
    with open(folder / "candidates.csv", newline="") as handle:
        origins = [row["origin"] for row in csv.DictReader(handle)]
    assert origins[0].startswith("profile chord_m=") and "multistart" in origins
    design = SelectedDesign.model_validate_json((folder / "design.json").read_text())
    assert design.robustness.candidate_origin == origins[0] and design.multistart.n_profile_candidates == len(origins) - 1


def test_a_figure_off_its_check_carries_its_modelling_assumption(solved, params):
    """The nominal optimum alone, chord 5% short of the thesis': the row fails and names the cause."""
    rows = {row.symbol: row for row in compare(describe(solved.z, params), tail_sink=0.8, feasible_fraction=0.97)}
    assert rows["c"].passes is False and "flat in chord" in rows["c"].note
    assert rows["b_y"].passes is True and rows["b_y"].note == ""


def test_the_report_section_shows_ours_beside_the_thesis(stage_folder):
    folder, _, _ = stage_folder

    class Files:
        def file(self, name):
            return folder / name

    page = sizing_task.Sizing.report_html(Files())
    assert "Selected design beside the thesis" in page and "<td>Wing chord</td>" in page
    assert "Table 5.2" in page


@pytest.mark.slow
def test_the_smoke_profile_runs_the_whole_stage_through_the_runner(tmp_path):
    (tmp_path / "params").mkdir()
    shutil.copy(ROOT / "params" / "sizing.yaml", tmp_path / "params" / "sizing.yaml")
    spec = Pipeline(ROOT).stage("sizing")
    (tmp_path / "pipeline.yaml").write_text(json.dumps({"stages": {"sizing": spec.model_dump()}}))
    manifest = Runner(Pipeline(tmp_path), profile="smoke").run("sizing", log=lambda _: None)
    assert list(manifest.metrics) == ISSUE_METRICS
    assert set(manifest.files) == {o.name for o in sizing_task.Sizing.outputs}


def test_csv_cells_are_plain_numbers(stage_folder):
    folder, _, _ = stage_folder
    for name in ("comparison.csv", "multistart.csv", "candidates.csv", "scenarios.csv", "sensitivities.csv"):
        assert "np." not in (folder / name).read_text(), name
