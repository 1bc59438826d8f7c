"""`nausicaa twin`: the virtual arena's data on disk, laid out as the lab's would be."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer
from pydantic import ValidationError

from nausicaa.core.errors import ParamsError
from nausicaa.core.params import describe_validation_error, read_yaml

twin_app = typer.Typer(help="The virtual arena: generate a survey or throws as lab data.", no_args_is_help=True)


def load_campaign(path: Optional[Path]):
    from nausicaa.twin.launches import ThrowCampaign

    if path is None:
        return ThrowCampaign()
    data = read_yaml(path)
    try:
        return ThrowCampaign.model_validate(data.get("campaign", data))
    except ValidationError as exc:
        raise ParamsError(describe_validation_error(exc, str(path))) from None


def survey_command(
    output: Path = typer.Argument(..., help="Folder to write grid.csv, timeseries.csv and layouts.json into."),
    seed: int = typer.Option(0, help="Seed of the turbulence and the probe noise."),
) -> None:
    """Run the anemometer survey (195 points x 7 planes, 15 samples at 1 Hz) of the thesis layouts in the twin."""
    from nausicaa.twin.generate import write_survey

    typer.echo(f"wrote {write_survey(output, seed=seed)}")


def throws_command(
    output: Path = typer.Argument(..., help="Folder for throws.mcap and one lab-layout CSV folder per throw."),
    campaign: Optional[Path] = typer.Option(None, help="YAML with a `campaign:` mapping (as in params/throws.yaml)."),
    seed: int = typer.Option(0, help="Seed of launch states, instruments and truth effects."),
) -> None:
    """Fly a calibration campaign (neutral and pulse launches) of the twin's truth glider."""
    from nausicaa.twin.generate import write_throws

    records, rejected = write_throws(output, load_campaign(campaign), seed=seed)
    typer.echo(f"wrote {len(records)} throw(s) to {output} ({len(rejected)} rejected at the launch gate)")
