"""The measurements format: round trip, the thesis adapter, and clear errors for bad input."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from nausicaa.core.errors import InputError
from nausicaa.updraft.measurements import read_measurements, read_thesis_updraft, write_measurements

from updraft_helpers import synthetic_survey


@pytest.fixture()
def folder(tmp_path):
    return write_measurements(synthetic_survey(), tmp_path / "measurements")


def rewrite_grid(folder, edit):
    """Apply edit(rows) to grid.csv's rows (dicts) and write them back."""
    path = folder / "grid.csv"
    with open(path, newline="") as handle:
        reader = csv.DictReader(handle)
        columns, rows = reader.fieldnames, list(reader)
    rows, columns = edit(rows, list(columns))
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)


def same(rows, columns):
    return rows, columns


def test_write_then_read_gives_back_the_same_survey(folder):
    original = synthetic_survey()
    again = read_measurements(folder)
    for name in original.grid.columns:
        np.testing.assert_array_equal(getattr(again.grid, name), getattr(original.grid, name))
    assert again.layouts == original.layouts
    assert len(again.timeseries) == 0


def test_time_series_survive_the_round_trip(tmp_path):
    from nausicaa.updraft.measurements import TimeSeries

    base = synthetic_survey()
    n = 15
    series = TimeSeries(
        layout=np.array(["single"] * n), plane=np.array(["z020"] * n), z_fan_m=np.full(n, 0.2),
        x_m=np.full(n, 4.6), y_m=np.full(n, 2.4), sample=np.arange(n), t_s=np.arange(n, dtype=float),
        w_mps=np.linspace(3.0, 4.0, n),
    )
    from nausicaa.updraft.measurements import Measurements

    folder = write_measurements(Measurements(base.grid, series, base.layouts), tmp_path / "m")
    again = read_measurements(folder)
    np.testing.assert_array_equal(again.timeseries.w_mps, series.w_mps)
    np.testing.assert_array_equal(again.timeseries.sample, series.sample)


def test_thesis_folder_reads_both_layouts_on_seven_planes(thesis_updraft_dir):
    data = read_thesis_updraft(thesis_updraft_dir)
    assert data.layout_names() == ["single", "four"]
    for name in ("single", "four"):
        assert [z for _, z in data.planes(name)] == [0.2, 0.35, 0.5, 0.75, 1.1, 1.6, 2.2]
        assert int(np.sum(data.grid.layout == name)) == 1365
    assert np.all(data.grid.has_sigma)


def test_missing_column_is_named(folder):
    rewrite_grid(folder, lambda rows, cols: ([{k: v for k, v in r.items() if k != "w_mean_mps"} for r in rows], [c for c in cols if c != "w_mean_mps"]))
    with pytest.raises(InputError, match=r"grid.csv: missing column w_mean_mps"):
        read_measurements(folder)


def test_nan_value_is_refused_with_its_row_and_column(folder):
    def edit(rows, cols):
        rows[4]["w_mean_mps"] = "nan"
        return rows, cols

    rewrite_grid(folder, edit)
    with pytest.raises(InputError, match=r"row 6, column w_mean_mps: expected a finite number; found 'nan'"):
        read_measurements(folder)


def test_missing_height_is_named(folder):
    def edit(rows, cols):
        rows[0]["z_fan_m"] = ""
        return rows, cols

    rewrite_grid(folder, edit)
    with pytest.raises(InputError, match=r"row 2, column z_fan_m: missing height"):
        read_measurements(folder)


def test_two_heights_in_one_plane_are_refused(folder):
    def edit(rows, cols):
        rows[3]["z_fan_m"] = "0.9"
        return rows, cols

    rewrite_grid(folder, edit)
    with pytest.raises(InputError, match=r"plane 'z020' of layout 'single' has z_fan_m 0.9.*one height per plane"):
        read_measurements(folder)


def test_duplicated_point_names_both_rows(folder):
    def edit(rows, cols):
        rows[7]["x_m"], rows[7]["y_m"] = rows[2]["x_m"], rows[2]["y_m"]
        return rows, cols

    rewrite_grid(folder, edit)
    with pytest.raises(InputError, match=r"rows 4 and 9 are the same point"):
        read_measurements(folder)


def test_layout_missing_from_layouts_json_is_named(folder):
    (folder / "layouts.json").write_text(json.dumps({"other": {"fans": [[4.2, 2.4]], "outlet_height_m": 0.33}}))
    with pytest.raises(InputError, match=r"layout 'single' is referenced but missing from .*layouts.json"):
        read_measurements(folder)


def test_fan_centre_outside_the_arena_is_refused(folder):
    (folder / "layouts.json").write_text(json.dumps({"single": {"fans": [[9.5, 2.4]], "outlet_height_m": 0.33}}))
    with pytest.raises(InputError, match=r"fans\[0\] = \(9.5, 2.4\) m is outside the arena"):
        read_measurements(folder)


def test_plane_with_too_few_points_is_refused(folder):
    rewrite_grid(folder, lambda rows, cols: ([r for r in rows if r["plane"] != "z050"] + [r for r in rows if r["plane"] == "z050"][:4], cols))
    with pytest.raises(InputError, match=r"plane 'z050' of layout 'single' has 4 points; expected at least 10"):
        read_measurements(folder)


def test_empty_sigma_without_time_series_is_refused(folder):
    def edit(rows, cols):
        rows[0]["sigma_mps"] = ""
        return rows, cols

    rewrite_grid(folder, edit)
    with pytest.raises(InputError, match=r"sigma_mps is empty and layout 'single' has no point time series"):
        read_measurements(folder)


def test_non_numeric_cell_is_quoted(folder):
    def edit(rows, cols):
        rows[1]["x_m"] = "four"
        return rows, cols

    rewrite_grid(folder, edit)
    with pytest.raises(InputError, match=r"row 3, column x_m: expected a number; found 'four'"):
        read_measurements(folder)


def test_malformed_layout_names_the_field(folder):
    (folder / "layouts.json").write_text(json.dumps({"single": {"fans": [[4.2, 2.4]], "outlet_height_m": -1}}))
    with pytest.raises(InputError, match=r"layout 'single', field outlet_height_m"):
        read_measurements(folder)


def test_missing_file_is_named(folder):
    (folder / "timeseries.csv").unlink()
    with pytest.raises(InputError, match=r"timeseries.csv: file not found"):
        read_measurements(folder)
