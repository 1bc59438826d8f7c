"""dvc.yaml, generated from pipeline.yaml.

Only implemented stages are written: `dvc repro` must run in a fresh clone, and a
declared-but-unimplemented stage would stop it. The header lists the stages left
out, and `nausicaa pipeline check` notices when the two files drift apart.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import yaml

from nausicaa.core.errors import StageNotImplemented
from nausicaa.core.pipeline import ARTEFACTS_DIR, Pipeline

DVC_FILE = "dvc.yaml"


def dvc_stage(pipeline: Pipeline, name: str) -> dict[str, Any]:
    spec = pipeline.stage(name)
    task = pipeline.task(name)
    deps = [spec.params] if spec.params else []
    deps += [f"{ARTEFACTS_DIR}/{upstream}" for upstream in spec.inputs.values()]
    deps += [_relative(path, pipeline.root) for path in pipeline.code_paths(name)]
    stage: dict[str, Any] = {"cmd": f"nausicaa run {name}"}
    if deps:
        stage["deps"] = sorted(set(deps), key=deps.index)
    stage["outs"] = [f"{ARTEFACTS_DIR}/{name}"]
    if task.always_run:
        stage["always_changed"] = True
    return stage


def _relative(path: Path, root: Path) -> str:
    return Path(os.path.relpath(path, root)).as_posix()


def implemented_stages(pipeline: Pipeline) -> tuple[list[str], list[str]]:
    implemented, missing = [], []
    for name in pipeline.order:
        try:
            pipeline.task(name)
            implemented.append(name)
        except StageNotImplemented:
            missing.append(name)
    return implemented, missing


def render_dvc_yaml(pipeline: Pipeline) -> str:
    implemented, missing = implemented_stages(pipeline)
    header = "# Generated from pipeline.yaml by `nausicaa pipeline sync`; do not edit by hand.\n"
    if missing:
        header += f"# Declared but not implemented yet (left out): {', '.join(missing)}\n"
    body = {"stages": {name: dvc_stage(pipeline, name) for name in implemented}}
    return header + yaml.safe_dump(body, sort_keys=False, default_flow_style=False)


def sync(pipeline: Pipeline) -> Path:
    path = pipeline.root / DVC_FILE
    path.write_text(render_dvc_yaml(pipeline))
    return path


def drift(pipeline: Pipeline) -> str | None:
    """None when dvc.yaml equals what sync would write; else a one-line description."""
    path = pipeline.root / DVC_FILE
    if not path.exists():
        return f"{path} is missing; run `nausicaa pipeline sync`"
    if path.read_text() != render_dvc_yaml(pipeline):
        return f"{path} differs from what pipeline.yaml generates; run `nausicaa pipeline sync`"
    return None
