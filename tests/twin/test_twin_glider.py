"""The truth glider and its instruments: the plant reproduces an exact twin, not a default one."""

from __future__ import annotations

import numpy as np
import pytest

from nausicaa.arena import LAUNCH_GATE, LAUNCH_PLANE_X
from nausicaa.dynamics.controllers import CommandSchedule
from nausicaa.dynamics.rollout import rollout
from nausicaa.flight.records import Rejection, ThrowRecord, read_mcap, read_throw_folder, write_mcap, write_throw_folder
from nausicaa.twin.airframe import thesis_glider
from nausicaa.twin.glider import DEFAULT_EFFECTS, VOCABULARY, TruthGlider
from nausicaa.twin.instruments import CommandChain, Vicon
from nausicaa.twin.launches import LaunchSpread, ThrowBlock, ThrowCampaign, fly_campaign, plan

FEW = {"n30": ThrowBlock(throws=4), "pe30": ThrowBlock(axis="elevator", amplitudes=(0.4, -0.2), throws=4)}


def records(campaign: ThrowCampaign, seed: int = 1) -> list[ThrowRecord]:
    return [r for r in fly_campaign(campaign, seed=seed) if isinstance(r, ThrowRecord)]


def replay_position_error(record: ThrowRecord) -> float:
    """Largest position difference between the record and the plant flown from its launch under its commands."""
    result = rollout(thesis_glider(), record.launch, CommandSchedule(record.command_t_s, record.commands),
                     duration=record.duration_s + 0.01, record_every=1)
    live = np.isfinite(result.states[0, :, 0])
    t, states = result.t[live], result.states[0, live]
    seen = (record.t_s >= 0.0) & (record.t_s <= result.t_end[0])
    replayed = np.column_stack([np.interp(record.t_s[seen], t, states[:, j]) for j in range(3)])
    return float(np.abs(replayed - record.states[seen, :3]).max())


@pytest.fixture(scope="module")
def exact_records():
    return records(ThrowCampaign.exact(blocks=FEW))


@pytest.fixture(scope="module")
def default_records():
    return records(ThrowCampaign(blocks=FEW))


def test_in_still_air_with_every_truth_effect_off_the_plant_reproduces_a_twin_throw(exact_records):
    assert len(exact_records) >= 6
    errors = [replay_position_error(r) for r in exact_records]
    assert max(errors) < 1e-9, errors


def test_with_the_default_truth_effects_the_plant_replay_error_is_clearly_non_zero(default_records):
    errors = np.array([replay_position_error(r) for r in default_records])
    print(f"\nplant replay of default twin throws: max position error per throw {np.round(errors, 3)} m")
    assert np.median(errors) > 0.05 and errors.min() > 0.01


# Still air: lateral gusts, ground effect and the span-gradient roll (which needs an updraft) have their own tests.
@pytest.mark.parametrize("effect", sorted(set(VOCABULARY) - {"lateral_gusts", "ground_effect", "span_gradient_roll"}))
def test_each_truth_effect_alone_changes_the_flight(effect):
    value = {"extra_command_delay": 0.03}.get(effect, 0.8 if effect.endswith("_scale") else 0.02)
    if effect.startswith(("cl_", "cn_", "cy_", "cm_")):
        value = 0.2
    block = {"pa30": ThrowBlock(axis="aileron", amplitudes=(0.6,), throws=1), "pr30": ThrowBlock(axis="rudder", amplitudes=(0.6,), throws=1),
             "pe30": ThrowBlock(axis="elevator", amplitudes=(0.4,), throws=1)}
    exact = records(ThrowCampaign.exact(blocks=block))
    planted = records(ThrowCampaign.exact(blocks=block, glider=TruthGlider(effects={effect: value})))
    moved = max(np.abs(a.states[-1, :3] - b.states[-1, :3]).max() if len(a.t_s) == len(b.t_s) else 1.0
                for a, b in zip(exact, planted))
    assert moved > 1e-4, effect


def test_ground_effect_lifts_only_near_the_floor():
    plant = TruthGlider(effects={"ground_effect": 1.0}).plant(thesis_glider())
    level = np.zeros(15)
    level[[0, 1, 6]] = (3.0, 2.2, 6.0)
    level[4] = 0.08
    low, high = level.copy(), level.copy()
    low[2], high[2] = 0.45, 3.0
    sink = lambda p, x: rollout(p, x, duration=0.1, record_every=1).states[0, -1, 8]
    base = thesis_glider()
    near_floor = sink(base, low) - sink(plant, low)
    assert near_floor > 1e-3, "near the floor the truth sinks less"
    assert abs(sink(base, high) - sink(plant, high)) < 0.01 * near_floor


def test_lateral_gusts_push_the_glider_sideways():
    block = {"n30": ThrowBlock(throws=3)}
    calm = records(ThrowCampaign.exact(blocks=block))
    gusty = records(ThrowCampaign.exact(blocks=block, glider=TruthGlider(effects={"lateral_gusts": 0.5})))
    assert max(abs(a.states[-1, 1] - b.states[-1, 1]) for a, b in zip(calm, gusty)) > 0.01


def test_an_unknown_truth_effect_is_rejected_with_the_vocabulary():
    with pytest.raises(ValueError, match="unknown truth effect 'elevator_offset'.*elevator_neutral_offset"):
        TruthGlider(effects={"elevator_offset": 0.01})


def test_some_truth_effects_are_on_by_default():
    assert TruthGlider().effects == DEFAULT_EFFECTS and len(DEFAULT_EFFECTS) >= 5
    assert TruthGlider().plant(thesis_glider()) != thesis_glider()


# -- instruments ---------------------------------------------------------------------------------


def test_the_virtual_vicon_drops_frames_adds_latency_and_noise(default_records, exact_records):
    steps = np.concatenate([np.diff(r.frame) for r in default_records])
    assert 0.1 < 1.0 - 1.0 / steps.mean() < 0.45, "the lab's hosts processed about two frames in three"
    assert all(np.all(np.diff(r.frame) == 1) for r in exact_records), "an ideal Vicon drops nothing"
    capture_phase = [r.t_s[0] for r in default_records]
    assert np.std(capture_phase) > 0.0


def test_the_vicon_delivers_duplicate_frames_and_the_processing_uses_each_once():
    vicon = Vicon(duplicate_probability=0.2)
    t = np.arange(0.0, 1.0, 0.005)
    states = np.zeros((len(t), 15))
    states[:, 0], states[:, 6] = 1.3 + 6.0 * t, 6.0
    delivered, _ = vicon.stream(t, states, 0.99, np.random.default_rng(0))
    assert np.any(np.diff(delivered.frame) == 0) and np.all(np.diff(delivered.host_t) > 0)
    seen = vicon.observe(t, states, 0.99, lambda times: np.zeros((len(times), 3)), np.random.default_rng(0))
    assert np.all(np.diff(seen.frame) > 0)
    assert np.abs(seen.states[:, 6] - 6.0).max() < 0.05, "the estimated forward speed follows the truth"


def test_the_command_chain_timing_matches_the_measured_latency():
    timing = CommandChain().timing(thesis_glider())
    delays = timing.command_delay_s + timing.jitter_s * np.random.default_rng(0).random(100_000)
    assert np.median(delays) == pytest.approx(0.0728, abs=0.002)  # median t10, Table 3.4
    assert np.percentile(delays, 95) - 0.0389 == pytest.approx(0.0578, abs=0.002)  # chain P95, Table 3.3
    assert CommandChain.ideal().timing(thesis_glider()) == thesis_glider().timing


# -- launches ------------------------------------------------------------------------------------


def test_launches_are_drawn_inside_the_launch_gate_on_the_launch_plane():
    states = LaunchSpread().sample(200, np.random.default_rng(0))
    assert np.all(states[:, 0] == LAUNCH_PLANE_X)
    assert all(LAUNCH_GATE.contains(s) for s in states)


def test_the_campaign_is_named_like_the_lab_and_reproducible():
    campaign = ThrowCampaign(blocks=FEW)
    planned = plan(campaign)
    assert planned[0].id == "twin/n30/twin_n30_s00/c0_neu/v001" and planned[4].case == "pe30/c1_e_p04"
    first, again = fly_campaign(campaign, seed=3), fly_campaign(campaign, seed=3)
    assert all(a.same_as(b) for a, b in zip(first, again) if isinstance(a, ThrowRecord))
    other = fly_campaign(campaign, seed=4)
    assert not first[0].same_as(other[0])


def test_twin_records_have_the_launch_on_the_plane_and_logged_pulses(default_records):
    for record in default_records:
        assert record.launch[0] == LAUNCH_PLANE_X and LAUNCH_GATE.contains(record.launch)
        if record.case.startswith("pe30"):
            assert set(np.unique(record.commands[:, 1])) in ({0.0, 0.4}, {0.0, -0.2})


def test_twin_records_round_trip_through_the_lab_layout_and_mcap(default_records, tmp_path):
    for index, record in enumerate(default_records[:3]):
        back = read_throw_folder(write_throw_folder(record, tmp_path / f"v{index:03d}"))
        assert isinstance(back, ThrowRecord) and back.same_as(record)
    assert all(a.same_as(b) for a, b in zip(read_mcap(write_mcap(default_records, tmp_path / "t.mcap")), default_records))


def test_a_launch_seen_leaving_the_gate_is_a_rejection_not_an_error():
    # Pitching up through the gate's 20 deg bound: inside at the plane, outside a frame later.
    spread = LaunchSpread(mean={**LaunchSpread().mean, "theta": np.radians(19.9), "q": 1.1},
                          std={**LaunchSpread().std, "theta": 0.0, "q": 0.0})
    results = fly_campaign(ThrowCampaign(blocks={"n30": ThrowBlock(throws=6)}, launch=spread), seed=0)
    assert any(isinstance(r, Rejection) and r.kind == "launch_outside_gate" for r in results)


def test_the_twin_writes_its_throws_as_mcap_and_as_the_labs_folders(tmp_path):
    from nausicaa.flight.records import read_throws
    from nausicaa.twin.generate import write_throws

    written, _ = write_throws(tmp_path, ThrowCampaign(blocks={"pr30": ThrowBlock(axis="rudder", amplitudes=(0.4,), throws=2)}))
    from_folders = [r for r in read_throws(tmp_path) if isinstance(r, ThrowRecord)]
    assert [r.id for r in from_folders] == [r.id for r in written]
    assert all(a.same_as(b) for a, b in zip(from_folders, written))
    assert all(a.same_as(b) for a, b in zip(read_mcap(tmp_path / "throws.mcap"), written))


def test_the_twin_writes_a_survey_folder_the_measurements_reader_accepts(tmp_path):
    from nausicaa.twin.generate import write_survey
    from nausicaa.twin.survey import SurveyCase
    from nausicaa.updraft.measurements import read_measurements

    data = read_measurements(write_survey(tmp_path, {"four": SurveyCase(fans="four")}))
    assert len(data.grid) == 1365 and set(data.layouts) == {"four"}


def test_throws_through_the_fans_record_the_layout_and_feel_the_updraft():
    block = {"n30": ThrowBlock(throws=3)}
    calm = records(ThrowCampaign.exact(blocks=block))
    fans = records(ThrowCampaign.exact(blocks=block, fans="four"))
    assert all(r.fan_layout == ((3.0, 3.6), (5.4, 3.6), (3.0, 1.2), (5.4, 1.2)) for r in fans)
    assert all(r.fan_layout == () for r in calm)
    assert max(abs(a.duration_s - b.duration_s) for a, b in zip(calm, fans)) > 0.02


def test_the_span_gradient_roll_acts_where_the_updraft_varies_across_the_span():
    block = {"n30": ThrowBlock(throws=2)}
    plain = records(ThrowCampaign.exact(blocks=block, fans="single"))
    rolled = records(ThrowCampaign.exact(blocks=block, fans="single", glider=TruthGlider(effects={"span_gradient_roll": 2.0})))
    assert max(np.abs(a.states[-1, 3] - b.states[-1, 3]) for a, b in zip(plain, rolled)) > 1e-3
