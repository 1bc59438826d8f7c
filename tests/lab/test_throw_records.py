"""Throw records: the launch gate of eq. 6.3, the lab's CSV folders, MCAP, and rejections."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from nausicaa.arena import LAUNCH_GATE, LAUNCH_PLANE_X, Outcome
from nausicaa.flight.records import (
    Rejection,
    ThrowRecord,
    find_throw_folders,
    launch_gate_crossing,
    read_mcap,
    read_throw_folder,
    read_throws,
    write_mcap,
    write_throw_folder,
)

REJECTION_KINDS = {
    "missing_file", "missing_column", "bad_value", "frame_order", "time_order", "nan_pose", "nan_state",
    "too_short", "launch_outside_gate", "no_gate_crossing",
}


def straight_glide(x0: float = 1.0, speed: float = 6.0, n: int = 120, dt: float = 0.005, v: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """A level glide along x through the middle of the launch gate."""
    t = np.arange(n) * dt
    states = np.zeros((n, 15))
    states[:, 0] = x0 + speed * t
    states[:, 1] = 2.0
    states[:, 2] = 1.5 - 0.3 * t
    states[:, 6] = speed
    states[:, 7] = v
    return t, states


def synthetic_record(**changes) -> ThrowRecord:
    t, states = straight_glide()
    crossing = launch_gate_crossing(t, states)
    fields = dict(
        id="synthetic/session_a/throw_001", session="session_a", case="pe30/c1_e_p02",
        t_s=t - crossing.t_s, frame=np.arange(len(t), dtype=np.int64) + 5000, states=states, launch=crossing.state,
        command_t_s=np.array([0.02, 0.3, 0.6]), commands=np.array([[0.0, 0.0, 0.0], [0.0, 0.2, 0.0], [0.0, 0.0, 0.0]]),
        outcome=Outcome.FLOOR, termination="exit_gate_floor", fan_layout=((4.2, 2.4),),
    )
    fields.update(changes)
    return ThrowRecord(**fields)


# -- the launch gate -----------------------------------------------------------------------------


def test_launch_state_is_interpolated_to_the_launch_plane():
    t, states = straight_glide()
    crossing = launch_gate_crossing(t, states)
    assert crossing.state[0] == LAUNCH_PLANE_X
    assert crossing.t_s == pytest.approx((LAUNCH_PLANE_X - 1.0) / 6.0)
    assert crossing.state[2] == pytest.approx(1.5 - 0.3 * crossing.t_s)
    assert crossing.source == "plane_crossing"


def test_a_launch_needs_two_consecutive_frames_inside_the_gate():
    t, states = straight_glide()
    states[1::2, 7] = 2.0  # every other frame breaks |v| <= 1.5 m/s: no two consecutive frames pass
    kind, reason = launch_gate_crossing(t, states)
    assert kind == "launch_outside_gate" and "two consecutive" in reason


def test_a_stream_that_never_reaches_the_launch_plane_has_no_gate_crossing():
    t, states = straight_glide(n=20)
    states[:, 0] = 1.25  # hovering inside the gate, short of the plane
    kind, reason = launch_gate_crossing(t, states)
    assert kind == "no_gate_crossing" and "x = 1.3" in reason


def test_a_record_starting_just_past_the_plane_is_extrapolated_back_to_it():
    t, states = straight_glide(x0=1.33)
    crossing = launch_gate_crossing(t, states)
    assert crossing.source == "extrapolated"
    assert crossing.t_s == pytest.approx(-0.03 / 6.0)


def test_logged_commands_are_held_until_the_next_one():
    record = synthetic_record()
    held = record.command_at([-0.1, 0.02, 0.29, 0.3, 10.0])
    np.testing.assert_array_equal(held[:, 1], [0.0, 0.0, 0.0, 0.2, 0.0])


# -- CSV folders ---------------------------------------------------------------------------------


def test_csv_writer_and_importer_round_trip_a_synthetic_record(tmp_path):
    record = synthetic_record()
    back = read_throw_folder(write_throw_folder(record, tmp_path / "v001"))
    assert isinstance(back, ThrowRecord), back
    assert back.same_as(record)


def corrupt(tmp_path, edit) -> Rejection:
    folder = write_throw_folder(synthetic_record(), tmp_path / "v001")
    edit(folder)
    result = read_throw_folder(folder)
    assert isinstance(result, Rejection), "a corrupted folder must be rejected"
    assert str(folder) in str(result)
    return result


def edit_state_rows(folder, change):
    path = folder / "metrics" / "state_samples.csv"
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:]]
    change(header, rows)
    path.write_text("\n".join([",".join(header)] + [",".join(r) for r in rows]) + "\n")


def test_a_folder_without_state_samples_is_rejected_as_missing_file(tmp_path):
    result = corrupt(tmp_path, lambda f: (f / "metrics" / "state_samples.csv").unlink())
    assert result.kind == "missing_file" and "state_samples.csv" in result.reason


def test_a_folder_without_any_command_log_is_rejected_as_missing_file(tmp_path):
    result = corrupt(tmp_path, lambda f: (f / "metrics" / "command_schedule.csv").unlink())
    assert result.kind == "missing_file" and "command_schedule.csv" in result.reason


def test_frame_numbers_going_backwards_are_rejected(tmp_path):
    def swap(header, rows):
        column = header.index("frame_number")
        rows[40][column], rows[41][column] = rows[41][column], rows[40][column]

    result = corrupt(tmp_path, lambda f: edit_state_rows(f, swap))
    assert result.kind == "frame_order" and "backwards" in result.reason


def test_nan_poses_are_rejected(tmp_path):
    result = corrupt(tmp_path, lambda f: edit_state_rows(f, lambda h, rows: rows[30].__setitem__(h.index("theta"), "nan")))
    assert result.kind == "nan_pose" and "row 32" in result.reason


def test_a_launch_outside_the_gate_is_rejected(tmp_path):
    def too_fast_sideways(header, rows):
        for row in rows:
            row[header.index("v")] = "2.5"

    def edit(folder):
        edit_state_rows(folder, too_fast_sideways)
        (folder / "metrics" / "runtime_events.csv").unlink()  # no approval logged: the two-frame rule decides

    result = corrupt(tmp_path, edit)
    assert result.kind == "launch_outside_gate" and "v" in result.reason


def test_a_stream_that_never_crosses_the_plane_is_rejected(tmp_path):
    def stay_behind(header, rows):
        for row in rows:
            row[header.index("x_w")] = "1.25"

    def edit(folder):
        edit_state_rows(folder, stay_behind)
        (folder / "metrics" / "runtime_events.csv").unlink()

    result = corrupt(tmp_path, edit)
    assert result.kind == "no_gate_crossing"


def test_duplicate_frames_are_dropped_not_rejected(tmp_path):
    record = synthetic_record()
    folder = write_throw_folder(record, tmp_path / "v001")
    path = folder / "metrics" / "state_samples.csv"
    lines = path.read_text().splitlines()
    path.write_text("\n".join(lines[:50] + [lines[49]] + lines[50:]) + "\n")
    back = read_throw_folder(folder)
    assert isinstance(back, ThrowRecord) and back.same_as(record)


# -- MCAP ----------------------------------------------------------------------------------------


def test_mcap_round_trips_several_records_exactly(tmp_path):
    records = [synthetic_record(), synthetic_record(id="synthetic/session_b/throw_002", session="session_b", fan_layout=None)]
    path = write_mcap(records, tmp_path / "throws.mcap")
    back = read_mcap(path)
    assert [r.id for r in back] == [r.id for r in records]
    assert all(b.same_as(r) for b, r in zip(back, records))


def test_mcap_bytes_are_reproducible(tmp_path):
    records = [synthetic_record()]
    first = write_mcap(records, tmp_path / "a.mcap").read_bytes()
    assert write_mcap(records, tmp_path / "b.mcap").read_bytes() == first


def test_mcap_has_the_foxglove_channels(tmp_path):
    from mcap.reader import make_reader

    path = write_mcap([synthetic_record()], tmp_path / "throws.mcap")
    with open(path, "rb") as handle:
        summary = make_reader(handle).get_summary()
    topics = {channel.topic for channel in summary.channels.values()}
    assert topics == {"/pose", "/state", "/command", "/event"}
    assert {schema.name for schema in summary.schemas.values()} >= {"foxglove.PoseInFrame"}


# -- the thesis lab's real folders ---------------------------------------------------------------


@pytest.fixture(scope="module")
def real_results(thesis_data):
    results = []
    for part in ("flights", "cal"):
        folders = find_throw_folders(thesis_data / part)
        assert folders, f"no throw folders under {thesis_data / part}"
        results += read_throws(thesis_data / part)
    return results


def test_importer_reads_every_real_throw_folder_without_error(real_results):
    accepted = [r for r in real_results if isinstance(r, ThrowRecord)]
    rejected = [r for r in real_results if isinstance(r, Rejection)]
    print(f"\n{len(accepted)} of {len(real_results)} real throw folders accepted; rejected:")
    for rejection in rejected:
        print(f"  {rejection}")
    assert all(r.kind in REJECTION_KINDS for r in rejected)
    assert len(accepted) >= 0.9 * len(real_results)
    for record in accepted:
        assert record.launch[0] == LAUNCH_PLANE_X and LAUNCH_GATE.contains(record.launch), record.id
        assert np.all(np.diff(record.t_s) > 0) and np.all(np.diff(record.frame) > 0)
        assert record.session and record.case and record.outcome in Outcome


def test_real_outcomes_and_layouts_are_read_from_the_lab_logs(real_results):
    by_case = {r.case: r for r in real_results if isinstance(r, ThrowRecord)}
    assert by_case["E1.0"].outcome is Outcome.EXIT and by_case["E1.0"].fan_layout == ()
    assert len(by_case["E3.0"].fan_layout) == 4
    assert np.allclose(by_case["E2.1"].fan_layout, [(4.2, 2.4)], atol=0.1)
    pulse = by_case["pe30/c1_e_p02"]
    assert set(np.unique(pulse.commands[:, 1])) == {0.0, 0.2}


def test_csv_writer_and_importer_round_trip_every_real_throw(real_results, tmp_path):
    for index, record in enumerate(r for r in real_results if isinstance(r, ThrowRecord)):
        back = read_throw_folder(write_throw_folder(record, tmp_path / f"v{index:03d}"))
        assert isinstance(back, ThrowRecord), back
        assert back.same_as(record), record.id


def test_a_real_folder_missing_its_command_log_is_rejected_not_raised(thesis_data, tmp_path):
    source = find_throw_folders(thesis_data / "cal")[0]
    copy = shutil.copytree(source, tmp_path / "copy")
    (copy / "metrics" / "command_schedule.csv").unlink()
    result = read_throw_folder(copy)
    assert isinstance(result, Rejection) and result.kind == "missing_file"


def test_mcap_poses_point_the_glider_the_way_it_flies(tmp_path):
    from mcap.reader import make_reader
    from scipy.spatial.transform import Rotation

    t, states = straight_glide()
    states[:, 5] = 0.5  # yawed towards +y
    record = synthetic_record(states=states)
    with open(write_mcap([record], tmp_path / "t.mcap"), "rb") as handle:
        _, _, message = next(make_reader(handle).iter_messages(topics=["/pose"]))
    q = json.loads(message.data)["pose"]["orientation"]
    nose = Rotation.from_quat([q["x"], q["y"], q["z"], q["w"]]).apply([1.0, 0.0, 0.0])
    np.testing.assert_allclose(nose, [np.cos(0.5), np.sin(0.5), 0.0], atol=1e-12)
