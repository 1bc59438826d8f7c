"""Content-addressed artefacts: a folder of files sealed by manifest.json.

The manifest records the sha256 of every file, of the resolved params, of each
input artefact and of the stage's code; the artefact id is the sha256 of the
canonical JSON of those fields (timestamps and metrics are left out, so the same
inputs give the same id on any machine and in any directory).

Writes go to a hidden temporary folder beside the target and are renamed into
place only after manifest.json is written, so an interrupted run never leaves a
folder that looks complete. Loading re-hashes every file.
"""

from __future__ import annotations

import json
import os
import shutil
import uuid
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, ValidationError

from nausicaa import __version__
from nausicaa.core.errors import ArtefactError
from nausicaa.core.hashing import sha256_file, sha256_json

MANIFEST = "manifest.json"


class Manifest(BaseModel):
    model_config = ConfigDict(extra="forbid")

    stage: str
    task: str
    schema_: int = 1
    profile: str
    params_sha256: str
    code_sha256: str
    inputs: dict[str, str]
    files: dict[str, str]
    id: str = ""
    metrics: dict[str, Any] = {}
    params: dict[str, Any] = {}
    created_utc: str = ""
    nausicaa_version: str = __version__

    def identity(self) -> dict[str, Any]:
        """The fields the id is the hash of."""
        return {
            "stage": self.stage,
            "task": self.task,
            "schema": self.schema_,
            "profile": self.profile,
            "params_sha256": self.params_sha256,
            "code_sha256": self.code_sha256,
            "inputs": self.inputs,
            "files": self.files,
        }

    def compute_id(self) -> str:
        return "sha256:" + sha256_json(self.identity())

    def to_json(self) -> str:
        data = self.model_dump()
        data["schema"] = data.pop("schema_")
        # Insertion order, so the metrics read in the order the stage reports them.
        return json.dumps(data, indent=2, allow_nan=False) + "\n"

    @classmethod
    def from_file(cls, path: Path) -> "Manifest":
        try:
            data = json.loads(path.read_text())
            data["schema_"] = data.pop("schema", 1)
            return cls.model_validate(data)
        except (OSError, json.JSONDecodeError, ValidationError, AttributeError) as exc:
            raise ArtefactError(f"{path}: unreadable manifest ({exc.__class__.__name__}: {exc})") from None


class Artefact:
    """A loaded, verified artefact: files by name, parsed JSON, metrics, id."""

    def __init__(self, path: Path, manifest: Manifest):
        self.path = path
        self.manifest = manifest

    @property
    def id(self) -> str:
        return self.manifest.id

    @property
    def metrics(self) -> dict[str, Any]:
        return self.manifest.metrics

    def file(self, name: str) -> Path:
        if name not in self.manifest.files:
            raise ArtefactError(f"{self.path}: artefact of stage {self.manifest.stage} has no file {name!r}")
        return self.path / name

    def json(self, name: str, schema: type[BaseModel] | None = None) -> Any:
        text = self.file(name).read_text()
        if schema is None:
            return json.loads(text)
        try:
            return schema.model_validate_json(text)
        except ValidationError as exc:
            raise ArtefactError(f"{self.path / name}: does not match schema {schema.__name__}: {exc}") from None


def verify_files(path: Path, manifest: Manifest) -> None:
    for name, expected in sorted(manifest.files.items()):
        file = path / name
        if not file.is_file():
            raise ArtefactError(f"{file}: listed in the manifest but missing")
        if "sha256:" + sha256_file(file) != expected:
            raise ArtefactError(f"{file}: content does not match its manifest hash (corrupted or edited)")
    if manifest.compute_id() != manifest.id:
        raise ArtefactError(f"{path / MANIFEST}: id does not match the manifest content")


def read_manifest(path: Path) -> Manifest | None:
    """The manifest of a complete artefact folder, unverified; None when absent."""
    file = path / MANIFEST
    return Manifest.from_file(file) if file.is_file() else None


def load_artefact(path: Path, verify: bool = True) -> Artefact:
    manifest = read_manifest(path)
    if manifest is None:
        raise ArtefactError(f"{path}: no artefact here (missing {MANIFEST}); run its stage first")
    if verify:
        verify_files(path, manifest)
    return Artefact(path, manifest)


class ArtefactWriter:
    """Context manager: a temporary output folder that becomes the artefact on seal()."""

    def __init__(self, target: Path):
        self.target = target
        self.tmp = target.parent / f".{target.name}.tmp-{uuid.uuid4().hex[:8]}"

    def __enter__(self) -> "ArtefactWriter":
        self.tmp.mkdir(parents=True)
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        # Any failure, KeyboardInterrupt included, discards the temporary folder.
        if self.tmp.exists():
            shutil.rmtree(self.tmp, ignore_errors=True)

    def seal(self, manifest: Manifest) -> Manifest:
        names = sorted(
            p.relative_to(self.tmp).as_posix() for p in self.tmp.rglob("*") if p.is_file() and p.name != MANIFEST
        )
        manifest.files = {name: "sha256:" + sha256_file(self.tmp / name) for name in names}
        manifest.id = manifest.compute_id()
        manifest.created_utc = datetime.now(timezone.utc).isoformat(timespec="seconds")
        (self.tmp / MANIFEST).write_text(manifest.to_json())
        self._swap_into_place()
        return manifest

    def _swap_into_place(self) -> None:
        old = self.target.parent / f".{self.target.name}.old-{uuid.uuid4().hex[:8]}"
        if self.target.exists():
            os.replace(self.target, old)
        os.replace(self.tmp, self.target)
        shutil.rmtree(old, ignore_errors=True)
