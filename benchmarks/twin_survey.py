"""Speed of the virtual arena's instruments and field (issue 4: a full survey in <= 10 s).

Prints medians over repeats: one full layout survey (1365 grid points x 15 samples
plus the six point records on seven planes), the whole thesis campaign (both
layouts and the three single-fan sweeps), and one wind-field call at the
simulator's batch shape (N x 24 strip points), against the mean field alone
as a baseline measured in the same run.

    .venv/bin/python benchmarks/twin_survey.py [--repeats 5]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from nausicaa.twin.fans import FanField, FanFieldParams, preset_fans
from nausicaa.twin.survey import SurveyCase, survey, thesis_cases


def median_seconds(run, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()

    for layout in ("single", "four"):
        seconds = median_seconds(lambda: survey({layout: SurveyCase(fans=layout)}), args.repeats)
        print(f"full survey, {layout} layout (1365 points x 15 samples + 42 point records x 15): "
              f"median {seconds:.3f} s (limit 10 s)")
    seconds = median_seconds(lambda: survey(thesis_cases()), args.repeats)
    print(f"thesis campaign (2 grids + 5 sets of point records): median {seconds:.3f} s")

    rng = np.random.default_rng(0)
    for layout in ("single", "four"):
        field = FanField(FanFieldParams(fans=preset_fans(layout)))
        for n in (1, 100):
            points = rng.uniform((1.2, 0.0, 0.4), (6.6, 4.4, 3.5), size=(n, 24, 3))
            t = rng.uniform(0.0, 10.0, n)
            full = median_seconds(lambda: field.velocity(points, t), 20 * args.repeats)
            mean = median_seconds(lambda: field.mean_velocity(points), 20 * args.repeats)
            print(f"velocity({n} x 24 points), {layout}: median {full * 1e3:.2f} ms "
                  f"(mean field alone {mean * 1e3:.2f} ms, ratio {full / mean:.1f})")


if __name__ == "__main__":
    main()
