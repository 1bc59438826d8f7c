"""Render reports/index.html: each stage contributes headline metrics, its declared figures and its own tables."""

from __future__ import annotations

import base64
import html
import json
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from nausicaa.core.artefact import Artefact, load_artefact, read_manifest
from nausicaa.core.errors import ArtefactError, StageNotImplemented
from nausicaa.core.pipeline import Pipeline

STYLE = """
body { font-family: system-ui, sans-serif; margin: 2rem auto; max-width: 1100px; color: #222; }
h1 { margin-bottom: 0.2rem; } h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2rem; margin-top: 2.5rem; }
table { border-collapse: collapse; margin: 0.8rem 0; font-size: 0.9rem; }
td, th { border: 1px solid #ddd; padding: 0.25rem 0.6rem; text-align: left; vertical-align: top; }
th { background: #f4f4f4; } .muted { color: #777; } .bad { color: #b00; }
img { max-width: 100%; border: 1px solid #eee; margin: 0.5rem 0; }
code { font-size: 0.85rem; }
"""


def metrics_table(metrics: dict[str, Any]) -> str:
    rows = "".join(f"<tr><th>{html.escape(str(k))}</th><td>{format_value(v)}</td></tr>" for k, v in metrics.items())
    return f"<table>{rows}</table>" if rows else ""


def format_value(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, dict):
        return metrics_table(value)
    if isinstance(value, list) and len(value) > 12:
        return html.escape(json.dumps(value[:12])) + " …"
    return html.escape(json.dumps(value) if isinstance(value, (list, bool)) or value is None else str(value))


def embedded_image(path: Path) -> str:
    data = base64.b64encode(path.read_bytes()).decode()
    mime = "image/svg+xml" if path.suffix == ".svg" else "image/png"
    return f'<figure><img alt="{html.escape(path.name)}" src="data:{mime};base64,{data}"><figcaption class="muted">{html.escape(path.name)}</figcaption></figure>'


def stage_section(pipeline: Pipeline, name: str) -> str:
    spec = pipeline.stage(name)
    title = f"<h2>{html.escape(name)}</h2><p class='muted'>{html.escape(spec.description)}</p>"
    try:
        task = pipeline.task(name)
    except StageNotImplemented:
        return title + "<p class='muted'>declared, not implemented yet</p>"
    if read_manifest(pipeline.artefact_dir(name)) is None:
        return title + "<p class='muted'>no artefact yet</p>"
    try:
        artefact = load_artefact(pipeline.artefact_dir(name))
    except ArtefactError as exc:
        return title + f"<p class='bad'>artefact refused: {html.escape(str(exc))}</p>"
    return title + artefact_body(task, artefact)


def artefact_body(task, artefact: Artefact) -> str:
    manifest = artefact.manifest
    parts = [
        f"<p><code>{manifest.id}</code> · profile <b>{manifest.profile}</b> · {manifest.created_utc}</p>",
        metrics_table(manifest.metrics),
        task.report_html(artefact),
    ]
    parts += [embedded_image(artefact.file(name)) for name in task.figures() if name in manifest.files]
    return "\n".join(parts)


def render_report(pipeline: Pipeline, skip: tuple[str, ...] = ("report",)) -> str:
    stamp = datetime.now(timezone.utc).isoformat(timespec="seconds")
    sections = [stage_section(pipeline, name) for name in pipeline.order if name not in skip]
    return (
        "<!doctype html><html><head><meta charset='utf-8'><title>nausicaa report</title>"
        f"<style>{STYLE}</style></head><body><h1>nausicaa report</h1>"
        f"<p class='muted'>{html.escape(str(pipeline.root))} · rendered {stamp}</p>"
        + "\n".join(sections)
        + "</body></html>\n"
    )


def write_report(pipeline: Pipeline, target: Path) -> Path:
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_suffix(".tmp")
    tmp.write_text(render_report(pipeline))
    tmp.replace(target)
    return target
