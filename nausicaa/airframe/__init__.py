"""The as-built airframe: mass properties from the component list and the aerodynamic strip table.

- :func:`mass_properties` — mass, CG and body-axis inertia from :class:`Component` entries (App. E.5.2);
- :func:`strip_table` — the strips of :class:`LiftingSurface` geometry about a CG (App. F.1.1);
- :func:`plant_from_params` — a :class:`~nausicaa.dynamics.PlantParams` straight from an airframe
  params file (the thesis defaults for everything else), for notebooks and tests.

The stage task lives in :mod:`nausicaa.airframe.task`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from nausicaa.airframe.mass import Component, MassProperties, mass_properties
from nausicaa.airframe.surfaces import ControlSurface, LiftingSurface, flap_effectiveness, strip_table


def plant_from_params(path: str | Path, **updates: Any):
    """The as-built plant from an airframe params YAML (e.g. ``params/airframe.yaml``)."""
    from nausicaa.airframe.task import AirframeParams
    from nausicaa.core.params import load_params
    from nausicaa.dynamics.plant import PlantParams

    params = load_params(AirframeParams, Path(path))
    mass = mass_properties(params.components)
    return PlantParams.from_airframe(mass, strip_table(params.surfaces, mass.cg_build_m), **updates)


__all__ = [
    "Component",
    "ControlSurface",
    "LiftingSurface",
    "MassProperties",
    "flap_effectiveness",
    "mass_properties",
    "plant_from_params",
    "strip_table",
]
