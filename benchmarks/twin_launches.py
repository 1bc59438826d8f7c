"""Speed of the virtual arena's launches (issue 4: 100 launches in <= 60 s on one core).

Pins the process to one CPU and single-threaded numerical libraries, then times
100 system-identification launches (the four thesis blocks, 25 each, 3 s horizon):

- the default twin: truth effects on (lateral gusts make the air time-varying),
  realistic Vicon and command chain, still air otherwise;
- the same launches through the four-fan truth field;
- baseline, same run: the plant alone (every truth effect off, ideal instruments),
  whose still air takes the simulator's frozen-wind fast path.

    .venv/bin/python benchmarks/twin_launches.py [--repeats 3]
"""

from __future__ import annotations

import os

for variable in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[variable] = "1"

import argparse
import statistics
import time

from nausicaa.flight.records import ThrowRecord
from nausicaa.twin.launches import ThrowBlock, ThrowCampaign, fly_campaign, thesis_blocks


def blocks(per_block: int) -> dict[str, ThrowBlock]:
    return {name: block.model_copy(update={"throws": per_block}) for name, block in thesis_blocks().items()}


def timed(campaign: ThrowCampaign, repeats: int) -> tuple[float, int]:
    times, accepted = [], 0
    for seed in range(repeats):
        start = time.perf_counter()
        results = fly_campaign(campaign, seed=seed)
        times.append(time.perf_counter() - start)
        accepted = sum(isinstance(r, ThrowRecord) for r in results)
    return statistics.median(times), accepted


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    fly_campaign(ThrowCampaign(blocks=blocks(1)))  # compile the simulator's kernels outside the timing

    hundred = blocks(25)
    cases = {
        "plant alone (baseline)": ThrowCampaign.exact(blocks=hundred),
        "default twin, still air": ThrowCampaign(blocks=hundred),
        "default twin, four fans": ThrowCampaign(blocks=hundred, fans="four"),
    }
    baseline = None
    for name, campaign in cases.items():
        seconds, accepted = timed(campaign, args.repeats)
        baseline = baseline or seconds
        print(f"100 launches, {name}: median {seconds:.2f} s over {args.repeats} runs "
              f"({accepted} records accepted; {seconds / baseline:.1f}x baseline; limit 60 s)")


if __name__ == "__main__":
    main()
