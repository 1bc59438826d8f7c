"""The pipeline kernel: typed tasks, content-addressed artefacts, the stage graph."""

from nausicaa.core.artefact import Artefact, ArtefactWriter, Manifest, load_artefact
from nausicaa.core.errors import (
    ArtefactError,
    InputError,
    NausicaaError,
    ParamsError,
    StageNotImplemented,
)
from nausicaa.core.task import Output, RunContext, Task

__all__ = [
    "Artefact",
    "ArtefactError",
    "ArtefactWriter",
    "InputError",
    "Manifest",
    "NausicaaError",
    "Output",
    "ParamsError",
    "RunContext",
    "StageNotImplemented",
    "Task",
    "load_artefact",
]
