"""Replays of the thesis' own system-identification launches (../shared/data/thesis/cal).

Each launch is flown from its measured launch-gate state under its logged 50 Hz commands, in
still air, with the thesis calibration, and compared with the record at its last sample. The
thesis reports held-out replay errors of Δx 0.30 m and altitude loss 0.33 m (MAE, Table F.8);
we ask for no more than twice that on the neutral throws and print the commanded ones.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from nausicaa.dynamics import CommandSchedule, Faces, rollout

STATE_COLUMNS = ["x_w", "y_w", "z_w", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
                 "delta_a", "delta_e", "delta_r"]
COMMAND_COLUMNS = ["delta_a_cmd_norm", "delta_e_cmd_norm", "delta_r_cmd_norm"]


def replay_errors(plant, throws: list[Path]) -> tuple[np.ndarray, list[str]]:
    """(throws, 15) state error sim - record at each record's last sample."""
    starts, schedules, ends, names = [], [], [], []
    for folder in throws:
        states = pd.read_csv(folder / "metrics" / "state_samples.csv")
        commands = pd.read_csv(folder / "metrics" / "command_schedule.csv")
        starts.append(states[STATE_COLUMNS].to_numpy()[0])
        schedules.append(CommandSchedule(commands["t_s"].to_numpy(), commands[COMMAND_COLUMNS].to_numpy()))
        ends.append((states["t_s"].to_numpy()[-1], states[STATE_COLUMNS].to_numpy()[-1]))
        names.append(f"{folder.parents[1].name}/{folder.parent.name}/{folder.name}")
    horizon = max(t for t, _ in ends)
    result = rollout(plant, np.array(starts), schedules, duration=horizon, faces=Faces.unbounded(), record_every=1)
    errors = []
    for n, (t_end, recorded) in enumerate(ends):
        simulated = np.array([np.interp(t_end, result.t, result.states[n, :, j]) for j in range(15)])
        errors.append(simulated - recorded)
    return np.array(errors), names


def throw_folders(root: Path, block: str) -> list[Path]:
    return sorted(p.parent.parent for p in (root / "cal" / block).glob("*/*/v*/metrics/state_samples.csv")
                  if (p.parent / "command_schedule.csv").is_file())


@pytest.mark.thesis_data
def test_neutral_throw_replays_land_within_twice_the_thesis_held_out_error(plant, thesis_data):
    folders = throw_folders(thesis_data, "n30")
    assert len(folders) >= 5
    errors, names = replay_errors(plant, folders)
    for name, e in zip(names, errors):
        print(f"{name:>40}: dx {e[0]:+.2f} dy {e[1]:+.2f} dz {e[2]:+.2f} m, "
              f"dphi {np.degrees(e[3]):+.0f} dtheta {np.degrees(e[4]):+.0f} dpsi {np.degrees(e[5]):+.0f} deg")
    mae = np.abs(errors).mean(axis=0)
    print(f"{len(folders)} neutral throws, MAE at the last sample: dx {mae[0]:.3f} dy {mae[1]:.3f} dz {mae[2]:.3f} m "
          f"(thesis held-out: 0.299, 0.587, 0.326)")
    assert mae[0] < 2 * 0.2988
    assert mae[2] < 2 * 0.3260


@pytest.mark.thesis_data
def test_commanded_pulse_throws_are_replayed(plant, thesis_data):
    folders = [f for block in ("pa30", "pe30", "pr30") for f in throw_folders(thesis_data, block)]
    if not folders:
        pytest.skip("no commanded throws in the thesis data")
    errors, names = replay_errors(plant, folders)
    mae = np.abs(errors).mean(axis=0)
    for name, e in zip(names, errors):
        print(f"{name:>40}: dx {e[0]:+.2f} dy {e[1]:+.2f} dz {e[2]:+.2f} m")
    print(f"{len(folders)} commanded throws, MAE at the last sample: dx {mae[0]:.3f} dy {mae[1]:.3f} dz {mae[2]:.3f} m")
    assert np.isfinite(errors).all()
