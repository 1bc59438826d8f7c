"""Speed of the simulation core: one derivative evaluation, and batched RK4 throughput.

Target (issue 3): at least 500 simulated flight-seconds per wall-second per core at 200 Hz with
the full 24-strip model. Per core = simulated seconds over the process's CPU seconds (the loop
is single-threaded; CPU time also keeps other users of a shared machine out of the figure).

Baseline measured in the same run: the same scalar model uncompiled (plain Python), which is
what a per-stage re-implementation without numba would start from.

Run: .venv/bin/python benchmarks/dynamics_throughput.py [--quick]
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

from nausicaa.airframe import plant_from_params
from nausicaa.dynamics import AffineFeedback, Faces, GaussianUpdraft, rollout, state_vector
from nausicaa.dynamics import batch, kernel
from nausicaa.dynamics.packing import pack_plant

ROOT = Path(__file__).resolve().parents[1]
QUICK = "--quick" in sys.argv
REPEATS = 3 if not QUICK else 1


def timed(function, repeats: int = REPEATS) -> tuple[float, float]:
    """Median (wall, cpu) seconds of `repeats` calls."""
    walls, cpus = [], []
    for _ in range(repeats):
        wall, cpu = time.perf_counter(), time.process_time()
        function()
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
    return statistics.median(walls), statistics.median(cpus)


def launch_states(n: int) -> np.ndarray:
    rng = np.random.default_rng(0)
    x0 = np.tile(state_vector(x=1.3, y=2.0, z=1.5, u=6.0, w=0.3), (n, 1))
    x0[:, 1] += rng.uniform(-0.2, 0.2, n)
    x0[:, 3:6] += rng.uniform(-0.1, 0.1, (n, 3))
    x0[:, 9:12] += rng.uniform(-0.5, 0.5, (n, 3))
    return x0


def derivative_figures(plant) -> None:
    packed = pack_plant(plant)
    n = 4096
    states = launch_states(n)
    args = (np.zeros((n, 3)), np.zeros((n, packed.strips.shape[0] + 1, 3)), packed.scalars[None], packed.strips[None],
            packed.terms[None], np.zeros(n, dtype=np.int64), np.zeros((n, 6)), np.arange(n), np.zeros((n, 15)))
    batch.derivatives(states, *args)  # compile / load from cache
    reps = 20 if not QUICK else 5
    wall, cpu = timed(lambda: [batch.derivatives(states, *args) for _ in range(reps)])
    compiled = cpu / (reps * n)
    one = (states[0], np.zeros(3), np.zeros((25, 3)), packed.scalars, packed.strips, packed.terms, np.zeros(6))
    python_reps = 200 if not QUICK else 50
    _, python_cpu = timed(lambda: [kernel.derivative(*one) for _ in range(python_reps)])
    interpreted = python_cpu / python_reps
    single = (states[:1], np.zeros((1, 3)), np.zeros((1, 25, 3)), packed.scalars[None], packed.strips[None],
              packed.terms[None])
    _, call_cpu = timed(lambda: [batch.evaluate(*single) for _ in range(2000)])
    print("one derivative evaluation (15-state model, 24 strips, residuals, fuselage drag)")
    print(f"  compiled, inside a batch of {n}:   {1e6 * compiled:8.2f} us per rollout")
    print(f"  compiled, one state per call:     {1e6 * call_cpu / 2000:8.2f} us (includes the Python call)")
    print(f"  baseline, same code uncompiled:   {1e6 * interpreted:8.1f} us  -> compiled is {interpreted / compiled:.0f}x faster")


def throughput(plant, n: int, duration: float, **kwargs) -> tuple[float, float]:
    x0 = launch_states(n)
    rollout(plant, x0[:2], duration=0.05, faces=Faces.unbounded(), **kwargs)  # compile / warm up
    wall, cpu = timed(lambda: rollout(plant, x0, duration=duration, faces=Faces.unbounded(), **kwargs))
    simulated = n * duration
    return simulated / wall, simulated / cpu


def hold_trim_law(n: int) -> AffineFeedback:
    gains = np.zeros((1, 3, 15))
    gains[0, 1, 4], gains[0, 1, 10] = -1.5, -0.3  # pitch and pitch-rate feedback on the elevator
    gains[0, 0, 3], gains[0, 0, 9] = 1.0, 0.2  # roll and roll-rate feedback on the ailerons
    x_ref = state_vector(theta=0.1, u=5.0, w=0.5)[None]
    return AffineFeedback([0.0], [[0.0, -0.2, 0.0]], x_ref, gains)


def main() -> None:
    plant = plant_from_params(ROOT / "params" / "airframe.yaml")
    print(f"plant: {len(plant.strips)} strips, {len(plant.residual_terms())} residual terms; RK4 at 200 Hz, "
          f"50 Hz commands, median of {REPEATS}\n")
    derivative_figures(plant)
    duration = 2.0 if not QUICK else 1.0
    sizes = (1, 16, 128, 1024, 4096) if not QUICK else (16, 1024)
    cases = {
        "still air, neutral commands": {},
        "still air, affine feedback law": {"controller": hold_trim_law(1)},
        "Gaussian updraft sampled at every strip": {"wind": GaussianUpdraft((3.0, 2.0), 1.5, 0.4)},
    }
    print("\nbatched RK4 throughput, simulated flight-seconds per second")
    print(f"  {'case':<42} {'batch':>6} {'per wall-s':>11} {'per CPU-s':>10}")
    best = 0.0
    for label, kwargs in cases.items():
        for n in sizes:
            if n == 4096 and label != "still air, neutral commands":
                continue
            per_wall, per_cpu = throughput(plant, n, duration, **kwargs)
            best = max(best, per_cpu) if label == "still air, neutral commands" else best
            print(f"  {label:<42} {n:>6} {per_wall:>11.0f} {per_cpu:>10.0f}")
    print(f"\nbest still-air figure: {best:.0f} simulated s per CPU-s on one core (target >= 500): "
          f"{'met' if best >= 500 else 'NOT met'}")


if __name__ == "__main__":
    main()
