"""Loading a stage's params YAML into its pydantic model, with profiles.

A params file holds thesis-scale numbers at top level. An optional `profiles:`
mapping holds per-profile overrides (`profiles: {smoke: {n_starts: 3}}`): this is
the single mechanism by which a profile scales a stage down. The resolved params
(and the profile name) are what gets hashed into the manifest.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from nausicaa.core.errors import ParamsError

PROFILES = ("thesis", "smoke")


def read_yaml(path: Path) -> dict[str, Any]:
    if not path.exists():
        raise ParamsError(f"{path}: params file not found")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise ParamsError(f"{path}: not valid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise ParamsError(f"{path}: expected a mapping of field names to values, found {type(data).__name__}")
    return data


def merge(base: dict[str, Any], override: dict[str, Any]) -> dict[str, Any]:
    """Recursive dict merge; override wins; nested mappings are merged, lists replaced."""
    merged = dict(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = merge(merged[key], value)
        else:
            merged[key] = value
    return merged


def resolve_profile(data: dict[str, Any], profile: str, source: str) -> dict[str, Any]:
    if profile not in PROFILES:
        raise ParamsError(f"unknown profile {profile!r}; expected one of {', '.join(PROFILES)}")
    overrides = data.pop("profiles", None) or {}
    if not isinstance(overrides, dict) or not all(isinstance(v, dict) for v in overrides.values()):
        raise ParamsError(f"{source}: field 'profiles' must map profile names to mappings of overrides")
    unknown = sorted(set(overrides) - set(PROFILES))
    if unknown:
        raise ParamsError(f"{source}: profiles.{unknown[0]}: unknown profile; expected one of {', '.join(PROFILES)}")
    return merge(data, overrides.get(profile, {}))


def describe_validation_error(exc: ValidationError, source: str) -> str:
    lines = [f"{source}: invalid params ({exc.error_count()} problem{'s' if exc.error_count() > 1 else ''})"]
    for error in exc.errors():
        field = ".".join(str(part) for part in error["loc"]) or "<root>"
        found = error.get("input")
        found_text = repr(found) if not isinstance(found, dict) else "a mapping"
        if error["type"] == "extra_forbidden":
            lines.append(f"  {field}: unknown field (found {found_text}); check the spelling against the stage's params model")
        elif error["type"] == "missing":
            lines.append(f"  {field}: required field is missing")
        else:
            lines.append(f"  {field}: expected {error['msg'].lower()}; found {found_text}")
    return "\n".join(lines)


def validate_params(model: type[BaseModel], data: dict[str, Any], source: str) -> BaseModel:
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise ParamsError(describe_validation_error(exc, source)) from None


def load_params(model: type[BaseModel], path: Path, profile: str = "thesis") -> BaseModel:
    """Read, apply the profile overlay, validate. Raises ParamsError naming file and field."""
    data = resolve_profile(read_yaml(path), profile, str(path))
    return validate_params(model, data, str(path))


class StageParams(BaseModel):
    """Base for every stage's params model: unknown keys are errors, values are immutable."""

    model_config = {"extra": "forbid", "frozen": True}
