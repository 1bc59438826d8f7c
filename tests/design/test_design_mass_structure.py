"""The mass model, tip-deflection penalties, hinge moments and geometry against the thesis tables."""

from __future__ import annotations

import math

import casadi
import numpy
import pytest

from nausicaa.design.geometry import Geometry, wing_stations
from nausicaa.design.hinge import flap_hinge_derivatives
from nausicaa.design.mass import combine, mass_properties, point
from nausicaa.design.params import Limits, Planform
from nausicaa.design.structure import softplus, tip_deflection

from design_support import THESIS_GEOMETRY


def thesis_geometry(params) -> Geometry:
    return Geometry(*THESIS_GEOMETRY, planform=params.planform)


def test_mass_of_the_table_5_1_geometry_is_the_thesis_117_5_g(params):
    props = mass_properties(thesis_geometry(params), params.materials, params.onboard)
    assert props.mass * 1000 == pytest.approx(117.5, rel=0.005)


def test_surfaces_mounts_and_glue_groups_reproduce_table_E13(params):
    groups = mass_properties(thesis_geometry(params), params.materials, params.onboard).groups
    grams = {name: 1000 * value for name, value in groups.items()}
    assert grams["Wing and tail surfaces"] == pytest.approx(29.68, abs=0.01)
    assert grams["Mounts and joiners"] == pytest.approx(18.22, abs=0.01)
    assert grams["Spar, tape, and slot"] == pytest.approx(9.70, rel=0.02)
    bare = sum(v for k, v in grams.items() if k != "Glue allowance")
    assert grams["Glue allowance"] == pytest.approx(0.08 * bare)


def test_body_station_shift_puts_the_table_5_1_cg_at_table_E11(params):
    props = mass_properties(thesis_geometry(params), params.materials, params.onboard)
    assert props.x_cg == pytest.approx(0.1137, abs=2e-4)
    assert props.x_cg / THESIS_GEOMETRY[1] == pytest.approx(0.691, abs=0.002)  # Table 5.3: 69.1% MAC


def test_mass_model_gives_the_same_numbers_on_casadi_symbols(params):
    symbols = casadi.MX.sym("g", 5)
    symbolic = mass_properties(Geometry(*[symbols[i] for i in range(5)], planform=params.planform), params.materials, params.onboard)
    function = casadi.Function("mass", [symbols], [casadi.vertcat(symbolic.mass, symbolic.x_cg, symbolic.Ixx)])
    numeric = mass_properties(thesis_geometry(params), params.materials, params.onboard)
    assert numpy.asarray(function(THESIS_GEOMETRY)).ravel() == pytest.approx([numeric.mass, numeric.x_cg, numeric.Ixx], rel=1e-12)


def test_a_mirrored_point_pair_has_roll_inertia_two_m_y_squared():
    props = combine([point("a", "g", 0.004, 0.1, 0.2, 0.0), point("b", "g", 0.004, 0.1, 0.2, 0.0)])
    assert props.Ixx == pytest.approx(2 * 0.004 * 0.2**2)
    assert props.Iyy == pytest.approx(0.0, abs=1e-15) and props.x_cg == pytest.approx(0.1)


def test_the_tip_deflection_is_the_uniform_load_cantilever_formula():
    result = tip_deflection(load_per_span=1.5, half_span=0.375, stiffness=0.46, limits=Limits())
    assert result.deflection == pytest.approx(1.5 * 0.375**4 / (8 * 0.46))
    assert result.allowed == pytest.approx(0.08 * 0.375)


@pytest.mark.parametrize(
    "ratio, half_span, weight, thesis_term",
    [(0.272, 0.750 / 2, 2.152, 1.311), (0.140, 0.3656 / 2, 0.07831, 0.117)],
    ids=["wing", "horizontal tail"],
)
def test_softplus_penalty_turns_table_E16_ratios_into_table_E14_terms(ratio, half_span, weight, thesis_term):
    limits = Limits()
    allowed = limits.deflection_allowance * half_span
    penalty = softplus(ratio * allowed - allowed, limits.softplus_sharpness_per_m) / allowed
    assert weight * penalty == pytest.approx(thesis_term, rel=0.01)


def test_softplus_stays_finite_far_from_zero():
    assert softplus(1e3, 25.0) == pytest.approx(1e3)
    assert 0.0 <= softplus(-1e3, 25.0) < 1e-12
    assert math.isfinite(softplus(1e6, 25.0))


def test_a_full_chord_flap_has_the_flat_plate_leading_edge_moment():
    c_h_alpha, c_h_delta = flap_hinge_derivatives(0.9999)
    assert c_h_alpha == pytest.approx(math.pi / 2, rel=1e-3)
    assert c_h_delta == pytest.approx(math.pi / 2, rel=1e-3)


def test_wing_cross_sections_break_at_the_aileron_ends_of_table_E8():
    stations = wing_stations(Planform())
    assert len(stations) == 7
    assert stations[0] == 0.0 and stations[-1] == pytest.approx(1.0)
    assert any(math.isclose(s, 0.30) for s in stations) and any(math.isclose(s, 0.85) for s in stations)


def test_tail_volumes_and_boom_of_the_table_5_1_design_match_tables_5_1_and_E12(params):
    g = thesis_geometry(params)
    assert g.htail_volume() == pytest.approx(0.647, abs=0.001)
    assert g.vtail_volume() == pytest.approx(0.030, abs=0.0005)
    assert g.boom_length == pytest.approx(0.564, abs=0.001)
    assert g.span == pytest.approx(0.7616, abs=1e-4)
    assert g.wing_area == pytest.approx(0.1254, abs=1e-4)
