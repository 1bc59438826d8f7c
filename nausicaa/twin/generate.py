"""What `nausicaa twin survey` and `nausicaa twin throws` write: the twin's data on disk, as the lab's would be."""

from __future__ import annotations

from pathlib import Path

from nausicaa.flight.records import Rejection, ThrowRecord, write_mcap, write_throw_folder
from nausicaa.twin.launches import ThrowCampaign, fly_campaign
from nausicaa.twin.survey import FieldPhysics, SurveyCase, SurveyProcedure, survey, thesis_cases
from nausicaa.updraft.measurements import write_measurements


def write_survey(folder: Path | str, cases: dict[str, SurveyCase] | None = None,
                 procedure: SurveyProcedure = SurveyProcedure(), physics: FieldPhysics = FieldPhysics(),
                 seed: int = 0) -> Path:
    """A measurements folder (grid.csv, timeseries.csv, layouts.json) from the twin's survey."""
    return write_measurements(survey(cases or thesis_cases(), procedure, physics, seed=seed), folder)


def write_throws(folder: Path | str, campaign: ThrowCampaign = ThrowCampaign(), seed: int = 0,
                 physics: FieldPhysics = FieldPhysics()) -> tuple[list[ThrowRecord], list[Rejection]]:
    """Twin launches as throws.mcap plus one lab-layout CSV folder per record (folder/<record id>/)."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    results = fly_campaign(campaign, seed=seed, fan_field_params=physics.field_params())
    records = [r for r in results if isinstance(r, ThrowRecord)]
    write_mcap(records, folder / "throws.mcap")
    for record in records:
        write_throw_folder(record, folder / record.id)
    return records, [r for r in results if isinstance(r, Rejection)]
