"""Named effect terms: the registry, validation, and what each built-in effect does to the plant."""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.core.errors import ParamsError
from nausicaa.dynamics import ConstantCommand, Faces, GaussianUpdraft, registered_effects, rollout, state_vector
from nausicaa.dynamics.linearise import derivative
from nausicaa.dynamics.packing import pack_plant

STATE = state_vector(x=2.0, y=2.0, z=1.5, phi=0.1, theta=0.05, u=5.5, v=0.4, w=0.5, p=0.3, q=-0.2, r=0.4,
                     delta_a=0.05, delta_e=-0.1, delta_r=0.02)


def test_the_registry_lists_the_built_in_effects():
    names = set(registered_effects())
    assert {"residual_coefficient", "aileron_neutral_offset", "elevator_neutral_offset", "rudder_neutral_offset",
            "surface_neutral_offset", "effectiveness_scale", "extra_command_delay", "extra_state_delay",
            "actuator_lag_scale", "span_gradient_roll"} <= names


def test_an_unknown_effect_is_a_params_error_listing_the_known_ones(plant):
    with pytest.raises(ParamsError, match=r"effects\[0\]: unknown effect 'aileron_offset'.*aileron_neutral_offset"):
        plant.with_effects({"name": "aileron_offset", "value": 0.02})


def test_an_effect_field_of_the_wrong_type_is_a_params_error_naming_it(plant):
    with pytest.raises(ParamsError, match=r"effect 'residual_coefficient': feature: input should be 'bias'"):
        plant.with_effects({"name": "residual_coefficient", "target": "Cl", "feature": "gamma", "value": 0.1})


def test_a_residual_coefficient_effect_is_the_same_as_calibrating_that_coefficient(plant):
    by_effect = plant.with_effects({"name": "residual_coefficient", "target": "Cl", "feature": "beta",
                                    "regime": "all", "value": -0.05})
    by_calibration = plant.with_updates({"residuals": {"roll_attached": {"beta": -0.05}}})
    dcmd = np.array([0.05, -0.1, 0.02])
    assert np.array_equal(derivative(by_effect, STATE, dcmd), derivative(by_calibration, STATE, dcmd))
    assert not np.array_equal(derivative(by_effect, STATE, dcmd), derivative(plant, STATE, dcmd))


def test_an_aileron_neutral_offset_moves_where_the_surface_settles(plant):
    offset = plant.in_vacuum().with_effects({"name": "aileron_neutral_offset", "value": 0.026})
    result = rollout(offset, state_vector(z=50.0, u=6.0), duration=1.0, faces=Faces.unbounded())
    assert result.final_state[0, 12] == pytest.approx(0.026, rel=1e-6)
    assert result.final_state[0, 13] == 0.0


def test_an_effectiveness_scale_is_the_same_as_the_control_multiplier(plant):
    scaled = plant.with_effects({"name": "effectiveness_scale", "axis": "elevator", "value": 0.5})
    multiplied = plant.with_updates({"control": {"effectiveness_multiplier": [1.0, 0.5, 1.0]}})
    dcmd = np.zeros(3)
    assert np.array_equal(derivative(scaled, STATE, dcmd), derivative(multiplied, STATE, dcmd))


def test_extra_delays_and_lag_scales_change_the_timing(plant):
    packed = pack_plant(plant.with_effects({"name": "extra_command_delay", "value": 0.01},
                                           {"name": "extra_state_delay", "value": 0.005},
                                           {"name": "actuator_lag_scale", "value": 2.0, "axis": "rudder"}))
    assert packed.actuator.command_delay_s == pytest.approx(plant.timing.command_delay_s + 0.01)
    assert packed.actuator.state_delay_s == pytest.approx(plant.timing.state_delay_s + 0.005)
    assert packed.actuator.tau_s == pytest.approx([0.0505, 0.0505, 0.101])


def test_a_span_gradient_roll_effect_rolls_toward_the_side_with_more_lift(plant):
    updraft = GaussianUpdraft(centre_xy=(2.5, 2.25), peak_mps=2.0, radius_m=0.15)
    x0 = state_vector(x=2.0, y=2.0, z=1.5, u=4.0, w=0.5)
    command = ConstantCommand((0.0, -0.2, 0.0))
    base = rollout(plant, x0, command, updraft, duration=0.3, faces=Faces.unbounded())
    strong = plant.with_effects({"name": "span_gradient_roll", "value": 0.5})
    rolled = rollout(strong, x0, command, updraft, duration=0.3, faces=Faces.unbounded())
    zero = rollout(plant.with_effects({"name": "span_gradient_roll", "value": 0.0}), x0, command, updraft,
                   duration=0.3, faces=Faces.unbounded())
    assert rolled.final_state[0, 3] > base.final_state[0, 3]  # this truth effect rolls into the updraft
    assert np.array_equal(zero.final_state, base.final_state)


def test_a_newly_registered_effect_type_adds_its_loads(plant):
    # test_pitch_moment_bias is registered from outside the package (conftest.py), as the twin will do.
    biased = plant.with_effects({"name": "test_pitch_moment_bias", "newton_metres": 0.003})
    dcmd = np.zeros(3)
    change = derivative(biased, STATE, dcmd) - derivative(plant, STATE, dcmd)
    assert change[10] == pytest.approx(0.003 / plant.inertia.Iyy)
    assert np.abs(np.delete(change, 10)).max() < 1e-12
