"""System identification speed: replays per second, and the calibration at smoke and thesis scale.

Run: .venv/bin/python benchmarks/sysid_stage.py
The thesis campaign is 30 launches per block (n30, pa30, pe30, pr30) flown in the twin
with its default truth effects; the smoke profile is 4 per block (params/throws.yaml).
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

from nausicaa.core.params import load_params
from nausicaa.flight.records import ThrowRecord
from nausicaa.lab.task import ThrowsParams
from nausicaa.sysid.calibrate import Calibrator, heldout_report
from nausicaa.sysid.replay import replay
from nausicaa.sysid.task import SysidParams
from nausicaa.twin.airframe import thesis_glider
from nausicaa.twin.launches import fly_campaign

ROOT = Path(__file__).resolve().parents[1]


def records_for(profile: str) -> list[ThrowRecord]:
    params = load_params(ThrowsParams, ROOT / "params/throws.yaml", profile)
    return [r for r in fly_campaign(params.campaign, seed=params.seed) if isinstance(r, ThrowRecord)]


def replay_rate(records, plant, repeats: int = 5) -> float:
    replay(records[:2], plant)  # compile
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        replay(records, plant)
        times.append(time.perf_counter() - start)
    return len(records) / statistics.median(times)


def calibration_time(profile: str, records, plant) -> tuple[float, dict]:
    settings = load_params(SysidParams, ROOT / "params/sysid.yaml", profile).calibration
    start = time.perf_counter()
    calibration = Calibrator(plant, settings).calibrate(records)
    elapsed = time.perf_counter() - start
    return elapsed, heldout_report(calibration, settings.weights)[1]


def main() -> None:
    plant = thesis_glider()
    for profile in ("smoke", "thesis"):
        records = records_for(profile)
        flight_s = sum(r.duration_s for r in records)
        rate = replay_rate(records, plant)
        elapsed, after = calibration_time(profile, records, plant)
        print(f"[{profile}] {len(records)} launches ({flight_s:.0f} flight-s): {rate:.0f} replays/s "
              f"(batch of {len(records)}, median of 5)")
        print(f"[{profile}] calibration (Algorithms F.1 + F.2): {elapsed:.1f} s; held-out score {after['heldout_score']:.3f}, "
              f"dx {after['dx_mae_m']:.3f} m, dy {after['dy_mae_m']:.3f} m")


if __name__ == "__main__":
    main()
