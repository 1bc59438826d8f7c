"""The calibrated parameters theta_aero (eq. 6.17): where each lives in PlantParams, its prior and bounds.

A parameter is addressed by a dotted path into ``PlantParams`` (``residuals.cm_attached``,
``residuals.yaw_attached.beta``, ``control.effectiveness_attached.0``). Its prior is the
value the base plant already carries (Tables F.9-F.12, or an earlier calibration), and
``prior_sd`` is the width of the Gaussian prior behind the regulariser of eq. 6.18:
a parameter the data cannot see stays within about one prior_sd of where it started.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from nausicaa.dynamics.plant import PlantParams

Group = Literal["longitudinal", "lateral", "surface"]


class CalibrationParameter(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str
    path: str = Field(description="dotted path into PlantParams; a trailing integer indexes a vector")
    group: Group
    prior_sd: float = Field(gt=0.0)
    lower: float = -np.inf
    upper: float = np.inf

    @model_validator(mode="after")
    def _ordered_bounds(self) -> "CalibrationParameter":
        if not self.lower < self.upper:
            raise ValueError(f"{self.name}: lower bound {self.lower} must be below upper bound {self.upper}")
        return self


def _lateral(component: str, regime: str, target: str) -> list[CalibrationParameter]:
    sd = {"bias": 0.005, "beta": 0.05, "p_hat": 0.1, "r_hat": 0.1}
    return [
        CalibrationParameter(name=f"{target}_{feature}_{regime}", path=f"residuals.{component}_{regime}.{feature}",
                             group="lateral", prior_sd=sd[feature] * (3.0 if target == "CY" else 1.0))
        for feature in ("bias", "beta", "p_hat", "r_hat")
    ]


def thesis_parameters() -> list[CalibrationParameter]:
    """The residual family of eq. 6.17: theta_m, theta_lat (attached regime) and theta_delta.

    Prior widths are ours (the thesis gives the regulariser's form, not its weights):
    about a third of a typical coefficient's magnitude for the pitch terms, and small
    values for the lateral ones, which launch variation makes hardest to isolate (6.2.3).
    """
    longitudinal = [
        CalibrationParameter(name="Cm_att", path="residuals.cm_attached", group="longitudinal", prior_sd=0.03),
        CalibrationParameter(name="Cm_tr", path="residuals.cm_transition", group="longitudinal", prior_sd=0.03),
        CalibrationParameter(name="Cm_post", path="residuals.cm_post_stall", group="longitudinal", prior_sd=0.03),
        CalibrationParameter(name="Cmq_post", path="residuals.cmq_post_stall", group="longitudinal", prior_sd=1.0,
                             lower=0.0, upper=10.0),
        # Table F.9 calibrates the fuselage drag area (scale 5.0): the one drag term of the family.
        CalibrationParameter(name="fuselage_drag_area", path="aero.fuselage_drag_area_m2", group="longitudinal",
                             prior_sd=4e-4, lower=0.0, upper=5e-3),
    ]
    lateral = _lateral("side_force", "attached", "CY") + _lateral("roll", "attached", "Cl") + _lateral(
        "yaw", "attached", "Cn"
    )
    surfaces = [
        CalibrationParameter(name=f"gamma_{axis}_{regime}", path=f"control.effectiveness_{regime}.{index}",
                             group="surface", prior_sd=0.25, lower=0.2, upper=1.0)
        for regime in ("attached",)
        for index, axis in enumerate("aer")
    ]
    return longitudinal + lateral + surfaces


def by_name(parameters: Sequence[CalibrationParameter], names: Sequence[str]) -> list[CalibrationParameter]:
    known = {p.name: p for p in parameters}
    missing = [n for n in names if n not in known]
    if missing:
        raise KeyError(f"unknown calibration parameter(s) {missing}; known: {', '.join(known)}")
    return [known[n] for n in names]


def read_values(plant: PlantParams, parameters: Sequence[CalibrationParameter]) -> np.ndarray:
    data = plant.model_dump(mode="python")
    return np.array([float(_get(data, p.path)) for p in parameters])


def update_mapping(parameters: Sequence[CalibrationParameter], values: np.ndarray,
                   plant: PlantParams) -> dict[str, Any]:
    """The nested partial mapping that sets the parameters to `values` on `plant` (for PlantParams.with_updates)."""
    data = plant.model_dump(mode="json")
    updates: dict[str, Any] = {}
    for parameter, value in zip(parameters, values):
        _set(updates, data, parameter.path, float(value))
    return updates


def apply(plant: PlantParams, parameters: Sequence[CalibrationParameter], values: np.ndarray) -> PlantParams:
    if not parameters:
        return plant
    return plant.with_updates(update_mapping(parameters, values, plant), "calibration candidate")


def _get(data: Any, path: str) -> Any:
    for key in path.split("."):
        data = data[int(key)] if key.isdigit() else data[key]
    return data


def _set(updates: dict[str, Any], data: dict[str, Any], path: str, value: float) -> None:
    keys = path.split(".")
    if keys[-1].isdigit():  # a vector component: replace the whole vector (lists replace in a merge)
        vector_path, index = keys[:-1], int(keys[-1])
        current = list(_get(updates, ".".join(vector_path)) if _has(updates, vector_path) else _get(data, ".".join(vector_path)))
        current[index] = value
        keys, value = vector_path, current
    node = updates
    for key in keys[:-1]:
        node = node.setdefault(key, {})
    node[keys[-1]] = value


def _has(data: dict[str, Any], keys: list[str]) -> bool:
    for key in keys:
        if not isinstance(data, dict) or key not in data:
            return False
        data = data[key]
    return True
