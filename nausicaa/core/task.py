"""The typed task interface every stage implements.

A task declares, as class attributes:

- ``Params``: a pydantic model (subclass of StageParams) for its params file;
- ``inputs``: input name -> the task class expected to have produced it
  (pipeline.yaml maps each input name to an upstream stage);
- ``outputs``: the files it writes, each an ``Output`` (with a pydantic schema
  when the file is JSON, so it is validated before the artefact is sealed);
- ``code``: extra library packages whose source belongs to its code hash
  (its own package is always included).

``run`` receives validated params, loaded (hash-verified) input artefacts and a
context with the output folder, the profile and progress reporting. It returns
the headline metrics for the manifest.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar, TypeVar

from pydantic import BaseModel

from nausicaa.core.params import StageParams

if TYPE_CHECKING:
    from nausicaa.core.artefact import Artefact

T = TypeVar("T")


@dataclass(frozen=True)
class Output:
    """One declared output file of a task."""

    name: str
    schema: type[BaseModel] | None = None
    figure: bool = False
    description: str = ""


@dataclass
class RunContext:
    """What a running task may touch: its output folder, the profile, progress."""

    stage: str
    out_dir: Path
    profile: str = "thesis"
    project_root: Path | None = None  # only for stages that read the whole project (the report)
    progress_factory: Any = None
    log_lines: list[str] = field(default_factory=list)

    def path(self, name: str) -> Path:
        target = self.out_dir / name
        target.parent.mkdir(parents=True, exist_ok=True)
        return target

    def write_json(self, name: str, value: BaseModel | dict | list) -> Path:
        target = self.path(name)
        if isinstance(value, BaseModel):
            text = value.model_dump_json(indent=2)
        else:
            text = json.dumps(value, indent=2, sort_keys=True, allow_nan=False)
        target.write_text(text + "\n")
        return target

    def write_csv(self, name: str, rows: list[dict]) -> Path:
        """One row per dict, columns in the first row's key order (an empty table is one blank line)."""
        import csv

        target = self.path(name)
        with open(target, "w", newline="") as handle:
            if not rows:
                handle.write("\n")
                return target
            writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        return target

    def save_figure(self, name: str, figure: Any) -> Path:
        """Save a matplotlib figure reproducibly (no timestamps in the file)."""
        from nausicaa.core.figures import save_figure

        return save_figure(figure, self.path(name))

    def progress(self, items: Iterable[T], total: int | None = None, description: str = "") -> Iterator[T]:
        if self.progress_factory is None:
            yield from items
            return
        yield from self.progress_factory(items, total=total, description=description or self.stage)

    def log(self, message: str) -> None:
        self.log_lines.append(message)


class Task:
    """Base class of every stage task; see the module docstring."""

    Params: ClassVar[type[StageParams]] = StageParams
    inputs: ClassVar[dict[str, type["Task"]]] = {}
    outputs: ClassVar[tuple[Output, ...]] = ()
    code: ClassVar[tuple[str, ...]] = ()
    schema_version: ClassVar[int] = 1
    always_run: ClassVar[bool] = False  # e.g. the report: it reads whatever exists, so never skip it

    def run(self, params: Any, inputs: dict[str, "Artefact"], ctx: RunContext) -> dict[str, Any]:
        raise NotImplementedError

    @classmethod
    def external_data(cls, params: Any, root: Path) -> dict[str, Path]:
        """Data read from outside the pipeline (a lab folder), by the name params give it.

        Their content is hashed into the manifest's inputs, so the stage goes stale
        when the data changes, not only when the path does.
        """
        return {}

    @classmethod
    def qualname(cls) -> str:
        return f"{cls.__module__}:{cls.__qualname__}"

    @classmethod
    def output(cls, name: str) -> Output:
        for output in cls.outputs:
            if output.name == name:
                return output
        raise KeyError(name)

    @classmethod
    def figures(cls) -> list[str]:
        return [output.name for output in cls.outputs if output.figure]

    @classmethod
    def report_html(cls, artefact: "Artefact") -> str:
        """Extra HTML for this stage's report section (tables); headline metrics and figures are automatic."""
        return ""
