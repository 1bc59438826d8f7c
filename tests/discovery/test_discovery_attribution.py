"""Attribution on synthetic data with a known answer: sparse selection, bootstrap over throws, FDR control."""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.discovery.attribution import AttributionSettings, Design, attribute, benjamini_hochberg


def synthetic(true: dict[int, float], candidates: int = 20, throws: int = 24, samples: int = 150,
              throw_effect: float = 0.0, seed: int = 0) -> Design:
    """Residuals = X beta + noise, per throw; optionally a per-throw random offset in the coefficients."""
    rng = np.random.default_rng(seed)
    beta = np.zeros(candidates)
    for j, value in true.items():
        beta[j] = value
    y, X = [], []
    for _ in range(throws):
        x = rng.normal(size=(samples, candidates)) + 0.5 * rng.normal(size=(samples, 1))  # correlated columns
        b = beta + throw_effect * rng.normal(size=candidates)
        y.append(x @ b + rng.normal(size=samples))
        X.append(x)
    return Design(y=y, X=X, scale=np.ones(6))


NAMES = [f"c{j}" for j in range(20)]


def test_the_true_terms_are_selected_ranked_first_and_their_intervals_cover_them():
    truth = {3: 0.4, 11: -0.25, 17: 0.15}
    covered, proportions = 0, []
    for seed in range(10):
        result = attribute(synthetic(truth, seed=seed), NAMES, AttributionSettings(bootstrap_draws=300))
        assert set(result.rank()[:3]) == set(truth)
        assert all(result.support[j] and result.q_value[j] < 1e-4 for j in truth)
        covered += sum(result.low[j] <= value <= result.high[j] for j, value in truth.items())
        significant = result.significant(0.05)
        proportions.append(significant[[j for j in range(20) if j not in truth]].sum() / significant.sum())
    print(f"\n95 % intervals covering the truth: {covered} of 30; false-discovery proportion per seed: "
          f"{np.round(proportions, 2)}")
    assert covered >= 25
    assert np.mean(proportions) <= 0.1  # the FDR of 0.05, with ten seeds' sampling slack


def test_with_no_true_term_nothing_survives_the_false_discovery_control():
    found = [int(attribute(synthetic({}, seed=s), NAMES, AttributionSettings(bootstrap_draws=200)).significant(0.05).sum())
             for s in range(5)]
    print("\nsignificant candidates per seed:", found)
    assert sum(found) <= 1


def test_the_bootstrap_over_throws_widens_the_interval_when_throws_disagree():
    steady = attribute(synthetic({3: 0.4}), NAMES, AttributionSettings(bootstrap_draws=300))
    varying = attribute(synthetic({3: 0.4}, throw_effect=0.2), NAMES, AttributionSettings(bootstrap_draws=300))
    width = lambda r: r.high[3] - r.low[3]  # noqa: E731
    print(f"\ninterval width: {width(steady):.3f} with consistent throws, {width(varying):.3f} when they disagree")
    assert width(varying) > 3 * width(steady)


def test_benjamini_hochberg_matches_the_textbook_example():
    p = np.array([0.01, 0.04, 0.03, 0.005, 0.5])
    # sorted 0.005, 0.01, 0.03, 0.04, 0.5 -> 0.025, 0.025, 0.05, 0.05, 0.5
    np.testing.assert_allclose(benjamini_hochberg(p), [0.025, 0.05, 0.05, 0.025, 0.5])


def test_a_candidate_no_throw_excites_is_reported_but_not_tested():
    data = synthetic({3: 0.4})
    for block in data.X:
        block[:, 5] = 0.0
    result = attribute(data, NAMES, AttributionSettings(bootstrap_draws=200))
    assert not result.excited[5] and np.isnan(result.coefficient[5]) and result.q_value[5] == 1.0
    assert result.rank()[-1] == 5 or not result.excited[result.rank()[-1]]
    assert result.support[3]


def test_too_few_throws_for_cross_validation_is_a_clear_error():
    with pytest.raises(ValueError, match="at least two training throws"):
        attribute(synthetic({3: 0.4}, throws=1), NAMES)
