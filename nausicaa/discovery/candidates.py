"""The library of candidate effects: named, physically meaningful terms the plant may lack.

A candidate is one entry of the plant's ``effects`` list (an effect type of
:mod:`nausicaa.dynamics.effects` with its fields) whose ``value`` is left free:
``value = baseline + coefficient``, the baseline being the value that changes nothing
(0 for additive terms, 1 for a multiplicative scale). Its **regressor** is found the same
way for every candidate: the change of the model's predicted body loads at the measured
states when the coefficient moves by a small ``step``, divided by the step — the
linearisation of the equation error in that coefficient, with the realised surface state
recomputed for the perturbed plant (so a neutral offset or a delay acts through the
actuators, a residual coefficient through the aerodynamics, ground effect through its loads
hook). The vocabulary is data: :func:`default_library` below, or a list in params.

The default library, and how the virtual arena's truth effects (``nausicaa.twin.glider``)
map onto it — a planted truth of size ``v`` should be found with coefficient ``c``:

=================================================  ==============================  ==========
truth effect (twin)                                candidate                       c
=================================================  ==============================  ==========
``{aileron,elevator,rudder}_neutral_offset`` (rad)  same name                       v (rad)
``{axis}_effectiveness_scale`` (factor)             ``{axis}_effectiveness_scale``  v - 1
``extra_command_delay`` (s)                         ``extra_command_delay``         v (s)
``extra_drag`` (ΔC_D)                               ``CD_bias``                     v
``pitch_moment_bias`` (ΔC_m)                        ``Cm_bias``                     v
``cy_beta_error``, ``cl_beta_error``,               ``CY_beta``, ``Cl_beta``,       v (per rad)
``cn_beta_error``                                   ``Cn_beta``
``cl_p_error``, ``cn_p_error``,                     ``Cl_p_hat``, ``Cn_p_hat``,     v (per unit
``cl_r_error``, ``cn_r_error``, ``cm_q_error``      ``Cl_r_hat``, ``Cn_r_hat``,     normalised
                                                    ``Cm_q_hat``                    rate)
``ground_effect`` (gain)                            ``ground_effect``               v
``span_gradient_roll`` (Cl per ΔW/V)                ``span_gradient_roll``          v
``cg_offset_{x,y,z}``, ``lateral_gusts``            not in the library (they act on
                                                    the geometry and on the air)
=================================================  ==============================  ==========

Besides these, every residual target (CL, CD, CY, Cl, Cm, Cn) is paired with every
feature (bias, α, β, p̂, q̂, r̂), and a few cross-couplings with the surfaces
(Cl·δr, Cn·δa, Cm·δa, CY·δa, CY·δr) are offered.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from nausicaa.dynamics.effects import EffectSpec, bind_effect
from nausicaa.dynamics.plant import PlantParams
from nausicaa.dynamics.residuals import FEATURES, TARGETS
from nausicaa.discovery.residuals import Differentiation, MeasuredMotion, model_loads


class Candidate(BaseModel):
    """One named effect with a free coefficient; see the module docstring."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str = Field(min_length=1)
    effect: dict[str, Any] = Field(description="the effect entry without its value: {name: <registered type>, ...}")
    step: float = Field(gt=0.0, description="coefficient step of the finite-difference regressor")
    baseline: float = Field(0.0, description="the effect value that changes nothing")
    unit: str = ""

    @field_validator("effect")
    @classmethod
    def _names_a_registered_effect(cls, value: dict[str, Any]) -> dict[str, Any]:
        if "value" in value:
            raise ValueError("leave 'value' out of the effect: the coefficient sets it")
        try:
            bind_effect(EffectSpec(**value, value=1.0))
        except (ValueError, TypeError) as exc:
            raise ValueError(str(exc)) from None
        return value

    def spec(self, coefficient: float) -> dict[str, Any]:
        """The plant ``effects`` entry for this coefficient."""
        return {**self.effect, "value": float(self.baseline + coefficient)}

    def admissible(self, coefficient: float) -> bool:
        """Whether the effect type accepts this coefficient (a delay cannot be negative, a scale must stay positive)."""
        try:
            bind_effect(EffectSpec(**self.spec(coefficient)))
        except ValueError:
            return False
        return True


class Library(BaseModel):
    """An ordered set of candidates with unique names."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    candidates: tuple[Candidate, ...] = Field(min_length=1)

    @model_validator(mode="after")
    def _unique_names(self) -> "Library":
        names = [c.name for c in self.candidates]
        repeated = sorted({n for n in names if names.count(n) > 1})
        if repeated:
            raise ValueError(f"candidate names must be unique; repeated: {', '.join(repeated)}")
        return self

    @property
    def names(self) -> list[str]:
        return [c.name for c in self.candidates]

    def __getitem__(self, name: str) -> Candidate:
        for candidate in self.candidates:
            if candidate.name == name:
                return candidate
        raise KeyError(f"no candidate {name!r}; the library has {', '.join(self.names)}")

    def __len__(self) -> int:
        return len(self.candidates)


CROSS_COUPLINGS = (("Cl", "delta_r"), ("Cn", "delta_a"), ("Cm", "delta_a"), ("CY", "delta_a"), ("CY", "delta_r"))
RESIDUAL_FEATURES = ("bias", "alpha", "beta", "p_hat", "q_hat", "r_hat")


def default_library() -> Library:
    """Surface offsets, effectiveness scales, extra delay, residual coefficients, couplings, span gradient, ground effect."""
    candidates = []
    for axis in ("aileron", "elevator", "rudder"):
        candidates.append(Candidate(name=f"{axis}_neutral_offset", effect={"name": f"{axis}_neutral_offset"},
                                    step=0.005, unit="rad"))
    for axis in ("aileron", "elevator", "rudder"):
        candidates.append(Candidate(name=f"{axis}_effectiveness_scale", effect={"name": "effectiveness_scale",
                                    "axis": axis}, step=0.05, baseline=1.0, unit="scale - 1"))
    # One simulator step: the simulator resolves command arrivals to its 200 Hz steps, so a
    # smaller step would move no arrival at all.
    candidates.append(Candidate(name="extra_command_delay", effect={"name": "extra_command_delay"}, step=0.005,
                                unit="s"))
    for target in TARGETS:
        for feature in RESIDUAL_FEATURES:
            candidates.append(residual_candidate(target, feature))
    for target, feature in CROSS_COUPLINGS:
        candidates.append(residual_candidate(target, feature))
    candidates.append(Candidate(name="span_gradient_roll", effect={"name": "span_gradient_roll"}, step=0.1,
                                unit="Cl per (dW/V)"))
    candidates.append(Candidate(name="ground_effect", effect={"name": "ground_effect"}, step=0.1, unit="gain"))
    return Library(candidates=tuple(candidates))


def residual_candidate(target: str, feature: str, regime: str = "all") -> Candidate:
    if target not in TARGETS or feature not in FEATURES:
        raise ValueError(f"residual candidate: target must be one of {TARGETS} and feature one of {FEATURES}")
    unit = {"bias": "", "alpha": "per rad", "beta": "per rad"}.get(feature, "per unit " + feature)
    suffix = "" if regime == "all" else f"_{regime}"
    return Candidate(name=f"{target}_{feature}{suffix}", step=0.01, unit=unit,
                     effect={"name": "residual_coefficient", "target": target, "feature": feature, "regime": regime})


# -- regressors ------------------------------------------------------------------------------------


def with_coefficients(plant: PlantParams, candidates: Sequence[Candidate], coefficients: Sequence[float]) -> PlantParams:
    """The plant with each candidate added at its coefficient."""
    specs = [c.spec(v) for c, v in zip(candidates, coefficients)]
    return plant.with_effects(*specs) if specs else plant


def regressors(plant: PlantParams, motions: Sequence[MeasuredMotion], library: Library,
               settings: Differentiation = Differentiation(), present: dict[str, float] | None = None,
               reference: list[np.ndarray] | None = None) -> list[np.ndarray]:
    """Per throw, the (K, 6, C) change of the predicted loads per unit of each candidate's coefficient.

    ``present`` holds candidates already in the linearisation point at a coefficient
    (name -> value): their own regressor then moves that coefficient, and every other
    candidate is added on top of them. ``reference`` are the loads at that point, when known.
    """
    present = dict(present or {})
    point = [library[n] for n in present]
    base = with_coefficients(plant, point, list(present.values()))
    reference = reference if reference is not None else model_loads(base, motions, settings)
    columns = []
    for candidate in library.candidates:
        moved = dict(present)
        moved[candidate.name] = moved.get(candidate.name, 0.0) + candidate.step
        perturbed = with_coefficients(plant, [library[n] for n in moved], list(moved.values()))
        shifted = model_loads(perturbed, motions, settings)
        columns.append([(s - r) / candidate.step for s, r in zip(shifted, reference)])
    return [np.stack([column[k] for column in columns], axis=-1) for k in range(len(motions))]
