"""sha256 of files, folders of source code and canonical JSON."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any


def sha256_file(path: Path) -> str:
    with open(path, "rb") as handle:
        return hashlib.file_digest(handle, "sha256").hexdigest()


def canonical_json(value: Any) -> str:
    """JSON with sorted keys and no whitespace: equal data gives equal bytes."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=True, allow_nan=False)


def sha256_json(value: Any) -> str:
    return hashlib.sha256(canonical_json(value).encode()).hexdigest()


def sha256_source(folders: list[Path]) -> str:
    """Hash of every .py file under the folders, keyed by relative path.

    Paths are relative to each folder's parent so that the same code checked out
    in another directory hashes the same.
    """
    digest = hashlib.sha256()
    for folder in sorted(folders):
        files = [folder] if folder.is_file() else sorted(folder.rglob("*.py"))
        for file in files:
            if "__pycache__" in file.parts:
                continue
            relative = file.relative_to(folder.parent).as_posix()
            digest.update(relative.encode() + b"\0" + sha256_file(file).encode() + b"\n")
    return digest.hexdigest()


def sha256_tree(path: Path) -> str:
    """Hash of a file, or of every file under a folder keyed by its relative path."""
    if path.is_file():
        return sha256_file(path)
    digest = hashlib.sha256()
    for file in sorted(p for p in path.rglob("*") if p.is_file()):
        digest.update(file.relative_to(path).as_posix().encode() + b"\0" + sha256_file(file).encode() + b"\n")
    return digest.hexdigest()
