"""Errors a user can act on. Each carries the process exit code the CLI returns."""


class NausicaaError(Exception):
    """Base class: a message meant for the user, never a deep traceback."""

    exit_code = 1


class ParamsError(NausicaaError):
    """A params file has a wrong type, an unknown key or an out-of-range value."""

    exit_code = 2


class InputError(NausicaaError):
    """Input data (a measurement file, a throw folder, a pipeline file) is unusable."""

    exit_code = 2


class StageNotImplemented(NausicaaError):
    """A stage is declared in pipeline.yaml but its task does not exist yet."""

    exit_code = 3

    def __init__(self, stage: str, detail: str = ""):
        self.stage = stage
        message = f"stage {stage} is declared but not implemented"
        super().__init__(message + (f" ({detail})" if detail else ""))


class ArtefactError(NausicaaError):
    """An artefact is missing, incomplete or fails its hash check."""

    exit_code = 4
