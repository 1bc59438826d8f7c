"""The `report` stage: the HTML report as an artefact (always rerun: it reads whatever exists)."""

from __future__ import annotations

from nausicaa.core import Output, Task
from nausicaa.core.pipeline import Pipeline
from nausicaa.report.html import render_report


class Report(Task):
    outputs = (Output("index.html", description="self-contained HTML report of every artefact present"),)
    always_run = True

    def run(self, params, inputs, ctx):
        pipeline = Pipeline(ctx.project_root)
        ctx.path("index.html").write_text(render_report(pipeline))
        built = [name for name in pipeline.order if (pipeline.artefact_dir(name) / "manifest.json").exists()]
        return {"stages_reported": len(built)}
