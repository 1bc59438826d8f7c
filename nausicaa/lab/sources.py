"""Reading the lab's data from disk, and the throw index: the library under the two lab stages."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np

from nausicaa.core.errors import InputError
from nausicaa.flight.records import Rejection, ThrowRecord, find_throw_folders, read_mcap, read_throw_folder
from nausicaa.updraft.measurements import (
    GRID_FILE,
    LAYOUTS_FILE,
    THESIS_GRID_FILES,
    Measurements,
    read_measurements,
    read_thesis_updraft,
)

TWIN = "twin"


def resolve_source(source: str, root: Path | None) -> Path:
    path = Path(source).expanduser()
    if not path.is_absolute():
        path = (root or Path.cwd()) / path
    if not path.exists():
        raise InputError(f"source {source!r}: {path} does not exist (expected '{TWIN}' or a path to lab data)")
    return path


def read_measurement_source(path: Path) -> Measurements:
    """A measurements folder (grid.csv, timeseries.csv, layouts.json) or the thesis' updraft folder."""
    if not path.is_dir():
        raise InputError(f"{path}: expected a folder holding {GRID_FILE} or the thesis grids ({', '.join(THESIS_GRID_FILES.values())})")
    if (path / GRID_FILE).is_file():
        return read_measurements(path)
    if any((path / name).is_file() for name in THESIS_GRID_FILES.values()):
        return read_thesis_updraft(path)
    raise InputError(
        f"{path}: no {GRID_FILE} (measurements format) and no {' or '.join(THESIS_GRID_FILES.values())} "
        f"(thesis updraft folder) found; also expected {LAYOUTS_FILE} beside them"
    )


INDEX_COLUMNS = ("id", "session", "case", "outcome", "status", "reason", "frames", "duration_s", "launch_speed_mps")


def read_throw_source(path: Path) -> list[ThrowRecord | Rejection]:
    """Every throw under a path: lab CSV throw folders and MCAP files (records first, then rejections)."""
    if path.is_file():
        if path.suffix != ".mcap":
            raise InputError(f"{path}: expected a folder of throw folders or an .mcap file; found a {path.suffix or 'plain'} file")
        return list(read_mcap(path))
    results: list[ThrowRecord | Rejection] = []
    for folder in find_throw_folders(path):
        results.append(read_throw_folder(folder, record_id=folder.relative_to(path).as_posix()))
    for mcap_file in sorted(path.rglob("*.mcap")):
        results += read_mcap(mcap_file)
    if not results:
        raise InputError(f"{path}: no throw folders (metrics/state_samples.csv) and no .mcap files found")
    return results


def index_rows(results: list[ThrowRecord | Rejection]) -> list[dict[str, Any]]:
    rows = []
    for result in results:
        if isinstance(result, Rejection):
            rows.append({"id": result.id or result.source, "session": "", "case": "", "outcome": "", "status": "rejected",
                         "reason": f"{result.kind}: {result.reason}", "frames": 0, "duration_s": "", "launch_speed_mps": ""})
        else:
            rows.append({
                "id": result.id, "session": result.session, "case": result.case, "outcome": result.outcome.value,
                "status": "accepted", "reason": result.launch_source, "frames": len(result.t_s),
                "duration_s": repr(round(result.duration_s, 6)),
                "launch_speed_mps": repr(round(float(np.linalg.norm(result.launch[6:9])), 6)),
            })
    return rows


def write_index(rows: list[dict[str, Any]], path: Path) -> None:
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=INDEX_COLUMNS, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
