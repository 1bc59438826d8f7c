"""Stages ``measurements`` and ``throws``: the lab's data, from disk or from the virtual arena.

Both take ``source``: ``twin`` (the default: the embedded virtual arena generates
the data, so the DAG runs with nothing at hand) or a path to real data, absolute
or relative to the project root.
"""

from __future__ import annotations

import csv
import html
from typing import Any, ClassVar

from pydantic import Field, RootModel, field_validator

from nausicaa.core import Output, Task
from nausicaa.core.params import StageParams
from nausicaa.flight.records import ThrowRecord, write_mcap
from nausicaa.lab.sources import TWIN, index_rows, read_measurement_source, read_throw_source, resolve_source, write_index
from nausicaa.twin.launches import ThrowCampaign, fly_campaign
from nausicaa.twin.survey import FieldPhysics, SurveyCase, SurveyProcedure, survey, thesis_cases
from nausicaa.updraft.measurements import FanLayout, Measurements as MeasurementsData, read_measurements, write_measurements


def _source_is_twin_or_path(value: str) -> str:
    if not value.strip():
        raise ValueError(f"expected '{TWIN}' or a path to lab data; found an empty string")
    return value


# -- measurements -------------------------------------------------------------------------------


class MeasurementsParams(StageParams):
    source: str = Field(TWIN, description="'twin' or a folder: a measurements folder (grid.csv) or the thesis updraft folder")
    seed: int = 0
    cases: dict[str, SurveyCase] = Field(default_factory=thesis_cases, description="twin only: the layouts surveyed")
    procedure: SurveyProcedure = SurveyProcedure()
    physics: FieldPhysics = FieldPhysics()

    _check_source = field_validator("source")(_source_is_twin_or_path)

    @field_validator("cases")
    @classmethod
    def _some_cases(cls, value: dict[str, SurveyCase]) -> dict[str, SurveyCase]:
        if not value:
            raise ValueError("list at least one case to survey")
        if not any(case.grid for case in value.values()):
            raise ValueError("at least one case must survey the grid (grid: true): the updraft fit needs one")
        return value


class LayoutsFile(RootModel[dict[str, FanLayout]]):
    """layouts.json: layout name -> fan centres and outlet height."""


class LabSource(Task):
    """A stage reading either the virtual arena or lab data on disk, whose content then counts as an input."""

    @classmethod
    def external_data(cls, params, root):
        return {} if params.source == TWIN else {params.source: resolve_source(params.source, root)}


class Measurements(LabSource):
    Params = MeasurementsParams
    inputs: ClassVar[dict] = {}
    outputs = (
        Output("grid.csv", description="mean vertical velocity per surveyed point and plane"),
        Output("timeseries.csv", description="point records: 15 readings at 1 Hz per point and plane"),
        Output("layouts.json", schema=LayoutsFile, description="fan centres and outlet height per layout"),
    )
    code = ("nausicaa.twin", "nausicaa.updraft")

    def run(self, params: MeasurementsParams, inputs: dict, ctx) -> dict[str, Any]:
        if params.source == TWIN:
            data = survey(params.cases, params.procedure, params.physics, seed=params.seed)
            ctx.log(f"surveyed {len(params.cases)} case(s) in the virtual arena (seed {params.seed})")
        else:
            path = resolve_source(params.source, getattr(ctx, "project_root", None))
            data = read_measurement_source(path)
            ctx.log(f"read measurements from {path}")
        write_measurements(data, ctx.out_dir)
        return measurement_metrics(data, params.source)

    @classmethod
    def report_html(cls, artefact) -> str:
        data = read_measurements(artefact.path)
        rows = []
        for name in data.layout_names():
            for plane, z in data.planes(name):
                g = data.grid.where((data.grid.layout == name) & (data.grid.plane == plane))
                rows.append(f"<tr><td>{html.escape(name)}</td><td>{z:.2f}</td><td>{g.w_mean_mps.max():.2f}</td>"
                            f"<td>{g.w_mean_mps.mean():.2f}</td></tr>")
        return ("<table><tr><th>layout</th><th>z_fan (m)</th><th>peak w (m/s)</th><th>mean w (m/s)</th></tr>"
                + "".join(rows) + "</table>")


def measurement_metrics(data: MeasurementsData, source: str) -> dict[str, Any]:
    metrics: dict[str, Any] = {
        "source": source,
        "layouts": len(data.layouts),
        "grid_rows": len(data.grid),
        "timeseries_rows": len(data.timeseries),
    }
    for name in data.layout_names():
        rows = data.grid.layout == name
        metrics[f"peak_w_mps_{name}"] = float(data.grid.w_mean_mps[rows].max())
    return metrics


# -- throws ---------------------------------------------------------------------------------------


class ThrowsParams(StageParams):
    source: str = Field(TWIN, description="'twin', a folder of lab throw folders and/or .mcap files, or one .mcap file")
    seed: int = 0
    campaign: ThrowCampaign = Field(default_factory=ThrowCampaign, description="twin only: the launches flown")
    physics: FieldPhysics = Field(default_factory=FieldPhysics, description="twin only: the fan field, when campaign.fans is set")

    _check_source = field_validator("source")(_source_is_twin_or_path)


class Throws(LabSource):
    Params = ThrowsParams
    inputs: ClassVar[dict] = {}
    outputs = (
        Output("throws.mcap", description="every accepted launch record (pose, state, command, event channels)"),
        Output("index.csv", description="one row per record: id, session, case, outcome, accepted or rejected and why"),
    )
    code = ("nausicaa.flight.records", "nausicaa.twin", "nausicaa.dynamics")

    def run(self, params: ThrowsParams, inputs: dict, ctx) -> dict[str, Any]:
        if params.source == TWIN:
            results = fly_campaign(params.campaign, seed=params.seed, fan_field_params=params.physics.field_params())
            where = f"the virtual arena (seed {params.seed})"
        else:
            path = resolve_source(params.source, getattr(ctx, "project_root", None))
            results = read_throw_source(path)
            where = str(path)
        records = [r for r in results if isinstance(r, ThrowRecord)]
        write_mcap(records, ctx.path("throws.mcap"))
        write_index(index_rows(results), ctx.path("index.csv"))
        rejected = len(results) - len(records)
        ctx.log(f"{len(records)} record(s) accepted, {rejected} rejected, from {where}")
        return throw_metrics(records, rejected, params.source)

    @classmethod
    def report_html(cls, artefact) -> str:
        """Records per block of cases (the part of the case before '/') and how they ended."""
        with open(artefact.file("index.csv"), newline="") as handle:
            rows = list(csv.DictReader(handle))
        table: dict[str, dict[str, int]] = {}
        for row in rows:
            block = row["case"].split("/")[0] if row["status"] == "accepted" else "(rejected)"
            key = row["outcome"] if row["status"] == "accepted" else row["reason"].split(":")[0]
            table.setdefault(block, {}).setdefault(key, 0)
            table[block][key] += 1
        body = "".join(
            f"<tr><td>{html.escape(block)}</td><td>{sum(counts.values())}</td><td>"
            + ", ".join(f"{html.escape(k)} {v}" for k, v in sorted(counts.items())) + "</td></tr>"
            for block, counts in sorted(table.items())
        )
        return "<table><tr><th>block</th><th>records</th><th>ended (or rejected) how</th></tr>" + body + "</table>"


def throw_metrics(records: list[ThrowRecord], rejected: int, source: str) -> dict[str, Any]:
    outcomes: dict[str, int] = {}
    for record in records:
        outcomes[record.outcome.value] = outcomes.get(record.outcome.value, 0) + 1
    return {
        "source": source,
        "records": len(records),
        "rejected": rejected,
        "sessions": len({r.session for r in records}),
        **{f"outcome_{name}": count for name, count in sorted(outcomes.items())},
    }
