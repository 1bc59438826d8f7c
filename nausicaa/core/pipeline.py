"""pipeline.yaml: the declarative stage list, and the graph built from it."""

from __future__ import annotations

import importlib
import os
import sys
from pathlib import Path

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from nausicaa.core.errors import InputError, StageNotImplemented
from nausicaa.core.params import describe_validation_error
from nausicaa.core.task import Task

PIPELINE_FILE = "pipeline.yaml"
ARTEFACTS_DIR = "artefacts"


class StageSpec(BaseModel):
    model_config = ConfigDict(extra="forbid")

    task: str = Field(pattern=r"^[A-Za-z_][\w.]*:[A-Za-z_]\w*$")
    params: str | None = None
    inputs: dict[str, str] = {}
    outputs: list[str] = []
    description: str = ""


class PipelineSpec(BaseModel):
    model_config = ConfigDict(extra="forbid")

    stages: dict[str, StageSpec]


def find_root(start: Path | None = None) -> Path:
    """The project root: NAUSICAA_PROJECT, else the nearest folder upward holding pipeline.yaml."""
    if os.environ.get("NAUSICAA_PROJECT"):
        return Path(os.environ["NAUSICAA_PROJECT"]).resolve()
    here = (start or Path.cwd()).resolve()
    for folder in (here, *here.parents):
        if (folder / PIPELINE_FILE).is_file():
            return folder
    raise InputError(f"no {PIPELINE_FILE} found in {here} or any parent folder (set NAUSICAA_PROJECT)")


class Pipeline:
    """The stage graph of one project folder."""

    def __init__(self, root: Path):
        self.root = root.resolve()
        self.spec = self._read_spec()
        self.order = self._topological_order()
        self._tasks: dict[str, type[Task]] = {}

    def _read_spec(self) -> PipelineSpec:
        path = self.root / PIPELINE_FILE
        try:
            data = yaml.safe_load(path.read_text())
            spec = PipelineSpec.model_validate(data)
        except OSError as exc:
            raise InputError(f"{path}: cannot read ({exc})") from None
        except yaml.YAMLError as exc:
            raise InputError(f"{path}: not valid YAML: {exc}") from None
        except ValidationError as exc:
            raise InputError(describe_validation_error(exc, str(path))) from None
        for name, stage in spec.stages.items():
            for input_name, upstream in stage.inputs.items():
                if upstream not in spec.stages:
                    raise InputError(f"{path}: stages.{name}.inputs.{input_name}: unknown stage {upstream!r}")
        return spec

    def _topological_order(self) -> list[str]:
        """Run order: dependencies first, otherwise the order of pipeline.yaml."""
        remaining = {name: set(stage.inputs.values()) for name, stage in self.spec.stages.items()}
        order: list[str] = []
        while remaining:
            ready = [name for name, parents in remaining.items() if parents <= set(order)]
            if not ready:
                cycle = ", ".join(sorted(remaining))
                raise InputError(f"{self.root / PIPELINE_FILE}: stages form a cycle among: {cycle}")
            order.append(ready[0])
            del remaining[ready[0]]
        return order

    @property
    def stages(self) -> dict[str, StageSpec]:
        return self.spec.stages

    def stage(self, name: str) -> StageSpec:
        if name not in self.spec.stages:
            known = ", ".join(self.order)
            raise InputError(f"unknown stage {name!r}; pipeline.yaml declares: {known}")
        return self.spec.stages[name]

    def artefact_dir(self, name: str) -> Path:
        return self.root / ARTEFACTS_DIR / name

    def params_path(self, name: str) -> Path | None:
        params = self.stage(name).params
        return self.root / params if params else None

    def downstream(self, name: str) -> list[str]:
        """Stages that depend on `name`, directly or not, in run order."""
        affected = {name}
        for stage in self.order:
            if set(self.stages[stage].inputs.values()) & affected:
                affected.add(stage)
        return [stage for stage in self.order if stage in affected and stage != name]

    def upstream(self, name: str) -> list[str]:
        self.stage(name)
        needed: set[str] = set()
        frontier = [name]
        while frontier:
            for parent in self.stages[frontier.pop()].inputs.values():
                if parent not in needed:
                    needed.add(parent)
                    frontier.append(parent)
        return [stage for stage in self.order if stage in needed]

    def task(self, name: str) -> type[Task]:
        """Import the stage's task class; StageNotImplemented when it does not exist yet."""
        if name not in self._tasks:
            self._tasks[name] = self._import_task(name)
        return self._tasks[name]

    def _import_task(self, name: str) -> type[Task]:
        module_name, class_name = self.stage(name).task.split(":")
        if str(self.root) not in sys.path:
            sys.path.insert(0, str(self.root))
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name and module_name.startswith(exc.name):
                raise StageNotImplemented(name, f"no module {module_name}") from None
            raise
        task = getattr(module, class_name, None)
        if task is None:
            raise StageNotImplemented(name, f"{module_name} has no class {class_name}")
        if not (isinstance(task, type) and issubclass(task, Task)):
            raise InputError(f"pipeline.yaml: stages.{name}.task: {self.stage(name).task} is not a Task class")
        self._check_declaration(name, task)
        return task

    def _check_declaration(self, name: str, task: type[Task]) -> None:
        spec = self.stage(name)
        where = f"{self.root / PIPELINE_FILE}: stages.{name}"
        if set(spec.inputs) != set(task.inputs):
            raise InputError(
                f"{where}.inputs: declares {sorted(spec.inputs)} but {spec.task} takes {sorted(task.inputs)}"
            )
        declared = [output.name for output in task.outputs]
        if sorted(spec.outputs) != sorted(declared):
            raise InputError(f"{where}.outputs: declares {sorted(spec.outputs)} but {spec.task} writes {sorted(declared)}")
        for input_name, upstream in spec.inputs.items():
            expected = task.inputs[input_name]
            try:
                produced = self.task(upstream)
            except StageNotImplemented:
                continue
            if not issubclass(produced, expected):
                raise InputError(
                    f"{where}.inputs.{input_name}: stage {upstream} produces {produced.qualname()}, "
                    f"but {spec.task} expects {expected.qualname()}"
                )

    def code_paths(self, name: str) -> list[Path]:
        """Source folders whose content is the stage's code hash: its own package plus declared extras."""
        task = self.task(name)
        paths = {_source_path(task.__module__)}
        paths.update(_source_path(package, is_package=True) for package in task.code)
        return sorted(paths)


def _source_path(module_name: str, is_package: bool = False) -> Path:
    module = importlib.import_module(module_name)
    file = Path(module.__file__).resolve()
    if is_package or file.name == "__init__.py":
        return file.parent
    parent = module_name.rpartition(".")[0]
    return file.parent if parent else file
