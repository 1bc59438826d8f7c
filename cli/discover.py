"""`nausicaa discover adopt`: make the found effects a declarative params change of the sysid stage."""

from __future__ import annotations

from pathlib import Path

import typer
import yaml

from nausicaa.core.artefact import load_artefact
from nausicaa.core.errors import InputError
from nausicaa.core.pipeline import Pipeline, find_root

discover_app = typer.Typer(help="Effects traced by the discover stage.", no_args_is_help=True)


def adopt_command(
    params_file: Path = typer.Option(Path("params/sysid.yaml"), "--params", help="The sysid params file to extend."),
) -> None:
    """Append the discover artefact's found effects to the plant's effects list in params (sysid reruns on next run)."""
    from nausicaa.discovery.adopt import adopt_into

    pipeline = Pipeline(find_root())
    artefact = load_artefact(pipeline.artefact_dir("discover"))
    effects = (yaml.safe_load(artefact.file("adopt.yaml").read_text()) or {}).get("plant", {}).get("effects", [])
    if not effects:
        raise InputError(f"{artefact.path}: the discover stage found no effect to adopt")
    target = params_file if params_file.is_absolute() else pipeline.root / params_file
    adopt_into(target, effects)
    names = ", ".join(effect.get("name", "?") for effect in effects)
    typer.echo(f"adopted {names} into {target}; `nausicaa status` now shows sysid and its downstream stages stale")
