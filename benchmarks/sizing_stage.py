"""Benchmark of the sizing stage: wall time of the smoke profile (and, with --thesis, the thesis scale).

Also times the pieces the stage is made of, each against a baseline measured in the same run:
the traced CasADi model against plain AeroSandbox evaluation, and the Newton trim against one
IPOPT solve. Usage:

    .venv/bin/python benchmarks/sizing_stage.py            # smoke profile + components (~2 min)
    .venv/bin/python benchmarks/sizing_stage.py --thesis   # adds the thesis-scale stage (~7 min)
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import shutil
import statistics
import tempfile
import time
from pathlib import Path

import numpy

from nausicaa.core.params import load_params
from nausicaa.core.pipeline import Pipeline
from nausicaa.core.runner import Runner
from nausicaa.design.analysis import evaluate_numbers
from nausicaa.design.model import CORE_DERIVATIVES, NOMINAL, SizingModel
from nausicaa.design.params import SizingParams
from nausicaa.design.trim import TrimSolver

ROOT = Path(__file__).resolve().parents[1]
THESIS_Z = numpy.array([3.808, 0.0, -0.114, 0.0, 0.750, 0.1646, 0.4000, 0.3656, 0.1188])


def median_seconds(function, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        began = time.perf_counter()
        function()
        times.append(time.perf_counter() - began)
    return statistics.median(times)


def run_stage(profile: str) -> tuple[float, dict, Path]:
    """Run the stage through the Runner in a scratch project; returns wall seconds, metrics, folder."""
    project = Path(tempfile.mkdtemp(prefix=f"sizing-{profile}-"))
    (project / "params").mkdir()
    shutil.copy(ROOT / "params" / "sizing.yaml", project / "params" / "sizing.yaml")
    spec = Pipeline(ROOT).stage("sizing")
    (project / "pipeline.yaml").write_text(json.dumps({"stages": {"sizing": spec.model_dump()}}))
    began = time.perf_counter()
    manifest = Runner(Pipeline(project), profile=profile).run("sizing", log=lambda _: None)
    return time.perf_counter() - began, manifest.metrics, project / "artefacts" / "sizing"


def components(params: SizingParams) -> None:
    began = time.perf_counter()
    model = SizingModel(params)
    model.function
    trace = time.perf_counter() - began
    plain = median_seconds(lambda: evaluate_numbers(THESIS_Z, params, derivatives=CORE_DERIVATIVES), 5)
    traced = median_seconds(lambda: model(THESIS_Z), 20)
    print(f"model trace (once per process):        {trace:8.2f} s")
    print(f"plain AeroSandbox evaluation (median): {plain * 1e3:8.1f} ms   (baseline)")
    print(f"traced CasADi evaluation (median):     {traced * 1e3:8.1f} ms   ratio {plain / traced:6.1f}x faster")
    trim = TrimSolver(model)
    trim.solve(THESIS_Z[4:], NOMINAL)  # builds the lean model and the rootfinder
    perturbed = NOMINAL.copy()
    perturbed[[0, 1, 9]] = [1.05, 0.03, 1.1]
    newton = median_seconds(lambda: trim.solve(THESIS_Z[4:], perturbed, (3.8, 0.0)), 10)
    print(f"scenario re-trim, Newton (median):     {newton * 1e3:8.1f} ms")


def solve_times(folder: Path) -> list[float]:
    """Seconds of each multistart solve (the profile's candidate solves are listed after them)."""
    with open(folder / "multistart.csv", newline="") as handle:
        return [float(row["seconds"]) for row in csv.DictReader(handle) if row["origin"] == "multistart"]


def audited_candidates(folder: Path) -> int:
    with open(folder / "candidates.csv", newline="") as handle:
        return sum(1 for _ in csv.DictReader(handle))


def design_line(metrics: dict) -> str:
    return (f"b_y {metrics['span_projected_m']:.4f} c {metrics['chord_m']:.4f} l_t {metrics['tail_arm_m']:.4f} "
            f"b_H {metrics['htail_span_m']:.4f} h_V {metrics['vtail_height_m']:.4f} sink {metrics['sink_mps']:.4f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--thesis", action="store_true", help="also run the thesis-scale stage (30 starts, up to 10 candidates x 100 scenarios)")
    args = parser.parse_args()
    print(f"cores: {os.cpu_count()}, load average at start: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    params = load_params(SizingParams, ROOT / "params" / "sizing.yaml", "thesis")
    components(params)

    seconds, metrics, folder = run_stage("smoke")
    solves = solve_times(folder)
    print(f"smoke stage wall time:                 {seconds:8.1f} s   (target <= 60 s; {len(solves)} start, solve {solves[0]:.1f} s)")
    print(f"  smoke design: {design_line(metrics)}")
    if args.thesis:
        seconds, metrics, folder = run_stage("thesis")
        solves = solve_times(folder)
        print(f"thesis stage wall time:                {seconds:8.1f} s   ({len(solves)} starts, median solve {statistics.median(solves):.1f} s, "
              f"{audited_candidates(folder)} candidates x 100 scenarios, feasible fraction {metrics['feasible_fraction']:.2f})")
        print(f"  thesis design: {design_line(metrics)}")
    print(f"load average at end: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
