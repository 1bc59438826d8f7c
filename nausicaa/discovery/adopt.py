"""Adopting found effects: a declarative params change, and the refit that goes with it.

A found effect is an entry of the plant's ``effects`` list. ``params/sysid.yaml`` holds a
``plant:`` mapping of nested updates on the airframe's plant, so adopting is adding the
entries to ``plant.effects`` there (:func:`adoption_patch`, :func:`adopt_into`): sysid then
recalibrates with the effect in its prior, and every stage downstream goes stale and
re-runs. Entries compose: a second ``aileron_neutral_offset`` adds to the first, a second
``effectiveness_scale`` multiplies, so adopting on top of earlier adoptions is appending.

:func:`refit` is that recalibration done in place — sysid's own Calibrator with the effects
in the base plant — so the discovery stage can report the error after adoption without
waiting for the pipeline to re-run.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml

from nausicaa.core.errors import ParamsError
from nausicaa.core.params import read_yaml
from nausicaa.dynamics.plant import PlantParams
from nausicaa.flight.records import ThrowRecord
from nausicaa.sysid.calibrate import Calibration, CalibrationSettings, Calibrator
from nausicaa.sysid.parameters import CalibrationParameter, apply, by_name, thesis_parameters


def adoption_patch(found: Sequence[dict[str, Any]], existing: Sequence[dict[str, Any]] = ()) -> dict[str, Any]:
    """The params patch for sysid: ``{plant: {effects: existing + found}}`` (lists replace in a merge)."""
    return {"plant": {"effects": _appended(existing, found)}}


def adoption_yaml(found: Sequence[dict[str, Any]], existing: Sequence[dict[str, Any]] = (), source: str = "") -> str:
    """``adopt.yaml``: the patch with a header saying what it is and how to apply it."""
    header = [
        "# Effects found by stage `discover`" + (f" ({source})" if source else "") + ".",
        "# Adopt them by merging this into params/sysid.yaml (it replaces plant.effects there, and",
        "# already lists the effects the file had), or with nausicaa.discovery.adopt.adopt_into;",
        "# sysid then recalibrates with them and every stage downstream re-runs.",
    ]
    if not found:
        header.append("# Nothing was found: adopting this changes nothing.")
    return "\n".join(header) + "\n" + yaml.safe_dump(adoption_patch(found, existing), sort_keys=False)


def adopt_into(params_yaml_path: str | Path, found_effects: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Append the found effects to ``plant.effects`` of a sysid params file, keeping the rest of the file.

    Entries already in the file are not added again, so adopting the same discovery twice
    changes nothing. Only the top-level ``plant:`` block is rewritten (comments inside it are
    lost); every other line, comments included, stays as it was. Returns the new params data.
    """
    path = Path(params_yaml_path)
    data = read_yaml(path)
    plant = data.get("plant") or {}
    if not isinstance(plant, dict):
        raise ParamsError(f"{path}: field 'plant' must be a mapping of plant updates; found {type(plant).__name__}")
    effects = plant.get("effects") or []
    if not isinstance(effects, list):
        raise ParamsError(f"{path}: field 'plant.effects' must be a list of effect entries; found {type(effects).__name__}")
    for index, entry in enumerate(found_effects):
        if not isinstance(entry, dict) or "name" not in entry:
            raise ParamsError(f"found effect {index}: expected a mapping with a 'name'; found {entry!r}")
    updated = {**plant, "effects": _appended(effects, found_effects)}
    block = yaml.safe_dump({"plant": updated}, sort_keys=False)
    path.write_text(_replace_top_level_block(path.read_text(), "plant", block))
    return {**data, "plant": updated}


def _appended(existing: Sequence[dict[str, Any]], found: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    out = [dict(e) for e in existing]
    out += [dict(e) for e in found if dict(e) not in out]
    return out


def _replace_top_level_block(text: str, key: str, block: str) -> str:
    """Replace the top-level ``key:`` block of a YAML text (or append it) without touching other lines."""
    lines = text.splitlines(keepends=True)
    start = next((i for i, line in enumerate(lines) if re.match(rf"^{re.escape(key)}\s*:", line)), None)
    if start is None:
        separator = "" if not text or text.endswith("\n") else "\n"
        return text + separator + "\n" + block
    end = start + 1
    while end < len(lines) and (not lines[end].strip() or lines[end][0] in " \t"):
        end += 1
    while end > start + 1 and not lines[end - 1].strip():  # leave the blank lines before the next key
        end -= 1
    return "".join(lines[:start]) + block + "".join(lines[end:])


# -- refit ---------------------------------------------------------------------------------------


def prior_plant(calibrated: PlantParams, estimates: dict[str, tuple[float, float]],
                parameters: Sequence[CalibrationParameter] | None = None) -> PlantParams:
    """The plant sysid started from: the calibrated plant with every estimated parameter back at its prior."""
    family = list(parameters or thesis_parameters())
    known = {p.name for p in family}
    unknown = sorted(set(estimates) - known)
    if unknown:
        raise ParamsError(f"calibration estimates name parameters the family does not have: {', '.join(unknown)}")
    chosen = by_name(family, list(estimates))
    return apply(calibrated, chosen, [estimates[p.name][0] for p in chosen])


def refit(prior: PlantParams, found: Sequence[dict[str, Any]], records: Sequence[ThrowRecord],
          settings: CalibrationSettings, parameters: Sequence[CalibrationParameter] | None = None) -> Calibration:
    """sysid's calibration (Algorithms F.1, F.2) again, with the found effects in its base plant."""
    base = prior.with_effects(*found) if found else prior
    return Calibrator(base, settings, parameters).calibrate(records)
