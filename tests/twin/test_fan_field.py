"""The truth fan field: the facts of section 4.2, the extra physics the surrogates lack, the protocol."""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.twin.fans import FanField, FanFieldParams, StillAir, preset_fans, random_fans
from nausicaa.twin.turbulence import ModeSpectrum, RandomModes

OUTLET = 0.33


def field(layout: str = "single", **changes) -> FanField:
    return FanField(FanFieldParams(fans=preset_fans(layout), **changes))


def radial_profile(f: FanField, z_fan: float, azimuth_deg: float = 0.0, centre=(4.2, 2.4)) -> tuple[np.ndarray, np.ndarray]:
    r = np.linspace(0.0, 1.5, 151)
    a = np.radians(azimuth_deg)
    points = np.column_stack([centre[0] + r * np.cos(a), centre[1] + r * np.sin(a), np.full_like(r, OUTLET + z_fan)])
    return r, f.mean_velocity(points)[:, 2]


@pytest.mark.parametrize("z_fan", [0.2, 0.35, 0.5, 0.75, 1.1, 1.6, 2.2])
def test_the_single_fan_ring_peak_lies_off_the_fan_axis(z_fan):
    r, w = radial_profile(field(), z_fan)
    assert r[np.argmax(w)] > 0.25
    assert w[0] < 0.6 * w.max()


def test_the_ring_peak_falls_and_the_ring_spreads_with_height():
    f = field()
    peaks, radii = [], []
    for z_fan in (0.35, 0.75, 1.6, 2.2):
        ring = [radial_profile(f, z_fan, azimuth) for azimuth in range(0, 360, 15)]
        peaks.append(max(w.max() for _, w in ring))
        radii.append(np.mean([r[np.argmax(w)] for r, w in ring]))
    assert np.all(np.diff(peaks) < 0)
    assert radii[-1] > radii[0]


def test_the_ring_is_not_axisymmetric():
    f = field()
    peaks = [radial_profile(f, 0.75, azimuth)[1].max() for azimuth in range(0, 360, 10)]
    assert max(peaks) > 1.2 * min(peaks)


def test_the_truth_carries_swirl_and_radial_outflow_the_surrogates_do_not_model():
    f = field()
    on_ring = np.array([[4.2 + 0.5, 2.4, OUTLET + 0.5]])  # east of the axis
    u, v, w = f.mean_velocity(on_ring)[0]
    assert w > 2.0
    assert v > 0.3, "counter-clockwise swirl points north east of the axis"
    assert u > 0.0, "the spreading ring carries air outward"
    reversed_fans = tuple(fan.model_copy(update={"rotation": -1}) for fan in preset_fans("single"))
    assert FanField(FanFieldParams(fans=reversed_fans)).mean_velocity(on_ring)[0, 1] == pytest.approx(-v)


def test_merging_lifts_the_air_between_fans_and_a_lone_fan_has_none():
    between = np.array([[4.2, 2.4, OUTLET + z] for z in (0.35, 1.1, 2.2)])
    four = field("four")
    merged = four._merged_lift(between, four._jets(between))
    assert np.all(merged > 0.2)
    lone = field("single")
    assert np.all(lone._merged_lift(between, lone._jets(between)) == 0.0)


def test_raising_the_outlet_strengthens_the_low_updraft_and_delays_its_decay():
    near_core = lambda h: field(outlet_height_m=h).mean_velocity(np.array([[4.6, 2.4, h + z] for z in (0.2, 1.6)]))[:, 2]
    low, base, high = near_core(0.245), near_core(0.330), near_core(0.425)
    assert low[0] < base[0] < high[0]
    assert low[1] / low[0] < high[1] / high[0]


def test_a_slower_fan_blows_weaker():
    point = np.array([[4.6, 2.4, OUTLET + 0.35]])
    assert field(speed_rpm=8800).mean_velocity(point)[0, 2] < field().mean_velocity(point)[0, 2]


def test_turbulence_is_strongest_near_the_cores_and_matches_the_thesis_levels():
    single, four = field("single"), field("four")
    planes = np.array([0.2, 0.35, 0.5, 0.75, 1.1, 1.6])
    near = single.sigma(np.column_stack([np.full(6, 4.6), np.full(6, 2.4), OUTLET + planes]))[:, 2]
    off = single.sigma(np.column_stack([np.full(6, 3.8), np.full(6, 1.6), OUTLET + planes]))[:, 2]
    assert np.all(near > off)
    assert 0.26 <= near.min() and near.max() <= 0.45  # thesis: 0.26-0.41 m/s near-core
    assert 0.08 <= off.min() and off.max() <= 0.32  # thesis: 0.09-0.30 m/s off-core
    four_near = four.sigma(np.array([[3.4, 3.6, OUTLET + 0.35]]))[0, 2]
    four_between = four.sigma(np.array([[4.2, 2.4, OUTLET + 0.35]]))[0, 2]
    assert four_near == pytest.approx(0.87, abs=0.15)  # thesis: 0.87 m/s at four-fan point 1
    assert four_between == pytest.approx(0.15, abs=0.08)  # thesis: 0.15 m/s at point 4


def test_velocity_follows_the_wind_field_protocol():
    f = field("four")
    rng = np.random.default_rng(1)
    points = rng.uniform((1.0, 0.0, 0.4), (6.6, 4.4, 3.5), size=(7, 24, 3))
    t = np.linspace(0.0, 3.0, 7)
    w = f.velocity(points, t)
    assert w.shape == (7, 24, 3) and np.isfinite(w).all()
    assert np.array_equal(f.velocity(points, t), w), "the world is a pure function of (p, t)"
    assert np.array_equal(field("four").velocity(points, t), w), "same seed, same air"
    assert not np.array_equal(f.velocity(points, t + 5.0), w), "the air changes with time"
    assert f.velocity(points[0], 0.5).shape == (24, 3)
    with pytest.raises(ValueError, match="do not match"):
        f.velocity(points, np.zeros(3))


def test_sampled_turbulence_has_the_declared_level_and_correlation_time():
    f = field()
    point = np.array([4.6, 2.4, OUTLET + 0.5])
    t = np.arange(0.0, 4000.0, 2.0)  # samples far apart in time are nearly independent
    samples = f.velocity(np.broadcast_to(point, (len(t), 3)), t)[:, 2]
    assert samples.std() == pytest.approx(f.sigma(point)[2], rel=0.15)
    assert samples.mean() == pytest.approx(f.mean_velocity(point)[2], abs=0.05)


def test_random_modes_decorrelate_over_their_correlation_time():
    spectrum = ModeSpectrum(correlation_time_s=0.5, n_modes=256)
    modes = RandomModes(spectrum, seed=3, components=1)
    t = np.arange(0.0, 2000.0, 0.05)
    n = modes(np.zeros((len(t), 3)), t)[:, 0]
    lag = lambda k: np.corrcoef(n[:-k], n[k:])[0, 1]
    assert n.std() == pytest.approx(1.0, rel=0.15)
    assert lag(2) > 0.8  # 0.1 s: still correlated
    assert abs(lag(40)) < 0.15  # 2 s: gone


def test_random_layouts_are_spaced_and_still_air_is_still():
    fans = random_fans(4, np.random.default_rng(0))
    centres = np.array([(f.x_m, f.y_m) for f in fans])
    distances = np.linalg.norm(centres[:, None] - centres[None], axis=-1)[np.triu_indices(4, 1)]
    assert np.all(distances >= 0.5)
    assert np.all(StillAir().velocity(np.ones((3, 24, 3)), np.zeros(3)) == 0.0)


def test_the_calibration_recovers_a_known_field_from_its_own_grid():
    from nausicaa.twin.calibrate import SurveyedLayout, fit_mean_field
    from nausicaa.twin.fans import JetShape
    from nausicaa.twin.survey import THESIS_GRID_X_M, THESIS_GRID_Y_M, THESIS_PLANES_M

    truth = field()
    z, x, y = (a.ravel() for a in np.meshgrid(THESIS_PLANES_M, THESIS_GRID_X_M, THESIS_GRID_Y_M, indexing="ij"))
    w = truth.mean_velocity(np.column_stack([x, y, z + OUTLET]))[:, 2]
    grid = SurveyedLayout(preset_fans("single"), OUTLET, x, y, z, w)
    start = FanFieldParams(jet=JetShape(peak_mps=5.0, decay_height_m=1.5, ring_radius_m=0.38, thickness_growth=0.2))
    fitted, fans = fit_mean_field([grid], start, fit_merging=False)
    refit = FanField(fitted.model_copy(update={"fans": fans[0]})).mean_velocity(grid.points)[:, 2]
    for plane in THESIS_PLANES_M:
        rows = z == plane
        assert refit[rows].max() == pytest.approx(w[rows].max(), rel=0.05)
    assert np.sqrt(np.mean((refit - w) ** 2)) < 0.1
