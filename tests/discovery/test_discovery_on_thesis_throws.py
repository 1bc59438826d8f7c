"""On the thesis lab's own calibration throws: discovery runs and reports what it finds, before and after."""

from __future__ import annotations

import shutil

import pytest
import yaml

from nausicaa.core.artefact import load_artefact
from nausicaa.core.pipeline import Pipeline
from nausicaa.core.runner import Runner
from nausicaa.discovery.residuals import AXES
from nausicaa.discovery.task import DiscoveryReport
from discovery_support import REPO, thesis_data

STAGES = ("airframe", "throws", "sysid", "discover")


@pytest.mark.thesis_data
def test_discovery_runs_on_the_thesis_calibration_throws_and_reports_before_and_after(tmp_path,
                                                                                       thesis_calibration_throws):
    stages = yaml.safe_load((REPO / "pipeline.yaml").read_text())["stages"]
    (tmp_path / "pipeline.yaml").write_text(yaml.safe_dump({"stages": {name: stages[name] for name in STAGES}}))
    (tmp_path / "params").mkdir()
    for name in STAGES:
        shutil.copy(REPO / "params" / f"{name}.yaml", tmp_path / "params" / f"{name}.yaml")
    (tmp_path / "params" / "throws.yaml").write_text(yaml.safe_dump({"source": str(thesis_data() / "cal")}))
    manifest = Runner(Pipeline(tmp_path)).run("discover", log=lambda line: None)
    report = load_artefact(tmp_path / "artefacts" / "discover").json("effects.json", DiscoveryReport)
    print(f"\n{len(report.train)} training and {len(report.heldout)} held-out real throws; skipped {report.skipped}")
    print("found:", {f.name: (round(f.coefficient, 4), round(f.low, 4), round(f.high, 4)) for f in report.found})
    print("leading candidates:", [(c.name, round(c.coefficient, 4), f"q={c.q_value:.2g}") for c in report.candidates[:5]])
    print("equation RMS before:", {a: round(report.before.equation_rms[a], 4) for a in AXES})
    print("equation RMS after: ", {a: round(report.after.equation_rms[a], 4) for a in AXES})
    print(f"held-out replay error (median) {report.before.replay_error:.3g} -> found effects "
          f"{report.found_only.replay_error:.3g} -> refit {report.after.replay_error:.3g}")
    print(f"held-out score (mean, Table F.8) {report.before.replay_score:.3g} -> found effects "
          f"{report.found_only.replay_score:.3g} -> refit {report.after.replay_score:.3g}; {report.refit_note}")
    assert len(report.train) >= 2 and report.heldout
    assert set(manifest.metrics["found"]) == {f.name for f in report.found}
    assert all(report.before.equation_rms[a] > 0 for a in AXES)
    assert report.before.replay_error is not None and report.after.replay_error is not None
