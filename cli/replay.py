"""`nausicaa replay <throw>`: a logged throw in simulation, from its launch state under its logged commands."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer
from rich.console import Console
from rich.table import Table

from nausicaa.core.artefact import load_artefact, read_manifest
from nausicaa.core.errors import InputError
from nausicaa.core.figures import save_figure
from nausicaa.core.pipeline import Pipeline

out = Console()
err = Console(stderr=True, soft_wrap=True)


def load_records(source: Path, record_id: Optional[str]):
    from nausicaa.flight.records import Rejection, ThrowRecord, read_mcap, read_throw_folder

    if not source.exists():
        raise InputError(f"{source}: no such MCAP file or throw folder")
    if source.is_file():
        records = read_mcap(source)
    else:
        result = read_throw_folder(source)
        if isinstance(result, Rejection):
            raise InputError(str(result))
        records = [result]
    if record_id is not None:
        records = [r for r in records if r.id == record_id]
        if not records:
            raise InputError(f"{source}: no record with id {record_id!r}")
    if not records:
        raise InputError(f"{source}: holds no throw record")
    return [r for r in records if isinstance(r, ThrowRecord)]


def load_plant(pipeline: Pipeline, plant_file: Optional[Path]):
    """The calibrated plant (sysid), else the uncalibrated airframe plant, else an explicit file."""
    from nausicaa.dynamics.plant import PlantParams

    if plant_file is not None:
        return PlantParams.model_validate_json(plant_file.read_text()), str(plant_file)
    if read_manifest(pipeline.artefact_dir("sysid")) is not None:
        artefact = load_artefact(pipeline.artefact_dir("sysid"))
        return artefact.json("plant.json", PlantParams), f"sysid {artefact.id[:19]}"
    if read_manifest(pipeline.artefact_dir("airframe")) is not None:
        artefact = load_artefact(pipeline.artefact_dir("airframe"))
        err.print("[yellow]no sysid artefact: replaying with the uncalibrated airframe plant[/yellow]")
        plant = PlantParams.from_airframe(artefact.file("mass_properties.json"), artefact.file("strips.json"))
        return plant, f"airframe {artefact.id[:19]} (uncalibrated)"
    raise InputError("no plant to replay with: run `nausicaa run sysid` (or airframe), or pass --plant FILE")


def updraft_wind(pipeline: Pipeline, layout):
    """The updraft surrogate (GP model) for a known fan layout, when the updraft stage fitted it; else still air."""
    if not layout:
        return None, "still air"
    if read_manifest(pipeline.artefact_dir("updraft")) is None:
        err.print("[yellow]the throw flew over fans but there is no updraft artefact: replaying in still air[/yellow]")
        return None, "still air (no updraft artefact)"
    from nausicaa.updraft.surrogates import find_layout, load_field

    artefact = load_artefact(pipeline.artefact_dir("updraft"))
    name = find_layout(artefact.path, layout)
    if name is None:
        err.print(f"[yellow]no fitted updraft layout matches the fans at {layout}: replaying in still air[/yellow]")
        return None, "still air (fan layout not surveyed)"
    return load_field(artefact.path, name, "gp"), f"updraft surrogate '{name}' (gp, {artefact.id[:19]})"


def print_divergence(record_id: str, divergence: dict, where: str) -> None:
    table = Table("channel", "unit", "mean |Δ|", "max |Δ|", "final |Δ|", title=f"{record_id} — {where}")
    for name, row in divergence.items():
        table.add_row(name, row["unit"], f"{row['mae']:.3f}", f"{row['max']:.3f}", f"{row['final']:.3f}")
    out.print(table)


def replay_command(
    throw: Path = typer.Argument(..., help="An MCAP file of throws or one lab CSV throw folder."),
    record_id: Optional[str] = typer.Option(None, "--id", help="Replay only this record of an MCAP file."),
    plant: Optional[Path] = typer.Option(None, help="PlantParams JSON to fly instead of the sysid artefact."),
    output: Path = typer.Option(Path("reports/replay"), "--output", "-o", help="Folder for the overlay figures."),
) -> None:
    """Replay logged throws with the calibrated plant (and the updraft surrogate over fans); print the divergence."""
    from nausicaa.core.pipeline import find_root
    from nausicaa.sysid.divergence import channel_divergence, divergence_figure
    from nausicaa.sysid.replay import replay

    pipeline = Pipeline(find_root())
    records = load_records(throw, record_id)
    plant_params, plant_source = load_plant(pipeline, plant)
    folder = output if output.is_absolute() else pipeline.root / output
    folder.mkdir(parents=True, exist_ok=True)
    for record in records:
        wind, wind_source = updraft_wind(pipeline, record.fan_layout)
        result = replay([record], plant_params, wind)[0]
        where = f"plant: {plant_source}; air: {wind_source}"
        print_divergence(record.id, channel_divergence(result), where)
        figure_path = folder / (record.id.replace("/", "_") + ".png")
        save_figure(divergence_figure(result, f"{record.id}\n{where}"), figure_path)
        err.print(f"wrote {figure_path}")
