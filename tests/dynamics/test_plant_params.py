"""PlantParams: loading from the airframe artefact, updates from calibration, variants, and clear errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from nausicaa.core.errors import InputError, ParamsError
from nausicaa.dynamics import PlantParams, Strip, TimingParams
from nausicaa.dynamics.packing import pack_plant
from nausicaa.dynamics.residuals import ResidualParams


def test_a_plant_loads_from_the_airframe_json_files(plant, tmp_path):
    mass = {"mass_kg": plant.mass_kg, "inertia": plant.inertia.model_dump(), "cg_build_m": [0.1, 0, 0]}
    strips = {"strips": [s.model_dump() for s in plant.strips]}
    (tmp_path / "mass_properties.json").write_text(json.dumps(mass))
    (tmp_path / "strips.json").write_text(json.dumps(strips))
    loaded = PlantParams.from_airframe(tmp_path / "mass_properties.json", tmp_path / "strips.json",
                                       residuals={"cm_attached": 0.1})
    assert loaded.strips == plant.strips and loaded.inertia == plant.inertia
    assert loaded.residuals.cm_attached == 0.1 and loaded.residuals.cm_transition == ResidualParams().cm_transition


def test_missing_airframe_fields_and_unreadable_files_are_input_errors(plant, tmp_path):
    with pytest.raises(InputError, match="missing field 'inertia'"):
        PlantParams.from_airframe({"mass_kg": 0.15}, {"strips": []})
    with pytest.raises(InputError, match=r"nowhere\.json: cannot read mass_properties"):
        PlantParams.from_airframe(tmp_path / "nowhere.json", {"strips": []})


def test_calibration_updates_merge_into_the_plant_and_bad_values_name_the_field(plant):
    calibrated = plant.with_updates({"residuals": {"cm_attached": 0.09}, "timing": {"actuator_tau_s": 0.06}})
    assert calibrated.residuals.cm_attached == 0.09 and calibrated.timing.actuator_tau_s == (0.06, 0.06, 0.06)
    with pytest.raises(ParamsError, match=r"aero\.rho_kgpm3: expected input should be greater than or equal to 0"):
        plant.with_updates({"aero": {"rho_kgpm3": -1.0}})
    with pytest.raises(ParamsError, match=r"residuals\.cm_atached: unknown field"):
        plant.with_updates({"residuals": {"cm_atached": 0.09}})
    with pytest.raises(ParamsError, match="aileron_limits_deg"):
        plant.with_updates({"control": {"aileron_limits_deg": [-19.3, 21.5]}})


def test_the_default_residuals_are_the_accepted_thesis_calibration():
    r = ResidualParams()
    assert (r.cm_attached, r.cm_transition, r.cm_post_stall, r.cmq_post_stall) == (0.11310, 0.05712, 0.07586, 4.0)
    assert r.side_force_attached.beta == -1.98 and r.yaw_attached.beta == -0.0343
    assert r.side_force_transition.r_hat == -3.00 and r.yaw_transition.p_hat == -0.146
    assert r.rbf["Cl.r_hat"] == (-0.460, 0.0, 0.0)
    assert len(r.terms()) == 12
    with pytest.raises(ValueError, match="rbf key 'Cq.beta'"):
        ResidualParams(rbf={"Cq.beta": (0.0, 0.0, 0.0)})


def test_a_randomised_plant_scales_mass_and_inertia_and_moves_the_strips_with_the_cg(plant):
    variant = plant.scaled(mass_scale=1.05, inertia_scale=(0.92, 1.0, 1.08), cg_offset_m=(0.01, 0.0, -0.005))
    assert variant.mass_kg == pytest.approx(1.05 * plant.mass_kg)
    assert variant.inertia.Ixx == pytest.approx(0.92 * plant.inertia.Ixx) and variant.inertia.Ixz == plant.inertia.Ixz
    shift = np.array(variant.strips[0].position_m) - np.array(plant.strips[0].position_m)
    assert shift == pytest.approx([-0.01, 0.0, 0.005])


def test_a_plant_in_vacuum_has_no_aerodynamic_loads(plant):
    packed = pack_plant(plant.in_vacuum())
    from nausicaa.dynamics import batch

    out = np.ones((1, 6))
    x = np.zeros(15)
    x[6:12] = (6.0, 1.0, 0.5, 1.0, -1.0, 0.5)
    batch.loads(x[None], np.ones((1, 25, 3)), packed.scalars[None], packed.strips[None], packed.terms[None],
                np.array([0]), np.array([0]), out)
    assert np.all(out == 0.0)


def test_strips_must_have_unit_perpendicular_directions(plant):
    fields = plant.strips[0].model_dump()
    with pytest.raises(ValueError, match="span_direction must be a unit vector"):
        Strip(**{**fields, "span_direction": (0.0, 2.0, 0.0)})
    with pytest.raises(ValueError, match="normal must be perpendicular"):
        Strip(**{**fields, "normal": (0.0, 1.0, 0.0), "span_direction": (0.0, 1.0, 0.0)})


def test_timing_accepts_one_time_constant_for_all_surfaces():
    assert TimingParams(actuator_tau_s=0.08).actuator_tau_s == (0.08, 0.08, 0.08)
    with pytest.raises(ValueError, match="actuator_tau_s must be positive"):
        TimingParams(actuator_tau_s=(0.05, 0.0, 0.05))


def test_a_plant_with_effects_round_trips_through_json(plant):
    calibrated = plant.with_effects({"name": "aileron_neutral_offset", "value": 0.026},
                                    {"name": "residual_coefficient", "target": "Cn", "feature": "r_hat", "value": -0.01})
    again = PlantParams.model_validate_json(calibrated.model_dump_json())
    assert again == calibrated
    assert [e.name for e in again.bound_effects()] == ["aileron_neutral_offset", "residual_coefficient"]
