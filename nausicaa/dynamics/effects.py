"""Named additive effect terms on the plant: the one way to add physics by name.

A plant lists its extra effects as data::

    effects:
      - {name: aileron_neutral_offset, value: 0.026}
      - {name: residual_coefficient, target: Cl, feature: beta, regime: all, value: -0.05}
      - {name: extra_command_delay, value: 0.010}

System identification and discovery add terms this way, and the virtual arena plants
its "truth effects" the same way (registering its own effect types if it needs new
ones). Each name maps to an :class:`EffectTerm` subclass in a registry. An effect
type validates its own fields with a pydantic ``Params`` model and acts through one
or more of three hooks:

``residual_terms(p)``
    Contributes :class:`~nausicaa.dynamics.residuals.ResidualTerm` rows
    (coefficient x feature x regime weight at the CG). These are compiled into the
    hot loop, so they cost almost nothing per step. Prefer this hook.
``adjust_actuator(p, settings)``
    Edits the plant's :class:`ActuatorSettings` (neutral offset, effectiveness
    scale, delays, time constants) once, before a rollout.
``loads(p, air)``
    Any other body force/moment: a vectorised numpy function of :class:`AirData`
    returning ``(M, 6)`` = [X, Y, Z, L, M, N] in body axes (N, N m), added to the
    aerodynamic loads at every RK4 stage. Flexible but evaluated in Python, once per
    stage for all rollouts that carry the effect.

Register a new effect type with the decorator::

    @register_effect
    class GroundEffect(EffectTerm):
        name = "ground_effect"
        description = "..."
        class Params(EffectParams):
            gain: float
        def loads(self, p, air):
            ...
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from nausicaa.dynamics.residuals import Feature, Regime, ResidualTerm, Target

AXES = ("aileron", "elevator", "rudder")
Axis = Literal["aileron", "elevator", "rudder"]


class EffectParams(BaseModel):
    """Base for an effect type's fields (everything but ``name``)."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class EffectSpec(BaseModel):
    """One entry of ``PlantParams.effects``: a registered name plus that effect's fields."""

    model_config = ConfigDict(extra="allow", frozen=True)

    name: str

    def fields(self) -> dict[str, Any]:
        return dict(self.model_extra or {})


@dataclass
class ActuatorSettings:
    """Per-plant actuator and latency numbers, after effects have adjusted them."""

    neutral_offset_rad: np.ndarray  # (3,) added to every surface target
    effectiveness_scale: np.ndarray  # (3,) multiplies the aerodynamic control effectiveness
    tau_s: np.ndarray  # (3,) first-order surface time constants
    state_delay_s: float
    command_delay_s: float
    jitter_s: float


@dataclass(frozen=True)
class AirData:
    """What a ``loads`` hook sees for M rollouts at one RK4 stage (body axes, SI)."""

    t: np.ndarray  # (M,)
    state: np.ndarray  # (M, 15)
    air_velocity: np.ndarray  # (M, 3) velocity of the CG relative to the air, body axes
    airspeed: np.ndarray  # (M,)
    alpha: np.ndarray  # (M,) rad
    beta: np.ndarray  # (M,) rad
    p_hat: np.ndarray  # (M,)
    q_hat: np.ndarray
    r_hat: np.ndarray
    qbar: np.ndarray  # (M,) Pa
    wind: np.ndarray  # (M, S + 1, 3) arena-frame wind at each strip centre, last row at the CG
    strip_position: np.ndarray  # (M, S, 3) body axes, from the CG
    strip_normal: np.ndarray  # (M, S, 3)
    strip_area: np.ndarray  # (M, S)
    s_ref: np.ndarray  # (M,)
    b_ref: np.ndarray
    c_ref: np.ndarray


class EffectTerm:
    """Base class of a named effect type; see the module docstring."""

    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    Params: ClassVar[type[EffectParams]] = EffectParams

    def residual_terms(self, p: Any) -> list[ResidualTerm]:
        return []

    def adjust_actuator(self, p: Any, settings: ActuatorSettings) -> None:
        return None

    def loads(self, p: Any, air: AirData) -> np.ndarray | None:
        return None

    @classmethod
    def has_loads(cls) -> bool:
        return cls.loads is not EffectTerm.loads


_REGISTRY: dict[str, type[EffectTerm]] = {}


def register_effect(cls: type[EffectTerm]) -> type[EffectTerm]:
    """Class decorator: make an effect type available by its ``name``."""
    if not cls.name:
        raise TypeError(f"{cls.__name__}: an effect type needs a non-empty `name`")
    if cls.name in _REGISTRY and _REGISTRY[cls.name] is not cls:
        raise TypeError(f"effect name {cls.name!r} is already registered by {_REGISTRY[cls.name].__qualname__}")
    _REGISTRY[cls.name] = cls
    return cls


def registered_effects() -> dict[str, str]:
    """Name -> one-line description of every registered effect type."""
    return {name: cls.description for name, cls in sorted(_REGISTRY.items())}


@dataclass(frozen=True)
class BoundEffect:
    """An effect type with its validated fields."""

    term: EffectTerm
    params: EffectParams

    @property
    def name(self) -> str:
        return self.term.name


def bind_effect(spec: EffectSpec) -> BoundEffect:
    """Look the name up and validate the fields; ValueError with a specific message otherwise."""
    cls = _REGISTRY.get(spec.name)
    if cls is None:
        known = ", ".join(sorted(_REGISTRY)) or "none"
        raise ValueError(f"unknown effect {spec.name!r}; registered effects: {known}")
    try:
        params = cls.Params.model_validate(spec.fields())
    except ValidationError as exc:
        problems = "; ".join(f"{'.'.join(map(str, e['loc'])) or '<fields>'}: {e['msg']}" for e in exc.errors())
        raise ValueError(f"effect {spec.name!r}: {problems}") from None
    return BoundEffect(cls(), params)


def _axis_index(axis: str) -> int:
    return AXES.index(axis)


# -- residual coefficients (compiled into the kernel) ---------------------------------------


@register_effect
class ResidualCoefficient(EffectTerm):
    name = "residual_coefficient"
    description = "C_target += value * feature * regime weight at the CG (any target, feature and regime)"

    class Params(EffectParams):
        target: Target
        feature: Feature
        regime: Regime = "all"
        value: float

    def residual_terms(self, p: Params) -> list[ResidualTerm]:
        return [ResidualTerm(target=p.target, feature=p.feature, regime=p.regime, value=p.value)]


# -- actuator and latency --------------------------------------------------------------------


class _Value(EffectParams):
    value: float


class _AxisValue(EffectParams):
    axis: Axis
    value: float


@register_effect
class SurfaceNeutralOffset(EffectTerm):
    name = "surface_neutral_offset"
    description = "a surface sits `value` rad from where it is commanded (added to its target)"
    Params = _AxisValue

    def adjust_actuator(self, p: _AxisValue, settings: ActuatorSettings) -> None:
        settings.neutral_offset_rad[_axis_index(p.axis)] += p.value


def _neutral_offset_for(axis: str) -> type[EffectTerm]:
    class NeutralOffset(EffectTerm):
        name = f"{axis}_neutral_offset"
        description = f"the {axis} sits `value` rad from where it is commanded"
        Params = _Value

        def adjust_actuator(self, p: _Value, settings: ActuatorSettings) -> None:
            settings.neutral_offset_rad[_axis_index(axis)] += p.value

    NeutralOffset.__name__ = NeutralOffset.__qualname__ = f"{axis.capitalize()}NeutralOffset"
    return register_effect(NeutralOffset)


AileronNeutralOffset = _neutral_offset_for("aileron")
ElevatorNeutralOffset = _neutral_offset_for("elevator")
RudderNeutralOffset = _neutral_offset_for("rudder")


class _Scale(EffectParams):
    axis: Axis
    value: float = Field(gt=0.0)


@register_effect
class EffectivenessScale(EffectTerm):
    name = "effectiveness_scale"
    description = "multiplies one surface's aerodynamic effectiveness by `value`"
    Params = _Scale

    def adjust_actuator(self, p: _Scale, settings: ActuatorSettings) -> None:
        settings.effectiveness_scale[_axis_index(p.axis)] *= p.value


class _Delay(EffectParams):
    value: float = Field(ge=0.0, le=1.0, description="seconds")


@register_effect
class ExtraCommandDelay(EffectTerm):
    name = "extra_command_delay"
    description = "adds `value` s to the command-to-surface delay"
    Params = _Delay

    def adjust_actuator(self, p: _Delay, settings: ActuatorSettings) -> None:
        settings.command_delay_s += p.value


@register_effect
class ExtraStateDelay(EffectTerm):
    name = "extra_state_delay"
    description = "adds `value` s to the state-feedback delay"
    Params = _Delay

    def adjust_actuator(self, p: _Delay, settings: ActuatorSettings) -> None:
        settings.state_delay_s += p.value


class _LagScale(EffectParams):
    value: float = Field(gt=0.0)
    axis: Axis | None = None


@register_effect
class ActuatorLagScale(EffectTerm):
    name = "actuator_lag_scale"
    description = "multiplies the surface time constant (one axis, or all when axis is omitted)"
    Params = _LagScale

    def adjust_actuator(self, p: _LagScale, settings: ActuatorSettings) -> None:
        if p.axis is None:
            settings.tau_s *= p.value
        else:
            settings.tau_s[_axis_index(p.axis)] *= p.value


# -- free-form loads (evaluated in numpy at every RK4 stage) ---------------------------------


@register_effect
class SpanGradientRoll(EffectTerm):
    name = "span_gradient_roll"
    description = "Cl += value * (Wz starboard - Wz port) / V over the horizontal surfaces (area-weighted)"
    Params = _Value

    def loads(self, p: _Value, air: AirData) -> np.ndarray:
        up = air.wind[:, :-1, 2]
        horizontal = np.abs(air.strip_normal[..., 2]) > 0.5
        weight = air.strip_area * horizontal
        starboard = weight * (air.strip_position[..., 1] > 0)
        port = weight * (air.strip_position[..., 1] < 0)
        difference = _weighted_mean(up, starboard) - _weighted_mean(up, port)
        out = np.zeros((air.t.shape[0], 6))
        out[:, 3] = air.qbar * air.s_ref * air.b_ref * p.value * difference / air.airspeed
        return out


def _weighted_mean(values: np.ndarray, weights: np.ndarray) -> np.ndarray:
    total = weights.sum(axis=-1)
    return np.where(total > 0, (values * weights).sum(axis=-1) / np.where(total > 0, total, 1.0), 0.0)


# -- terms added for discovery (nausicaa.discovery names them as candidate effects) -----------------


@register_effect
class GroundEffect(EffectTerm):
    name = "ground_effect"
    description = ("Delta C_L = value * a * alpha * exp(-h / (b/2)) at the CG, h the CG height above the floor "
                   "and a = 2 pi AR / (AR + 2) with AR = b_ref / c_ref")
    Params = _Value

    def loads(self, p: _Value, air: AirData) -> np.ndarray:
        # Near the floor the wing's downwash is blocked and it lifts more: the same form as the
        # virtual arena's truth term, with the lift slope of the plant's own reference wing.
        aspect_ratio = air.b_ref / air.c_ref
        slope = 2.0 * np.pi * aspect_ratio / (aspect_ratio + 2.0)
        height = np.maximum(air.state[:, 2], 0.0)
        lift = air.qbar * air.s_ref * p.value * slope * air.alpha * np.exp(-height / (0.5 * air.b_ref))
        out = np.zeros((air.t.shape[0], 6))
        out[:, 0] = lift * np.sin(air.alpha)  # normal to the CG airflow in the body x-z plane, upward (-z)
        out[:, 2] = -lift * np.cos(air.alpha)
        return out
