"""Speed of stage `discover` for 100 launches (issue 8).

Builds a throwaway project with the stages airframe, throws (the virtual arena's default twin —
its default truth effects, Vicon and command chain — plus, unless ``--planted none``, a 1.5°
aileron neutral offset, so that something is found and the stage's refit runs; the four thesis
blocks, 25 launches each), sysid and discover, all with the repository's thesis-scale params,
pins the process to one CPU with single-threaded numerical libraries, and times:

- the whole `discover` stage as the runner executes it (forced re-runs), refit included;
- its parts: the discovery procedure (equation errors, 50 regressors, attribution, the
  held-out replays of every candidate, adoption, refinement) and the refit;
- baseline, same run: the `sysid` stage on the same launches — one calibration, which the
  refit repeats.

    .venv/bin/python benchmarks/discover_stage.py [--repeats 3] [--launches 100] [--planted name=value|none]
"""

from __future__ import annotations

import os

for variable in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[variable] = "1"

import argparse
import shutil
import statistics
import tempfile
import time
from pathlib import Path

import yaml

from nausicaa.core.artefact import load_artefact
from nausicaa.core.pipeline import Pipeline
from nausicaa.core.runner import Runner
from nausicaa.discovery.adopt import prior_plant, refit
from nausicaa.discovery.discover import discover
from nausicaa.discovery.task import DiscoverParams, split_records
from nausicaa.dynamics.plant import PlantParams
from nausicaa.flight.records import read_mcap
from nausicaa.sysid.task import CalibrationSummary, SysidParams
from nausicaa.twin.glider import DEFAULT_EFFECTS

REPO = Path(__file__).resolve().parents[1]
STAGES = ("airframe", "throws", "sysid", "discover")


def project(root: Path, launches: int, planted: dict[str, float]) -> Path:
    stages = yaml.safe_load((REPO / "pipeline.yaml").read_text())["stages"]
    (root / "pipeline.yaml").write_text(yaml.safe_dump({"stages": {name: stages[name] for name in STAGES}}))
    (root / "params").mkdir()
    for name in STAGES:
        shutil.copy(REPO / "params" / f"{name}.yaml", root / "params" / f"{name}.yaml")
    throws = yaml.safe_load((root / "params" / "throws.yaml").read_text())
    for block in throws["campaign"]["blocks"].values():
        block["throws"] = launches // 4
    throws["campaign"]["glider"] = {"effects": {**DEFAULT_EFFECTS, **planted}}
    throws.pop("profiles", None)
    (root / "params" / "throws.yaml").write_text(yaml.safe_dump(throws))
    return root


def timed(function, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--launches", type=int, default=100)
    parser.add_argument("--planted", default="aileron_neutral_offset=0.02618",
                        help="a truth effect added to the default twin's, name=value, or 'none'")
    args = parser.parse_args()
    planted = {} if args.planted == "none" else {args.planted.split("=")[0]: float(args.planted.split("=")[1])}
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    with tempfile.TemporaryDirectory() as folder:
        root = project(Path(folder), args.launches, planted)
        runner = Runner(Pipeline(root))
        quiet = lambda line: None  # noqa: E731
        runner.run("discover", log=quiet)  # builds upstream and compiles the kernels outside the timing
        sysid = load_artefact(root / "artefacts" / "sysid")
        records = read_mcap(load_artefact(root / "artefacts" / "throws").file("throws.mcap"))
        calibration = sysid.json("calibration.json", CalibrationSummary)
        sysid_params = SysidParams.model_validate(sysid.manifest.params)
        plant = sysid.json("plant.json", PlantParams)
        train, heldout, _ = split_records(records, calibration, "throws")
        settings = DiscoverParams().settings(sysid_params)
        found = discover(plant, train, heldout, settings)
        prior = prior_plant(plant, calibration.estimates, sysid_params.parameters)

        stage = timed(lambda: runner.run("discover", force=True, log=quiet), args.repeats)
        procedure = timed(lambda: discover(plant, train, heldout, settings), args.repeats)
        refitting = timed(lambda: refit(prior, found.found_specs, records, sysid_params.calibration,
                                        sysid_params.parameters), args.repeats)
        baseline = timed(lambda: runner.run("sysid", force=True, log=quiet), args.repeats)

    print(f"default twin + {planted or 'nothing'}: {len(records)} launch records ({len(train)} training, "
          f"{len(heldout)} held-out), {len(settings.library)} candidates, found "
          f"{ {k: round(v, 4) for k, v in found.found.items()} }; medians over {args.repeats} runs, one core")
    print(f"discover stage, refit included: {stage:.1f} s ({stage / baseline:.2f}x the sysid stage)")
    print(f"  discovery procedure:          {procedure:.1f} s")
    print(f"  refit (sysid's calibration):   {refitting:.1f} s")
    print(f"baseline, sysid stage:           {baseline:.1f} s")


if __name__ == "__main__":
    main()
