"""Speed of the updraft stage and of its continuous field API.

    .venv/bin/python benchmarks/updraft_field.py            # field API, then the whole stage on the real grids
    .venv/bin/python benchmarks/updraft_field.py --field    # field API only (a smoke fit, ~1 min)

Field API: points per second per core of w(x, y, z), sigma(x, y, z) and velocity(points, t)
for every model, median of repeats on 10^6 random points in the net volume (one thread: numba
loops are serial), beside a numpy baseline measured in the same run (RingModel.evaluate on the
same points at one height, which is less work: no height interpolation, no GP lattice).

Stage: UpdraftFit.run with params/updraft.yaml (thesis profile) on the thesis grids; wall time
and CPU time of this process and its workers. The CPU time / 2 is the wall time the stage would
take on two otherwise idle cores; the machine's load average is printed beside it.
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from nausicaa.core.params import load_params  # noqa: E402
from nausicaa.core.task import RunContext  # noqa: E402
from nausicaa.updraft.annular import RingModel  # noqa: E402
from nausicaa.updraft.fit import MODELS  # noqa: E402
from nausicaa.updraft.measurements import read_thesis_updraft, write_measurements  # noqa: E402
from nausicaa.updraft.surrogates import SurrogateSet, load_field  # noqa: E402
from nausicaa.updraft.task import UpdraftFit  # noqa: E402

THESIS = Path(os.environ.get("NAUSICAA_THESIS_DATA", ROOT / ".." / "shared" / "data" / "thesis")).resolve() / "updraft"
N_POINTS = 1_000_000
REPEATS = 5


class Folder:
    """Stands in for an input artefact: file(name) -> path."""

    def __init__(self, path: Path):
        self.path = path

    def file(self, name: str) -> Path:
        return self.path / name


def cpu_seconds() -> float:
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def run_stage(profile: str, out: Path) -> tuple[float, float, dict]:
    source = Path(tempfile.mkdtemp(prefix="updraft-bench-"))
    write_measurements(read_thesis_updraft(THESIS), source)
    params = load_params(UpdraftFit.Params, ROOT / "params" / "updraft.yaml", profile)
    out.mkdir(parents=True, exist_ok=True)
    start_wall, start_cpu = time.perf_counter(), cpu_seconds()

    def progress(items, total=None, description=""):
        yield from items
        print(f"    {description}: done at {time.perf_counter() - start_wall:.0f} s", flush=True)

    ctx = RunContext(stage="updraft", out_dir=out, profile=profile, progress_factory=progress)
    metrics = UpdraftFit().run(params, {"measurements": Folder(source)}, ctx)
    for line in ctx.log_lines:
        print(f"    {line}")
    return time.perf_counter() - start_wall, cpu_seconds() - start_cpu, metrics


def median_rate(function, n: int) -> float:
    function()  # compile and warm the caches
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return n / float(np.median(times))


def field_rates(folder: Path) -> None:
    from threadpoolctl import threadpool_limits

    threadpool_limits(1)
    surrogates = SurrogateSet.model_validate_json((folder / "surrogates.json").read_text())
    rng = np.random.default_rng(0)
    points = rng.uniform([0.0, 0.0, 0.0], [8.0, 4.8, 3.5], size=(N_POINTS, 3))
    x, y, z = (np.ascontiguousarray(points[:, i]) for i in range(3))
    batched = points.reshape(1000, 1000, 3)
    print(f"  field API, {N_POINTS:.0e} random points in the net volume, median of {REPEATS}, one thread")
    for name, layout in surrogates.layouts.items():
        harmonic = layout.parametric["harmonic"]
        ring = RingModel.named("harmonic", np.asarray(layout.fans), harmonic.settings.order)
        theta = np.asarray(harmonic.planes[1].theta)
        baseline = median_rate(lambda: ring.evaluate(theta, points[:, :2]), N_POINTS)
        print(f"  {name} ({len(layout.fans)} fans): numpy baseline RingModel.evaluate at one height {baseline:.3g} points/s")
        for model in MODELS:
            field = load_field(folder, name, model)
            w = median_rate(lambda: field.w(x, y, z), N_POINTS)
            sigma = median_rate(lambda: field.sigma(x, y, z), N_POINTS)
            velocity = median_rate(lambda: field.velocity(batched, np.zeros(1000)), N_POINTS)
            print(
                f"    {model:9s} w {w:.3g}/s ({w / baseline:.1f}x baseline)  sigma {sigma:.3g}/s  "
                f"velocity (1000, 1000, 3) {velocity:.3g}/s"
            )
        t = layout.tabulation
        print(
            f"    GP lattice error vs exact GP at {t.n_points} random points: mean rms {t.mean_rms_mps:.2g} m/s, "
            f"p99 {t.mean_p99_mps:.2g}, max {t.mean_max_mps:.2g}; at survey points max {t.mean_max_at_survey_points_mps:.2g}; "
            f"std rms {t.std_rms_mps:.2g}, max {t.std_max_mps:.2g}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--field", action="store_true", help="field API only, on a smoke fit")
    args = parser.parse_args()
    if not THESIS.is_dir():
        sys.exit(f"thesis updraft data not found at {THESIS} (set NAUSICAA_THESIS_DATA)")
    out = Path(tempfile.mkdtemp(prefix="updraft-out-"))
    profile = "smoke" if args.field else "thesis"
    print(f"updraft stage, profile {profile}, on {THESIS} (load average before: {os.getloadavg()[0]:.1f})")
    wall, cpu, metrics = run_stage(profile, out)
    print(
        f"  whole stage: wall {wall:.0f} s, CPU {cpu:.0f} s (this process and its workers); CPU / 2 cores = {cpu / 2:.0f} s "
        f"(budget 300 s); load average after: {os.getloadavg()[0]:.1f}"
    )
    for name, models in metrics.items():
        for model, values in models.items():
            print(f"    {name:6s} {model:9s} " + "  ".join(f"{k} {v:.4g}" for k, v in values.items()))
    field_rates(out)


if __name__ == "__main__":
    main()
