"""The virtual anemometer survey shows the facts of section 4.2 and writes the measurements format."""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.twin.survey import (
    SAMPLING_POINTS,
    THESIS_PLANES_M,
    SurveyCase,
    SurveyProcedure,
    survey,
    thesis_cases,
)
from nausicaa.updraft.measurements import read_measurements, read_thesis_updraft, write_measurements

SINGLE_CENTRE = (4.2, 2.4)


@pytest.fixture(scope="module")
def campaign():
    return survey(thesis_cases(), seed=0)


def plane(grid, layout, z_fan):
    rows = (grid.layout == layout) & np.isclose(grid.z_fan_m, z_fan)
    return grid.x_m[rows], grid.y_m[rows], grid.w_mean_mps[rows]


def plane_summary(grid, layout, z_fan, centre=SINGLE_CENTRE):
    """Peak, radius of the peak, and the w-weighted mean radius within 1.2 m of the fan (the ring radius)."""
    x, y, w = plane(grid, layout, z_fan)
    r = np.hypot(x - centre[0], y - centre[1])
    near = r <= 1.2
    return w.max(), r[np.argmax(w)], float((w[near] * r[near]).sum() / w[near].sum())


def point_sigma(series, layout, point, z_fan):
    rows = (series.layout == layout) & np.isclose(series.x_m, point[0]) & np.isclose(series.y_m, point[1])
    rows &= np.isclose(series.z_fan_m, z_fan)
    return series.w_mps[rows].std(ddof=1)


def test_the_survey_covers_the_thesis_grid_and_points(campaign):
    grid, series = campaign.grid, campaign.timeseries
    assert np.sum(grid.layout == "single") == 1365 and np.sum(grid.layout == "four") == 1365
    assert np.sum((series.layout == "single") & (series.sample == 0)) == 6 * 7
    assert set(campaign.layouts) == set(thesis_cases())
    assert campaign.layouts["single_outlet_0245"].outlet_height_m == 0.245


def test_the_single_fan_peak_is_on_a_ring_off_the_fan_axis(campaign):
    for z_fan in THESIS_PLANES_M:
        peak, peak_radius, _ = plane_summary(campaign.grid, "single", z_fan)
        x, y, w = plane(campaign.grid, "single", z_fan)
        on_axis = w[np.isclose(x, SINGLE_CENTRE[0]) & np.isclose(y, SINGLE_CENTRE[1])][0]
        assert peak_radius > 0.0 and on_axis < 0.5 * peak, z_fan


def test_the_single_fan_peak_falls_with_height_as_in_section_4_2(campaign):
    peaks = {z: plane_summary(campaign.grid, "single", z)[0] for z in THESIS_PLANES_M}
    assert peaks[0.35] == pytest.approx(4.86, abs=0.5)  # thesis: 4.86 m/s at 0.35 m
    assert peaks[1.6] == pytest.approx(3.16, abs=0.5)  # thesis: 3.16 m/s at 1.60 m
    assert peaks[0.35] > peaks[0.75] > peaks[1.1] > peaks[1.6] > peaks[2.2]


def test_the_four_fan_background_between_cores_is_above_zero(campaign):
    between = [(4.2, 2.4), (4.2, 3.6), (4.2, 1.2), (3.0, 2.4), (5.4, 2.4)]
    for z_fan in THESIS_PLANES_M:
        x, y, w = plane(campaign.grid, "four", z_fan)
        for px, py in between:
            value = w[np.isclose(x, px) & np.isclose(y, py)][0]
            assert value > 0.1, (z_fan, px, py, value)


def test_time_series_sigma_is_larger_near_the_core_than_off_it(campaign):
    series = campaign.timeseries
    near, off = SAMPLING_POINTS["single"][0], SAMPLING_POINTS["single"][3]
    near_sigma = np.array([point_sigma(series, "single", near, z) for z in THESIS_PLANES_M[:-1]])
    off_sigma = np.array([point_sigma(series, "single", off, z) for z in THESIS_PLANES_M[:-1]])
    print("\nsingle fan sigma near-core", near_sigma.round(2), "off-core", off_sigma.round(2))
    assert near_sigma.mean() > 1.5 * off_sigma.mean()
    assert np.all(near_sigma[:4] > off_sigma[:4])
    four_near = point_sigma(series, "four", SAMPLING_POINTS["four"][0], 0.35)
    four_between = point_sigma(series, "four", SAMPLING_POINTS["four"][3], 0.35)
    print(f"four fans at 0.35 m: sigma near-core {four_near:.2f}, interaction {four_between:.2f} (thesis 0.87, 0.15)")
    assert four_near > 3 * four_between


def test_the_survey_is_written_in_the_measurements_format_and_reads_back(campaign, tmp_path):
    back = read_measurements(write_measurements(campaign, tmp_path))
    assert np.array_equal(back.grid.w_mean_mps, campaign.grid.w_mean_mps)
    assert np.all(np.isnan(back.grid.sigma_mps)), "sigma is left to eq. 4.3, as in the thesis"
    assert np.array_equal(back.timeseries.w_mps, campaign.timeseries.w_mps)
    assert back.layouts == campaign.layouts


def test_the_survey_is_seeded_and_reproducible():
    cases = {"single": SurveyCase(fans="single")}
    first, again, other = survey(cases, seed=4), survey(cases, seed=4), survey(cases, seed=5)
    assert np.array_equal(first.grid.w_mean_mps, again.grid.w_mean_mps)
    assert not np.array_equal(first.grid.w_mean_mps, other.grid.w_mean_mps)


def test_sample_sigma_mode_gives_each_point_a_positive_level():
    m = survey({"single": SurveyCase(fans="single", timeseries=False)}, SurveyProcedure(grid_sigma="sample"))
    assert np.all(m.grid.sigma_mps > 0)


def test_a_grid_without_point_records_needs_sample_sigma():
    with pytest.raises(ValueError, match="eq. 4.3 needs them"):
        survey({"single": SurveyCase(fans="single", timeseries=False)})


def test_the_twin_single_fan_mean_field_beside_the_measured_grid(thesis_data, campaign):
    real = read_thesis_updraft(thesis_data / "updraft")
    print("\nplane   peak real/twin (m/s)   ring radius real/twin (m)")
    for z_fan in THESIS_PLANES_M:
        real_peak, _, real_radius = plane_summary(real.grid, "single", z_fan)
        twin_peak, _, twin_radius = plane_summary(campaign.grid, "single", z_fan)
        print(f"{z_fan:5.2f}   {real_peak:5.2f} / {twin_peak:5.2f}          {real_radius:4.2f} / {twin_radius:4.2f}")
        assert twin_peak == pytest.approx(real_peak, rel=0.15), z_fan
        assert twin_radius == pytest.approx(real_radius, abs=0.15), z_fan
