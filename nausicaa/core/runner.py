"""Deciding what is stale and running stages into sealed artefacts."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

from nausicaa.core.artefact import Artefact, ArtefactWriter, Manifest, load_artefact, read_manifest, verify_files
from nausicaa.core.errors import ArtefactError, NausicaaError, StageNotImplemented
from nausicaa.core.hashing import sha256_json, sha256_source, sha256_tree
from nausicaa.core.jsonable import to_jsonable
from nausicaa.core.params import StageParams, load_params
from nausicaa.core.pipeline import Pipeline
from nausicaa.core.task import RunContext, Task

class StageBlocked(NausicaaError):
    """A stage not run because an upstream stage could not run."""


UP_TO_DATE, STALE, MISSING, NOT_IMPLEMENTED = "up to date", "stale", "missing", "not implemented"


@dataclass
class StageStatus:
    stage: str
    state: str
    reasons: list[str] = field(default_factory=list)
    artefact_id: str | None = None

    @property
    def fresh(self) -> bool:
        return self.state == UP_TO_DATE


@dataclass
class Expected:
    """What a stage's manifest must record for its artefact to be current."""

    params: StageParams
    params_sha256: str
    code_sha256: str
    inputs: dict[str, str]


class Runner:
    def __init__(self, pipeline: Pipeline, profile: str = "thesis", progress_factory: Callable | None = None):
        self.pipeline = pipeline
        self.profile = profile
        self.progress_factory = progress_factory

    # -- what the artefact should record -------------------------------------------------

    def params(self, stage: str) -> StageParams:
        task = self.pipeline.task(stage)
        path = self.pipeline.params_path(stage)
        if path is None:
            return task.Params()
        return load_params(task.Params, path, self.profile)

    def expected(self, stage: str, upstream_ids: dict[str, str]) -> Expected:
        params = self.params(stage)
        spec = self.pipeline.stage(stage)
        inputs = {name: upstream_ids[upstream] for name, upstream in spec.inputs.items() if upstream in upstream_ids}
        external = self.pipeline.task(stage).external_data(params, self.pipeline.root)
        inputs.update({f"data:{name}": "sha256:" + sha256_tree(path) for name, path in external.items()})
        return Expected(
            params=params,
            params_sha256="sha256:" + sha256_json(params.model_dump(mode="json")),
            code_sha256="sha256:" + sha256_source(self.pipeline.code_paths(stage)),
            inputs=inputs,
        )

    # -- status -----------------------------------------------------------------------------

    def status(self) -> dict[str, StageStatus]:
        statuses: dict[str, StageStatus] = {}
        for stage in self.pipeline.order:
            statuses[stage] = self._stage_status(stage, statuses)
        return statuses

    def _stage_status(self, stage: str, known: dict[str, StageStatus]) -> StageStatus:
        try:
            self.pipeline.task(stage)
        except StageNotImplemented:
            return StageStatus(stage, NOT_IMPLEMENTED)
        try:
            manifest = read_manifest(self.pipeline.artefact_dir(stage))
        except ArtefactError as exc:
            return StageStatus(stage, STALE, [f"manifest unreadable: {exc}"])
        if manifest is None:
            return StageStatus(stage, MISSING, ["no artefact yet"])
        ids = {name: status.artefact_id for name, status in known.items() if status.artefact_id}
        reasons = self._stale_reasons(stage, manifest, self.expected(stage, ids), known)
        return StageStatus(stage, STALE if reasons else UP_TO_DATE, reasons, manifest.id)

    def _stale_reasons(
        self, stage: str, manifest: Manifest, expected: Expected, known: dict[str, StageStatus]
    ) -> list[str]:
        reasons = self._own_reasons(manifest, expected)
        reasons += [f"{name} changed" for name in expected.inputs if name.startswith("data:")
                    and manifest.inputs.get(name) != expected.inputs[name]]
        for name, upstream in self.pipeline.stage(stage).inputs.items():
            upstream_status = known[upstream]
            if not upstream_status.fresh:
                reasons.append(f"input {name} ({upstream}) is {upstream_status.state}")
            elif manifest.inputs.get(name) != upstream_status.artefact_id:
                reasons.append(f"input {name} ({upstream}) changed")
        return reasons

    def _own_reasons(self, manifest: Manifest, expected: Expected) -> list[str]:
        """Why an artefact no longer matches its own params, code or profile."""
        reasons = []
        if manifest.profile != self.profile:
            reasons.append(f"profile changed (built with {manifest.profile}, now {self.profile})")
        if manifest.params_sha256 != expected.params_sha256:
            reasons.append("params changed")
        if manifest.code_sha256 != expected.code_sha256:
            reasons.append("code changed")
        return reasons

    # -- running ------------------------------------------------------------------------------

    def run(self, stage: str, force: bool = False, log: Callable[[str], None] = print) -> Manifest:
        """Run one stage, building stale upstream stages first."""
        for upstream in self.pipeline.upstream(stage):
            self._run_one(upstream, force=False, log=log)
        return self._run_one(stage, force=force, log=log)

    def run_all(self, force: bool = False, log: Callable[[str], None] = print) -> dict[str, Manifest | NausicaaError]:
        """Run every stage in order; a stage that cannot run blocks only its downstream stages."""
        results: dict[str, Manifest | NausicaaError] = {}
        blocked: set[str] = set()
        for stage in self.pipeline.order:
            parents = set(self.pipeline.stage(stage).inputs.values())
            if parents & blocked:
                blocked.add(stage)
                results[stage] = StageBlocked(f"blocked by {', '.join(sorted(parents & blocked))}")
                log(f"{stage}: blocked (needs {', '.join(sorted(parents & blocked))})")
                continue
            try:
                results[stage] = self._run_one(stage, force=force, log=log)
            except NausicaaError as exc:
                blocked.add(stage)
                results[stage] = exc
                log(f"{stage}: {exc}")
        return results

    def _run_one(self, stage: str, force: bool, log: Callable[[str], None]) -> Manifest:
        task_class = self.pipeline.task(stage)
        params = self.params(stage)  # validated before anything on disk is touched
        inputs = self._load_inputs(stage)
        expected = self.expected(stage, {self.pipeline.stage(stage).inputs[n]: a.id for n, a in inputs.items()})
        target = self.pipeline.artefact_dir(stage)
        try:
            existing = read_manifest(target)
        except ArtefactError as exc:
            log(f"{stage}: existing artefact is unreadable, rebuilding ({exc})")
            existing = None
        if existing is not None and not force and not task_class.always_run:
            reasons = self._reasons_against(existing, expected)
            if not reasons:
                try:
                    verify_files(target, existing)
                    log(f"{stage}: skipped, up to date (params, inputs and code unchanged; {existing.id[:19]})")
                    return existing
                except ArtefactError as exc:
                    log(f"{stage}: existing artefact fails verification, rebuilding ({exc})")
            else:
                log(f"{stage}: rebuilding ({'; '.join(reasons)})")
        return self._execute(stage, task_class, params, inputs, expected, target, log)

    def _reasons_against(self, manifest: Manifest, expected: Expected) -> list[str]:
        reasons = self._own_reasons(manifest, expected)
        changed = sorted(name for name in expected.inputs if manifest.inputs.get(name) != expected.inputs[name])
        if changed:
            reasons.append(f"input changed: {', '.join(changed)}")
        return reasons

    def _load_inputs(self, stage: str) -> dict[str, Artefact]:
        inputs = {}
        for name, upstream in self.pipeline.stage(stage).inputs.items():
            path = self.pipeline.artefact_dir(upstream)
            if read_manifest(path) is None:
                raise ArtefactError(f"stage {stage} needs input {name} from stage {upstream}, which has no artefact")
            inputs[name] = load_artefact(path)
        return inputs

    def _execute(
        self,
        stage: str,
        task_class: type[Task],
        params: StageParams,
        inputs: dict[str, Artefact],
        expected: Expected,
        target,
        log: Callable[[str], None],
    ) -> Manifest:
        log(f"{stage}: running {task_class.qualname()} (profile {self.profile})")
        with ArtefactWriter(target) as writer:
            ctx = RunContext(
                stage=stage,
                out_dir=writer.tmp,
                profile=self.profile,
                project_root=self.pipeline.root,
                progress_factory=self.progress_factory,
            )
            metrics = task_class().run(params, inputs, ctx) or {}
            _check_outputs(stage, task_class, ctx)
            manifest = Manifest(
                stage=stage,
                task=task_class.qualname(),
                schema_=task_class.schema_version,
                profile=self.profile,
                params_sha256=expected.params_sha256,
                code_sha256=expected.code_sha256,
                inputs=expected.inputs,
                files={},
                metrics=to_jsonable(metrics),
                params=params.model_dump(mode="json"),
            )
            manifest = writer.seal(manifest)
        for line in ctx.log_lines:
            log(f"{stage}: {line}")
        log(f"{stage}: wrote {target.relative_to(self.pipeline.root)} ({manifest.id[:19]})")
        return manifest


def _check_outputs(stage: str, task_class: type[Task], ctx: RunContext) -> None:
    for output in task_class.outputs:
        path = ctx.out_dir / output.name
        if not path.is_file():
            raise ArtefactError(f"stage {stage}: task {task_class.qualname()} did not write declared output {output.name}")
        if output.schema is not None:
            try:
                output.schema.model_validate_json(path.read_text())
            except Exception as exc:  # a schema violation is a bug in the task: say which file
                raise ArtefactError(f"stage {stage}: output {output.name} does not match {output.schema.__name__}: {exc}")


def describe(status: StageStatus) -> str:
    text = status.state
    if status.reasons and status.state != MISSING:
        text += ": " + "; ".join(status.reasons)
    return text


def metric_summary(metrics: dict[str, Any], limit: int = 6) -> str:
    """The first few headline numbers, nested metrics flattened to dotted names (single.gp.sae=6.2)."""
    parts = []
    for key, value in flatten(metrics):
        if isinstance(value, bool) or not isinstance(value, (int, float, str)):
            continue
        parts.append(f"{key}={value:.4g}" if isinstance(value, float) else f"{key}={value}")
        if len(parts) == limit:
            break
    return ", ".join(parts)


def flatten(metrics: dict[str, Any], prefix: str = "") -> list[tuple[str, Any]]:
    items = []
    for key, value in metrics.items():
        name = f"{prefix}{key}"
        items += flatten(value, name + ".") if isinstance(value, dict) else [(name, value)]
    return items
