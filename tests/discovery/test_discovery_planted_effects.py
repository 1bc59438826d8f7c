"""Issue 8's claims on data with an undeclared effect in it: the virtual arena with planted truth effects.

The "calibrated plant" is the twin's prior plant; the data are launches of that plant plus the
planted effects (ideal command chain, the twin's realistic Vicon: pose noise, latency, dropped
frames, the lab's filtered estimator). Sizes are ones a user would care about: 1.5° of aileron
offset, 30 ms of extra latency, a Cn_β error of +0.02 (the model's total Cn_β is of that order),
roll damping 25 % weaker (Cl_p of about -0.45 in the model, +0.12), a C_m bias of 0.015 and the
twin's default ground effect.
"""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.discovery.discover import discover
from discovery_support import expected, split, twin_throws

SIX = {
    "aileron_neutral_offset": np.radians(1.5),
    "cn_beta_error": 0.02,
    "cl_p_error": 0.12,
    "extra_command_delay": 0.03,
    "pitch_moment_bias": 0.015,
    "ground_effect": 0.5,
}
MORE = {"rudder_effectiveness_scale": 0.7, "extra_drag": 0.01, "elevator_neutral_offset": -0.012}


def run(plant, planted: dict, seed: int, per_block: int):
    train, heldout = split(twin_throws(planted, seed=seed, per_block=per_block))
    return discover(plant, train, heldout)


def summary(result) -> str:
    top = result.ranked[0]
    fall = 1.0 - result.after.replay_error / result.before.replay_error
    return (f"found {result.found}; top {top.name} {top.coefficient:.4g} [{top.low:.4g}, {top.high:.4g}] "
            f"q {top.q_value:.2g}; held-out replay error {result.before.replay_error:.3g} -> "
            f"{result.after.replay_error:.3g} ({fall:.0%}); mean {result.before.replay_score:.3g} -> "
            f"{result.after.replay_score:.3g}")


def assert_found_ranked_first_and_sized(result, planted: dict) -> None:
    (name, truth), = expected(planted).items()
    assert result.ranked[0].name == name
    assert list(result.found) == [name]
    assert result.found[name] == pytest.approx(truth, rel=0.25)
    assert result.after.replay_error <= 0.7 * result.before.replay_error


def test_a_pitching_moment_bias_is_ranked_first_found_sized_within_25_percent_and_fixes_the_replay(plant):
    planted = {"pitch_moment_bias": 0.015}
    result = run(plant, planted, seed=5, per_block=12)
    print("\n" + summary(result))
    assert_found_ranked_first_and_sized(result, planted)
    assert result.after.equation_rms["M"] < 0.3 * result.before.equation_rms["M"]


def test_with_no_undeclared_effect_nothing_is_found(plant):
    for seed in (100, 101):
        result = run(plant, {}, seed=seed, per_block=12)
        significant = [r.name for r in result.candidates if r.q_value <= 0.05]
        print(f"\nseed {seed}: found {result.found}; significant before the held-out test: {significant}")
        assert result.found == {}


@pytest.mark.slow
@pytest.mark.parametrize("name", list(SIX) + list(MORE))
def test_each_planted_effect_is_ranked_first_found_sized_within_25_percent_and_fixes_the_replay(plant, name):
    planted = {name: {**SIX, **MORE}[name]}
    result = run(plant, planted, seed=11, per_block=20)
    print(f"\n{name}: {summary(result)}")
    assert_found_ranked_first_and_sized(result, planted)


@pytest.mark.slow
def test_with_no_undeclared_effect_nothing_is_found_in_at_least_nine_of_ten_seeds(plant):
    clean = 0
    for seed in range(10):
        result = run(plant, {}, seed=200 + seed, per_block=20)
        significant = [r.name for r in result.candidates if r.q_value <= 0.05]
        print(f"\nseed {200 + seed}: found {result.found}; significant before the held-out test: {significant}")
        clean += not result.found
    assert clean >= 9


@pytest.mark.slow
@pytest.mark.parametrize("pair", [("aileron_neutral_offset", "extra_command_delay"),
                                  ("pitch_moment_bias", "ground_effect"),
                                  ("cn_beta_error", "cl_p_error")])
def test_two_planted_effects_at_once_are_both_found(plant, pair):
    planted = {name: SIX[name] for name in pair}
    result = run(plant, planted, seed=21, per_block=20)
    print(f"\n{pair}: {summary(result)}")
    for name, truth in expected(planted).items():
        assert name in result.found
        assert result.found[name] == pytest.approx(truth, rel=0.25)
    assert result.after.replay_error <= 0.7 * result.before.replay_error
