"""`nausicaa`: run stages, inspect artefacts, keep dvc.yaml in step, render the report."""

from __future__ import annotations

import functools
import json
import os
import sys
from pathlib import Path
from typing import Callable, Optional

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from cli.progress import rich_progress
from cli.discover import adopt_command, discover_app
from cli.replay import replay_command
from cli.twin import survey_command, throws_command, twin_app
from nausicaa.core.artefact import load_artefact
from nausicaa.core.errors import NausicaaError, StageNotImplemented
from nausicaa.core.pipeline import Pipeline, find_root
from nausicaa.core.runner import Runner, StageBlocked, describe, metric_summary

app = typer.Typer(
    help="nausicaa: viability-guided sim-to-real pipeline for a small indoor glider.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
pipeline_app = typer.Typer(help="Keep dvc.yaml generated from pipeline.yaml.", no_args_is_help=True)
app.add_typer(pipeline_app, name="pipeline")
app.add_typer(twin_app, name="twin")
app.add_typer(discover_app, name="discover")

out = Console()
err = Console(stderr=True, soft_wrap=True)

PROFILE_HELP = "Scale of the run: thesis (full) or smoke (minutes). Default: $NAUSICAA_PROFILE or thesis."


def default_profile() -> str:
    return os.environ.get("NAUSICAA_PROFILE", "thesis")


def user_errors(command: Callable) -> Callable:
    """Turn NausicaaError into its message and exit code; Ctrl-C into exit 130."""

    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        try:
            return command(*args, **kwargs)
        except NausicaaError as exc:
            err.print(f"[red]error:[/red] {escape(str(exc))}", highlight=False)
            raise typer.Exit(exc.exit_code) from None
        except KeyboardInterrupt:
            err.print("[yellow]interrupted:[/yellow] no partial artefact was kept")
            raise typer.Exit(130) from None

    return wrapper


def open_pipeline() -> Pipeline:
    return Pipeline(find_root())


def make_runner(profile: str) -> Runner:
    return Runner(open_pipeline(), profile=profile, progress_factory=rich_progress)


@app.command()
@user_errors
def run(
    stage: Optional[str] = typer.Argument(None, help="Stage to run (its stale upstream stages run first)."),
    all_stages: bool = typer.Option(False, "--all", help="Run the whole DAG; unimplemented stages block only their downstream."),
    force: bool = typer.Option(False, "--force", help="Rerun even when params, inputs and code are unchanged."),
    profile: str = typer.Option(None, "--profile", help=PROFILE_HELP),
) -> None:
    """Run one stage, or --all, into content-addressed artefacts under artefacts/."""
    runner = make_runner(profile or default_profile())
    if all_stages == (stage is not None):
        raise NausicaaError("give either a stage name or --all")
    if stage is not None:
        runner.run(stage, force=force, log=lambda line: err.print(escape(line), highlight=False))
        return
    results = runner.run_all(force=force, log=lambda line: err.print(escape(line), highlight=False))
    failed = {name: result for name, result in results.items() if isinstance(result, NausicaaError)}
    done = len(results) - len(failed)
    err.print(f"{done} of {len(results)} stages up to date; not run: {', '.join(failed) or 'none'}")
    # Unimplemented stages (and what they block) are expected while the project grows; anything else fails.
    codes = {exc.exit_code for exc in failed.values() if not isinstance(exc, (StageNotImplemented, StageBlocked))}
    if codes:
        raise typer.Exit(max(codes))


@app.command()
@user_errors
def status(profile: str = typer.Option(None, "--profile", help=PROFILE_HELP)) -> None:
    """Each stage: up to date, stale (and why: params, input or code changed), missing, or not implemented."""
    runner = make_runner(profile or default_profile())
    table = Table("stage", "state", "artefact", "headline metrics")
    colours = {"up to date": "green", "stale": "yellow", "missing": "red", "not implemented": "dim"}
    for name, stage_status in runner.status().items():
        metrics = ""
        if stage_status.artefact_id:
            metrics = metric_summary(load_artefact(runner.pipeline.artefact_dir(name), verify=False).metrics, limit=4)
        colour = colours.get(stage_status.state, "white")
        table.add_row(name, f"[{colour}]{describe(stage_status)}[/{colour}]", (stage_status.artefact_id or "")[7:19], metrics)
    out.print(table)


@app.command()
@user_errors
def show(stage: str = typer.Argument(..., help="Stage whose artefact to show.")) -> None:
    """Print a stage's manifest (after verifying every file hash) and its headline metrics."""
    pipeline = open_pipeline()
    pipeline.stage(stage)
    artefact = load_artefact(pipeline.artefact_dir(stage))
    manifest = json.loads(artefact.manifest.to_json())
    metrics = manifest.pop("metrics")
    manifest.pop("params")
    out.print_json(data=manifest)
    out.print("[bold]metrics[/bold]")
    out.print_json(data=metrics)


@app.command()
@user_errors
def report(
    output: Path = typer.Option(Path("reports/index.html"), "--output", "-o", help="HTML file to write."),
) -> None:
    """Render reports/index.html from whatever artefacts exist (headline metrics, figures, tables)."""
    from nausicaa.report.html import write_report

    pipeline = open_pipeline()
    target = output if output.is_absolute() else pipeline.root / output
    write_report(pipeline, target)
    err.print(f"wrote {target}")


@pipeline_app.command("sync")
@user_errors
def pipeline_sync() -> None:
    """Write dvc.yaml from pipeline.yaml (implemented stages only)."""
    from nausicaa.core.dvc import sync

    err.print(f"wrote {sync(open_pipeline())}")


@pipeline_app.command("check")
@user_errors
def pipeline_check() -> None:
    """Fail (exit 1) when dvc.yaml has drifted from pipeline.yaml."""
    from nausicaa.core.dvc import drift

    problem = drift(open_pipeline())
    if problem:
        err.print(f"[red]drift:[/red] {problem}")
        raise typer.Exit(1)
    err.print("dvc.yaml is in step with pipeline.yaml")


app.command("replay")(user_errors(replay_command))
discover_app.command("adopt")(user_errors(adopt_command))
twin_app.command("survey")(user_errors(survey_command))
twin_app.command("throws")(user_errors(throws_command))


def main() -> None:  # pragma: no cover - console entry for `python -m cli.main`
    app()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
