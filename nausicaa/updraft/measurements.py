"""The updraft measurements format: mean grids, point time series, fan layouts.

A measurements folder holds three files:

- ``grid.csv``: ``layout, plane, z_fan_m, x_m, y_m, w_mean_mps, sigma_mps``, one row
  per surveyed point (the columns of the thesis grids, section 4.1). ``sigma_mps``
  may be empty when the point time series are given instead (then eq. 4.3 assigns it).
- ``timeseries.csv``: ``layout, plane, z_fan_m, x_m, y_m, sample, t_s, w_mps``, one
  row per sample of a point record. It may hold only the header (the thesis' raw
  records are not public).
- ``layouts.json``: ``{name: {"fans": [[x, y], ...], "outlet_height_m": h}}``.

Heights in the files are above the fan outlet plane (``z_fan_m``); positions are
arena-frame metres. ``read_measurements`` validates everything a fit relies on and
raises InputError naming the file, the row or field, what was expected and what
was found.
"""

from __future__ import annotations

import csv
import json
import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from nausicaa.arena.geometry import HALL, NET_VOLUME
from nausicaa.core.errors import InputError

GRID_FILE = "grid.csv"
TIMESERIES_FILE = "timeseries.csv"
LAYOUTS_FILE = "layouts.json"
GRID_COLUMNS = ("layout", "plane", "z_fan_m", "x_m", "y_m", "w_mean_mps", "sigma_mps")
TIMESERIES_COLUMNS = ("layout", "plane", "z_fan_m", "x_m", "y_m", "sample", "t_s", "w_mps")
THESIS_GRID_FILES = {"single": "single_fan_grid.csv", "four": "four_fan_grid.csv"}

# The smallest plane a per-plane surrogate can be fitted to: the four-fan harmonic
# model has 9 parameters per fan, and a plane must at least over-determine one fan.
MIN_POINTS_PER_PLANE = 10
# Points closer than this are the same point (the survey grid is 0.4 m or coarser).
SAME_POINT_TOLERANCE_M = 1e-6


class FanLayout(BaseModel):
    """Fan centres (arena frame, m) and the height of the fan outlet plane above the floor."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    fans: tuple[tuple[float, float], ...] = Field(min_length=1)
    outlet_height_m: float = Field(gt=0.0, lt=HALL.hi[2])

    @property
    def centres(self) -> np.ndarray:
        """(F, 2) fan centres."""
        return np.asarray(self.fans, dtype=float)


@dataclass(frozen=True, eq=False)
class Grid:
    """Mean vertical velocity at surveyed points; sigma_mps is NaN where the file left it empty."""

    layout: np.ndarray
    plane: np.ndarray
    z_fan_m: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    w_mean_mps: np.ndarray
    sigma_mps: np.ndarray

    columns = GRID_COLUMNS

    def __len__(self) -> int:
        return len(self.layout)

    def where(self, mask: np.ndarray) -> "Grid":
        return Grid(**{name: getattr(self, name)[mask] for name in self.columns})

    @property
    def xy(self) -> np.ndarray:
        return np.column_stack([self.x_m, self.y_m])

    @property
    def has_sigma(self) -> np.ndarray:
        return np.isfinite(self.sigma_mps)


@dataclass(frozen=True, eq=False)
class TimeSeries:
    """Point records: sample index, time and vertical velocity at a surveyed point."""

    layout: np.ndarray
    plane: np.ndarray
    z_fan_m: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    sample: np.ndarray
    t_s: np.ndarray
    w_mps: np.ndarray

    columns = TIMESERIES_COLUMNS

    def __len__(self) -> int:
        return len(self.layout)

    def where(self, mask: np.ndarray) -> "TimeSeries":
        return TimeSeries(**{name: getattr(self, name)[mask] for name in self.columns})

    @classmethod
    def empty(cls) -> "TimeSeries":
        return cls(**_empty_columns(TIMESERIES_COLUMNS))


@dataclass(frozen=True, eq=False)
class Measurements:
    """A validated updraft survey: grid, point time series and fan layouts."""

    grid: Grid
    timeseries: TimeSeries
    layouts: dict[str, FanLayout]

    def layout_names(self) -> list[str]:
        """Layouts surveyed in grid.csv, in order of first appearance."""
        return list(dict.fromkeys(self.grid.layout.tolist()))

    def for_layout(self, name: str) -> "Measurements":
        if name not in self.layouts:
            raise KeyError(f"no layout {name!r}; surveyed layouts are {', '.join(self.layout_names())}")
        return Measurements(
            grid=self.grid.where(self.grid.layout == name),
            timeseries=self.timeseries.where(self.timeseries.layout == name),
            layouts={name: self.layouts[name]},
        )

    def planes(self, name: str) -> list[tuple[str, float]]:
        """(plane, z_fan_m) of a layout, lowest first."""
        rows = self.grid.layout == name
        pairs = dict(zip(self.grid.plane[rows].tolist(), self.grid.z_fan_m[rows].tolist()))
        return sorted(pairs.items(), key=lambda pair: pair[1])


# -- reading --------------------------------------------------------------------------------


def read_measurements(folder: Path | str) -> Measurements:
    """Read and validate grid.csv, timeseries.csv and layouts.json from a folder."""
    folder = Path(folder)
    grid = _read_grid(folder / GRID_FILE)
    timeseries = _read_timeseries(folder / TIMESERIES_FILE)
    layouts = read_layouts(folder / LAYOUTS_FILE)
    return validated(grid, timeseries, layouts, source=folder)


def read_thesis_updraft(folder: Path | str) -> Measurements:
    """The thesis data folder: single_fan_grid.csv and four_fan_grid.csv, layouts.json, no time series."""
    folder = Path(folder)
    present = [folder / name for name in THESIS_GRID_FILES.values() if (folder / name).is_file()]
    if not present:
        expected = " or ".join(THESIS_GRID_FILES.values())
        raise InputError(f"{folder}: no thesis updraft grid found (expected {expected})")
    grid = _concatenate([_read_grid(path) for path in present])
    layouts = read_layouts(folder / LAYOUTS_FILE)
    return validated(grid, TimeSeries.empty(), layouts, source=folder)


def read_layouts(path: Path) -> dict[str, FanLayout]:
    if not path.is_file():
        raise InputError(f"{path}: layouts file not found")
    try:
        raw = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise InputError(f"{path}: not valid JSON ({exc})") from None
    if not isinstance(raw, dict) or not raw:
        raise InputError(f"{path}: expected a non-empty mapping of layout name to {{fans, outlet_height_m}}")
    layouts = {}
    for name, value in raw.items():
        try:
            layouts[name] = FanLayout.model_validate(value)
        except ValidationError as exc:
            error = exc.errors()[0]
            field = ".".join(str(part) for part in error["loc"]) or "<layout>"
            raise InputError(
                f"{path}: layout {name!r}, field {field}: {error['msg'].lower()}; found {error.get('input')!r}"
            ) from None
    return layouts


def validated(grid: Grid, timeseries: TimeSeries, layouts: dict[str, FanLayout], source: Path) -> Measurements:
    """Cross-file checks; returns the Measurements or raises InputError."""
    grid_file, series_file, layouts_file = source / GRID_FILE, source / TIMESERIES_FILE, source / LAYOUTS_FILE
    if len(grid) == 0:
        raise InputError(f"{grid_file}: no rows; a survey needs at least one plane of points")
    _check_layouts_known(grid.layout, layouts, grid_file, layouts_file)
    _check_layouts_known(timeseries.layout, layouts, series_file, layouts_file)
    _check_fans_inside_arena(layouts, layouts_file)
    _check_points_inside_hall(grid, layouts, grid_file)
    _check_one_height_per_plane(grid.layout, grid.plane, grid.z_fan_m, grid_file)
    _check_no_duplicate_points(grid, grid_file)
    _check_plane_sizes(grid, grid_file)
    _check_sigma(grid, timeseries, grid_file)
    _check_one_height_per_plane(timeseries.layout, timeseries.plane, timeseries.z_fan_m, series_file)
    _check_no_duplicate_samples(timeseries, series_file)
    return Measurements(grid=grid, timeseries=timeseries, layouts=layouts)


def _read_grid(path: Path) -> Grid:
    rows = _read_rows(path, GRID_COLUMNS)
    text = {name: np.array([row[name] for row in rows], dtype=str) for name in ("layout", "plane")}
    numbers = {
        name: _numeric_column(rows, name, path, allow_empty=(name == "sigma_mps"))
        for name in ("z_fan_m", "x_m", "y_m", "w_mean_mps", "sigma_mps")
    }
    return Grid(**text, **numbers)


def _read_timeseries(path: Path) -> TimeSeries:
    rows = _read_rows(path, TIMESERIES_COLUMNS)
    text = {name: np.array([row[name] for row in rows], dtype=str) for name in ("layout", "plane")}
    numbers = {name: _numeric_column(rows, name, path) for name in ("z_fan_m", "x_m", "y_m", "t_s", "w_mps")}
    sample = _numeric_column(rows, "sample", path)
    if not np.all(sample == np.round(sample)):
        row = int(np.flatnonzero(sample != np.round(sample))[0])
        raise InputError(f"{path}: row {row + 2}, column sample: expected an integer; found {sample[row]!r}")
    return TimeSeries(**text, **numbers, sample=sample.astype(int))


def _read_rows(path: Path, columns: Sequence[str]) -> list[dict[str, str]]:
    if not path.is_file():
        raise InputError(f"{path}: file not found (a measurements folder holds {GRID_FILE}, {TIMESERIES_FILE}, {LAYOUTS_FILE})")
    with open(path, newline="") as handle:
        reader = csv.DictReader(handle)
        header = reader.fieldnames or []
        missing = [name for name in columns if name not in header]
        if missing:
            raise InputError(
                f"{path}: missing column{'s' if len(missing) > 1 else ''} {', '.join(missing)}; "
                f"expected columns {', '.join(columns)}; found {', '.join(header) or 'no header'}"
            )
        rows = list(reader)
    for index, row in enumerate(rows):
        for name in ("layout", "plane"):
            if not (row[name] or "").strip():
                raise InputError(f"{path}: row {index + 2}, column {name}: expected a name; found an empty cell")
    return rows


def _numeric_column(rows: list[dict[str, str]], name: str, path: Path, allow_empty: bool = False) -> np.ndarray:
    values = np.empty(len(rows))
    for index, row in enumerate(rows):
        cell = (row[name] or "").strip()
        values[index] = _parse_number(cell, name, index, path, allow_empty)
    return values


def _parse_number(cell: str, name: str, index: int, path: Path, allow_empty: bool) -> float:
    where = f"{path}: row {index + 2}, column {name}"
    if cell == "" and allow_empty:
        return math.nan
    if cell == "":
        what = "missing height" if name == "z_fan_m" else "missing value"
        raise InputError(f"{where}: {what}; expected a number, found an empty cell")
    try:
        value = float(cell)
    except ValueError:
        raise InputError(f"{where}: expected a number; found {cell!r}") from None
    if not math.isfinite(value):
        raise InputError(f"{where}: expected a finite number; found {cell!r} (NaN or infinite values are not allowed)")
    return value


def _concatenate(grids: list[Grid]) -> Grid:
    return Grid(**{name: np.concatenate([getattr(g, name) for g in grids]) for name in GRID_COLUMNS})


def _empty_columns(columns: Sequence[str]) -> dict[str, np.ndarray]:
    text = {"layout", "plane"}
    return {
        name: np.array([], dtype=str) if name in text else np.array([], dtype=int if name == "sample" else float)
        for name in columns
    }


# -- checks ---------------------------------------------------------------------------------


def _check_layouts_known(names: np.ndarray, layouts: dict[str, FanLayout], data_file: Path, layouts_file: Path) -> None:
    unknown = sorted(set(names.tolist()) - set(layouts))
    if unknown:
        raise InputError(
            f"{data_file}: layout {unknown[0]!r} is referenced but missing from {layouts_file} "
            f"(which declares {', '.join(sorted(layouts)) or 'no layouts'})"
        )


def _check_fans_inside_arena(layouts: dict[str, FanLayout], layouts_file: Path) -> None:
    lo, hi = np.asarray(NET_VOLUME.lo[:2]), np.asarray(NET_VOLUME.hi[:2])
    for name, layout in layouts.items():
        for index, centre in enumerate(layout.centres):
            if np.any(centre < lo) or np.any(centre > hi):
                raise InputError(
                    f"{layouts_file}: layout {name!r}, fans[{index}] = ({centre[0]:g}, {centre[1]:g}) m is outside the arena; "
                    f"expected x in [{lo[0]:g}, {hi[0]:g}] m and y in [{lo[1]:g}, {hi[1]:g}] m (the net volume)"
                )


def _check_points_inside_hall(grid: Grid, layouts: dict[str, FanLayout], grid_file: Path) -> None:
    outlet = np.array([layouts[name].outlet_height_m for name in grid.layout])
    points = np.column_stack([grid.x_m, grid.y_m, grid.z_fan_m + outlet])
    outside = ~HALL.contains(points)
    if outside.any():
        row = int(np.flatnonzero(outside)[0])
        x, y, z = points[row]
        raise InputError(
            f"{grid_file}: row {row + 2}: point ({x:g}, {y:g}) m at arena height {z:g} m is outside the hall "
            f"{HALL.lo} to {HALL.hi} m"
        )


def _check_one_height_per_plane(layout: np.ndarray, plane: np.ndarray, z: np.ndarray, path: Path) -> None:
    seen: dict[tuple[str, str], float] = {}
    for index, key in enumerate(zip(layout.tolist(), plane.tolist())):
        height = seen.setdefault(key, float(z[index]))
        if abs(height - z[index]) > SAME_POINT_TOLERANCE_M:
            raise InputError(
                f"{path}: row {index + 2}: plane {key[1]!r} of layout {key[0]!r} has z_fan_m {z[index]:g}, "
                f"but earlier rows of that plane have {height:g}; expected one height per plane"
            )


def _check_no_duplicate_points(grid: Grid, grid_file: Path) -> None:
    keys = _point_keys(grid.layout, grid.plane, grid.x_m, grid.y_m)
    first: dict[tuple, int] = {}
    for index, key in enumerate(keys):
        if key in first:
            raise InputError(
                f"{grid_file}: rows {first[key] + 2} and {index + 2} are the same point "
                f"(layout {key[0]!r}, plane {key[1]!r}, x {grid.x_m[index]:g} m, y {grid.y_m[index]:g} m); "
                "expected each point once per plane (average repeated readings before writing the grid)"
            )
        first[key] = index


def _check_no_duplicate_samples(series: TimeSeries, series_file: Path) -> None:
    keys = _point_keys(series.layout, series.plane, series.x_m, series.y_m)
    first: dict[tuple, int] = {}
    for index, (key, sample) in enumerate(zip(keys, series.sample.tolist())):
        full = key + (sample,)
        if full in first:
            raise InputError(
                f"{series_file}: rows {first[full] + 2} and {index + 2} repeat sample {sample} of the same point "
                f"(layout {key[0]!r}, plane {key[1]!r}, x {series.x_m[index]:g} m, y {series.y_m[index]:g} m)"
            )
        first[full] = index


def _point_keys(layout, plane, x, y) -> list[tuple]:
    grid_x = np.round(np.asarray(x) / SAME_POINT_TOLERANCE_M).astype(np.int64).tolist()
    grid_y = np.round(np.asarray(y) / SAME_POINT_TOLERANCE_M).astype(np.int64).tolist()
    return list(zip(layout.tolist(), plane.tolist(), grid_x, grid_y))


def _check_plane_sizes(grid: Grid, grid_file: Path) -> None:
    counts = Counter(zip(grid.layout.tolist(), grid.plane.tolist()))
    for (layout, plane), count in counts.items():
        if count < MIN_POINTS_PER_PLANE:
            raise InputError(
                f"{grid_file}: plane {plane!r} of layout {layout!r} has {count} point{'s' if count != 1 else ''}; "
                f"expected at least {MIN_POINTS_PER_PLANE} to fit a surrogate on it"
            )


def _check_sigma(grid: Grid, series: TimeSeries, grid_file: Path) -> None:
    given = grid.has_sigma
    if np.any(grid.sigma_mps[given] <= 0.0):
        row = int(np.flatnonzero(given & (grid.sigma_mps <= 0.0))[0])
        raise InputError(f"{grid_file}: row {row + 2}, column sigma_mps: expected a positive fluctuation level; found {grid.sigma_mps[row]:g}")
    for name in np.unique(grid.layout[~given]).tolist():
        if not np.any(series.layout == name):
            row = int(np.flatnonzero(~given & (grid.layout == name))[0])
            raise InputError(
                f"{grid_file}: row {row + 2}, column sigma_mps is empty and layout {name!r} has no point time series "
                f"in {TIMESERIES_FILE}; expected either sigma_mps on every row or time series to derive it from (eq. 4.3)"
            )


# -- writing --------------------------------------------------------------------------------


def write_measurements(measurements: Measurements, folder: Path | str) -> Path:
    """Write grid.csv, timeseries.csv and layouts.json; read_measurements reads them back exactly."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    _write_table(folder / GRID_FILE, measurements.grid)
    _write_table(folder / TIMESERIES_FILE, measurements.timeseries)
    layouts = {name: layout.model_dump(mode="json") for name, layout in measurements.layouts.items()}
    (folder / LAYOUTS_FILE).write_text(json.dumps(layouts, indent=2) + "\n")
    return folder


def _write_table(path: Path, table: Grid | TimeSeries) -> None:
    columns = [getattr(table, name) for name in table.columns]
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(table.columns)
        for row in zip(*(column.tolist() for column in columns)):
            writer.writerow([_cell(value) for value in row])


def _cell(value) -> str:
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(value)
    return str(value)
