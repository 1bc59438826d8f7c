"""What discovery added to the dynamics package: a batched state derivative and a model ground-effect term."""

from __future__ import annotations

import numpy as np

from nausicaa.dynamics.linearise import derivative, frozen_wind, state_derivatives
from nausicaa.dynamics.packing import pack_plant
from nausicaa.dynamics.rollout import air_data
from nausicaa.dynamics.wind import GaussianUpdraft
from nausicaa.twin.glider import GroundEffect as TruthGroundEffect


def random_states(n: int, seed: int = 7) -> np.ndarray:
    rng = np.random.default_rng(seed)
    x = np.zeros((n, 15))
    x[:, 0:3] = rng.uniform([1.5, 1.0, 0.2], [6.0, 3.5, 2.0], (n, 3))
    x[:, 3:6] = rng.uniform(-0.5, 0.5, (n, 3))
    x[:, 6] = rng.uniform(3.0, 7.0, n)
    x[:, 7:9] = rng.uniform(-1.0, 1.5, (n, 2))
    x[:, 9:12] = rng.uniform(-2.0, 2.0, (n, 3))
    x[:, 12:15] = rng.uniform(-0.3, 0.3, (n, 3))
    return x


def test_state_derivatives_equal_derivative_row_by_row_with_load_effects_and_wind(plant):
    with_loads = plant.with_effects({"name": "ground_effect", "value": 0.7}, {"name": "span_gradient_roll", "value": 0.4})
    packed = pack_plant(with_loads)
    states = random_states(40)
    dcmd = np.random.default_rng(3).uniform(-0.3, 0.3, (40, 3))
    updraft = GaussianUpdraft(centre_xy=(4.0, 2.4), peak_mps=1.5, radius_m=0.6)
    batched = state_derivatives(packed, states, dcmd, updraft, t=0.3)
    one_by_one = np.stack([derivative(packed, x, d, frozen_wind(packed, x, updraft, 0.3), 0.3) for x, d in zip(states, dcmd)])
    np.testing.assert_allclose(batched, one_by_one, rtol=1e-12, atol=1e-12)
    still = state_derivatives(with_loads, states, dcmd)
    np.testing.assert_allclose(still, np.stack([derivative(packed, x, d) for x, d in zip(states, dcmd)]), rtol=1e-12,
                               atol=1e-12)


def test_the_model_ground_effect_has_the_form_of_the_virtual_arenas_truth_term(plant):
    model = plant.with_effects({"name": "ground_effect", "value": 0.5})
    packed = pack_plant(model)
    states = random_states(25)
    view = type("View", (), {"scalars": packed.scalars[None], "strips": packed.strips[None],
                             "plant_of": np.zeros(25, dtype=np.int64)})
    air = air_data(states, np.zeros((25, packed.strips.shape[0] + 1, 3)), 0.0, view, np.arange(25))
    ours = packed.load_effects[0].term.loads(packed.load_effects[0].params, air)
    truth = TruthGroundEffect().loads(TruthGroundEffect.Params(value=0.5), air)
    # The twin's lift slope takes Table F.3's aspect ratio 4.63; the model's b_ref / c_ref = 4.6303.
    np.testing.assert_allclose(ours, truth, rtol=1e-4, atol=1e-15)
    assert np.abs(ours[:, 2]).max() > 0.0
