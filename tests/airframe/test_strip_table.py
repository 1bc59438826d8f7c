"""The generated strip table against Tables F.3, F.5 and F.6."""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.airframe import ControlSurface, LiftingSurface, flap_effectiveness, strip_table
from nausicaa.airframe.thesis_tables import TABLE_F3_STRIP_AREA_M2, TABLE_F5_POSITIONS, TABLE_F5_SURFACES, TABLE_F6


def test_there_are_12_wing_8_horizontal_tail_and_4_vertical_tail_strips(strips):
    assert strips.surfaces() == {"wing": 12, "horizontal tail": 8, "vertical tail": 4}
    assert [s.surface for s in strips.strips] == TABLE_F5_SURFACES


def test_strip_centres_match_table_f5_within_a_millimetre(strips):
    ours = np.array([s.position_m for s in strips.strips])
    difference = np.abs(ours - np.array(TABLE_F5_POSITIONS))
    print(f"largest strip-centre difference: {1000 * difference.max():.3f} mm")
    assert difference.max() < 1e-3


def test_span_directions_and_normals_match_table_f6_within_a_hundredth(strips):
    for index, (strip, (span, normal, _, _)) in enumerate(zip(strips.strips, TABLE_F6), start=1):
        assert np.abs(np.array(strip.span_direction) - span).max() < 0.01, f"strip {index} span direction"
        assert np.abs(np.array(strip.normal) - normal).max() < 0.01, f"strip {index} normal"


def test_control_vectors_and_flap_scales_match_table_f6(strips):
    for index, (strip, (_, _, control, flap_scale)) in enumerate(zip(strips.strips, TABLE_F6), start=1):
        assert strip.control == tuple(float(c) for c in control), f"strip {index} control vector"
        assert strip.flap_scale == pytest.approx(flap_scale, abs=5e-4), f"strip {index} flap scale"


def test_strip_areas_match_table_f3(strips):
    for strip in strips.strips:
        assert strip.area_m2 == pytest.approx(TABLE_F3_STRIP_AREA_M2[strip.surface], rel=5e-3)


def test_strip_areas_add_up_to_the_surface_areas(strips):
    area = {}
    for strip in strips.strips:
        area[strip.surface] = area.get(strip.surface, 0.0) + strip.area_m2
    assert area["wing"] == pytest.approx(0.764 * 0.165)
    assert area["horizontal tail"] == pytest.approx(0.364 * 0.091)
    assert area["vertical tail"] == pytest.approx(0.119 * 0.059)


def test_thin_aerofoil_flap_effectiveness_gives_the_listed_flap_scales():
    assert flap_effectiveness(0.30) == pytest.approx(0.661, abs=5e-4)
    assert flap_effectiveness(0.35) == pytest.approx(0.707, abs=5e-4)
    assert flap_effectiveness(0.999) == pytest.approx(1.0, abs=1e-3)


def test_strips_follow_the_cg():
    # The same surface about a CG 1 cm further aft sits 1 cm further forward in body axes.
    fin = LiftingSurface(name="fin", orientation="vertical", strips=2, chord_m=0.1, span_m=0.2,
                         root_leading_edge_build_m=(0.4, 0.0, 0.0), cd0=0.05, oswald_e=0.3,
                         control=ControlSurface(axis="rudder", chord_fraction=0.3))
    a = strip_table([fin], (0.10, 0.0, 0.0))
    b = strip_table([fin], (0.11, 0.0, 0.0))
    shift = np.array(b.strips[0].position_m) - np.array(a.strips[0].position_m)
    assert shift == pytest.approx([0.01, 0.0, 0.0])
    assert a.strips[0].position_m == pytest.approx((0.10 - 0.4 - 0.025, 0.0, -0.05))


def test_an_odd_strip_count_on_a_horizontal_surface_is_refused():
    with pytest.raises(ValueError, match="even strip count"):
        LiftingSurface(name="wing", orientation="horizontal", strips=5, chord_m=0.1, span_m=0.5,
                       root_leading_edge_build_m=(0, 0, 0), cd0=0.05, oswald_e=0.3)
