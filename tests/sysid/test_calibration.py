"""System identification: toward the truth where the data can see, at the prior where it cannot."""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.sysid.calibrate import Calibrator, CalibrationSettings, Candidate, conservative_pareto_choice, heldout_report
from nausicaa.sysid.metrics import THESIS_TABLE_F8
from nausicaa.sysid.parameters import by_name, thesis_parameters

from sysid_support import PLANTED

SETTINGS = CalibrationSettings(
    lateral_candidates=[["Cl_beta_attached", "Cn_beta_attached"], ["Cl_p_hat_attached", "Cn_r_hat_attached"]],
    max_evaluations=20,
)


@pytest.fixture(scope="module")
def twin_calibration(twin_records, prior_plant):
    return Calibrator(prior_plant, SETTINGS).calibrate(twin_records)


def truth_of(name: str, prior: float) -> float:
    """The value of a calibrated parameter that the planted truth effects correspond to."""
    if name == "Cn_beta_attached":
        return prior + PLANTED["cn_beta_error"]
    if name == "gamma_r_attached":
        return prior * PLANTED["rudder_effectiveness_scale"]
    if name in ("Cm_att", "Cm_tr"):
        return prior + PLANTED["pitch_moment_bias"]  # the bias acts in every regime, these in theirs
    return prior


def test_calibration_moves_the_identifiable_parameters_toward_their_truth(twin_calibration):
    print("\nparameter            prior      truth      estimate")
    for name in ("Cm_att", "Cn_beta_attached", "gamma_r_attached"):
        prior, estimate = twin_calibration.estimates[name]
        truth = truth_of(name, prior)
        print(f"{name:20s} {prior:+.5f}  {truth:+.5f}  {estimate:+.5f}")
        assert abs(estimate - truth) < 0.5 * abs(prior - truth), name


def test_parameters_the_data_cannot_identify_stay_near_their_priors(twin_calibration):
    sd = {p.name: p.prior_sd for p in thesis_parameters()}
    planted = {"Cm_att", "Cm_tr", "Cn_beta_attached", "gamma_r_attached"}
    for name, (prior, estimate) in twin_calibration.estimates.items():
        if name not in planted:
            assert abs(estimate - prior) < sd[name], f"{name}: {prior} -> {estimate} (prior sd {sd[name]})"


def test_calibration_lowers_the_heldout_replay_error(twin_calibration):
    before, after = heldout_report(twin_calibration, SETTINGS.weights)
    print("\nmetric            prior model   calibrated")
    for key in THESIS_TABLE_F8:
        print(f"{key:18s} {before[key]:10.4f} {after[key]:10.4f}")
    assert after["heldout_score"] < 0.5 * before["heldout_score"]
    assert after["dy_mae_m"] < before["dy_mae_m"]


def test_the_heldout_records_are_never_used_for_fitting(twin_calibration):
    train = {r.id for r in twin_calibration.train + twin_calibration.pulse_train}
    heldout = {r.id for r in twin_calibration.heldout + twin_calibration.pulse_heldout}
    assert train and heldout and not train & heldout
    assert {r.session for r in twin_calibration.heldout} <= {r.session for r in twin_calibration.train}


def test_every_accepted_candidate_preserves_the_heldout_longitudinal_replay(twin_calibration):
    prior = next(c for c in twin_calibration.candidates if c.stage == "prior")
    chosen = [c for c in twin_calibration.candidates if c.chosen and not c.stage.startswith("surface")]
    assert len(chosen) == 1
    assert chosen[0].heldout["longitudinal"] <= prior.heldout["longitudinal"]


def candidate(name, longitudinal, lateral, theta):
    return Candidate("joint", [name] if theta is not None else [], np.array([theta] if theta is not None else []),
                     0.0, {"score": longitudinal + lateral, "longitudinal": longitudinal, "lateral": lateral})


def test_the_pareto_choice_is_the_least_moved_of_the_near_best_lateral_candidates(prior_plant):
    prior_cn = by_name(thesis_parameters(), ["Cn_beta_attached"])
    base = prior_plant
    value = float(-0.0343)
    candidates = [
        candidate("Cn_beta_attached", 1.0, 2.0, value + 0.001),  # near-best lateral, barely moved: chosen
        candidate("Cn_beta_attached", 1.0, 1.95, value + 0.2),  # best lateral, moved far
        candidate("Cn_beta_attached", 1.5, 0.1, value),  # degrades the longitudinal replay: inadmissible
        candidate("Cn_beta_attached", 1.0, 3.0, value),  # dominated
    ]
    chosen = conservative_pareto_choice(candidates, 1.0, CalibrationSettings(), prior_cn, base)
    assert chosen is candidates[0]
    assert not candidates[2].accepted


def test_a_data_set_without_neutral_launches_gives_a_clear_error(twin_records, prior_plant):
    pulses_only = [r for r in twin_records if r.case.startswith("pr30")]
    with pytest.raises(ValueError, match="at least 2 usable neutral launches"):
        Calibrator(prior_plant, SETTINGS).calibrate(pulses_only)


@pytest.mark.thesis_data
def test_the_real_thesis_launches_calibrate_and_report_table_f8(real_calibration_records):
    from nausicaa.airframe.task import AirframeParams
    from nausicaa.airframe.mass import mass_properties
    from nausicaa.airframe.surfaces import strip_table
    from nausicaa.core.params import load_params
    from nausicaa.dynamics.plant import PlantParams
    from sysid_support import REPO

    params = load_params(AirframeParams, REPO / "params/airframe.yaml")
    mass = mass_properties(params.components)
    base = PlantParams.from_airframe(mass, strip_table(params.surfaces, mass.cg_build_m))
    calibration = Calibrator(base, CalibrationSettings()).calibrate(real_calibration_records)
    before, after = heldout_report(calibration, CalibrationSettings().weights)
    print(f"\n{len(calibration.train)} train, {len(calibration.heldout)} held-out neutral launches")
    print("metric            prior model   calibrated     thesis")
    for key, thesis in THESIS_TABLE_F8.items():
        print(f"{key:18s} {before[key]:10.4f} {after[key]:10.4f} {thesis:10.4f}")
    assert np.isfinite(after["heldout_score"])
    assert after["heldout_score"] <= before["heldout_score"]  # accepted only if preserved or improved
