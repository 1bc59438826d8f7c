"""Mass, CG and inertia of the as-built glider against Table E.22 (thesis App. E.5)."""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.airframe import Component, mass_properties
from nausicaa.airframe.thesis_tables import TABLE_E22, TABLE_F1_F2
from nausicaa.core.errors import ParamsError
from nausicaa.core.params import validate_params
from nausicaa.airframe.task import AirframeParams


def test_component_list_reproduces_the_ballasted_mass_of_table_e22(as_built):
    assert as_built.mass_kg == pytest.approx(TABLE_E22["mass_kg"], rel=5e-3)
    assert as_built.mass_kg == pytest.approx(0.148558, abs=1e-9)  # the component masses sum to 148.558 g


def test_cg_matches_table_e22_within_half_a_percent(as_built):
    assert as_built.cg_x_from_le_m == pytest.approx(TABLE_F1_F2["cg_x_from_le_m"], rel=5e-3)
    assert as_built.cg_z_from_rod_m == pytest.approx(TABLE_F1_F2["cg_z_from_rod_m"], rel=5e-3)
    assert as_built.cg_x_from_le_m == pytest.approx(TABLE_E22["cg_x_from_le_m"], rel=5e-3)
    assert abs(as_built.cg_build_m[1]) < 1e-12


@pytest.mark.parametrize("axis", ["Ixx", "Iyy", "Izz"])
def test_principal_inertias_are_within_ten_percent_of_table_e22(as_built, axis):
    ours = getattr(as_built.inertia, axis)
    print(f"{axis}: ours {ours:.4e}, thesis {TABLE_E22[axis]:.4e}, {100 * (ours / TABLE_E22[axis] - 1):+.2f} %")
    assert ours == pytest.approx(TABLE_E22[axis], rel=0.10)


def test_product_of_inertia_has_the_thesis_sign_and_order_of_magnitude(as_built):
    ixz = as_built.inertia.Ixz
    assert np.sign(ixz) == np.sign(TABLE_E22["Ixz"])
    assert 0.1 < ixz / TABLE_E22["Ixz"] < 10.0
    assert abs(as_built.Ixy) < 1e-12 and abs(as_built.Iyz) < 1e-12  # a mirror-symmetric airframe


def test_point_masses_alone_fall_well_short_of_the_roll_and_yaw_inertia(as_built):
    # Why the surfaces, spar, tapes and boom are distributed bodies: lumped, they miss a third of Ixx.
    assert as_built.lumped_inertia.Ixx < 0.75 * TABLE_E22["Ixx"]
    assert as_built.lumped_inertia.Izz < 0.85 * TABLE_E22["Izz"]
    assert as_built.inertia.Ixx > as_built.lumped_inertia.Ixx


def test_a_cuboid_has_the_textbook_inertia_about_its_centre():
    box = Component(name="box", mass_g=120.0, location_cm=(0.0, 0.0, 0.0), extent_m=(0.1, 0.5, 0.02))
    inertia = mass_properties([box]).inertia
    assert inertia.Ixx == pytest.approx(0.12 * (0.5**2 + 0.02**2) / 12)
    assert inertia.Iyy == pytest.approx(0.12 * (0.1**2 + 0.02**2) / 12)
    assert inertia.Izz == pytest.approx(0.12 * (0.1**2 + 0.5**2) / 12)


def test_dihedral_tilts_a_panel_so_it_gains_a_product_of_inertia_only_on_one_side():
    panel = dict(name="panel", mass_g=10.0, extent_m=(0.05, 0.4, 0.004), dihedral_deg=10.0)
    ballast = Component(name="ballast", mass_g=50.0, location_cm=(-10.0, 0.0, 5.0))
    one = mass_properties([ballast, Component(location_cm=(0.0, 20.0, 0.0), **panel)])
    pair = mass_properties([ballast, Component(location_cm=(0.0, 20.0, 0.0), mirrored=True, **panel)])
    # The tilted panel's own inertia couples y and z; a mirrored pair cancels it (its centres add
    # their own lumped y-z product, which the mirror image cancels too).
    gamma = np.radians(10.0)
    span, normal = np.array([np.cos(gamma), -np.sin(gamma)]), np.array([np.sin(gamma), np.cos(gamma)])
    own = 0.01 / 12 * ((0.05**2 + 0.004**2) * np.outer(span, span) + (0.05**2 + 0.4**2) * np.outer(normal, normal))
    cg = np.array(one.cg_build_m)
    lumped = -(0.01 * (0.2 - cg[1]) * (0.0 - cg[2]) + 0.05 * (0.0 - cg[1]) * (0.05 - cg[2]))
    assert one.Iyz == pytest.approx(own[0, 1] + lumped, rel=1e-9)
    assert abs(pair.Iyz) < 1e-15


def test_negative_masses_remove_material():
    block = Component(name="block", mass_g=10.0, location_cm=(0.0, 0.0, 0.0), extent_m=(0.02, 0.02, 0.02))
    hole = Component(name="hole", mass_g=-2.0, location_cm=(1.0, 0.0, 0.0))
    mp = mass_properties([block, hole])
    assert mp.mass_kg == pytest.approx(0.008)
    assert mp.cg_build_m[0] == pytest.approx(-0.002 * 0.01 / 0.008)


def test_a_mirrored_part_on_the_centreline_is_a_params_error_naming_it(airframe_params):
    data = airframe_params.model_dump(mode="json")
    data["components"][0] = {"name": "battery", "mass_g": 9.38, "location_cm": [2.4, 0, 1.6], "mirrored": True}
    with pytest.raises(ParamsError, match=r"components\.0.*battery.*mirrored pair needs a non-zero y"):
        validate_params(AirframeParams, data, "params/airframe.yaml")


def test_a_misspelt_component_field_is_a_params_error(airframe_params):
    data = airframe_params.model_dump(mode="json")
    data["components"][1]["mass_kg"] = 0.0089
    with pytest.raises(ParamsError, match=r"components\.1\.mass_kg: unknown field"):
        validate_params(AirframeParams, data, "params/airframe.yaml")
