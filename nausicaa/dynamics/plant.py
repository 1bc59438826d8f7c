"""Plant parameters: everything that makes one simulated glider, as data.

``PlantParams`` is the single description of a glider the simulator flies: mass and
inertia, the aerodynamic strip table, the residual coefficients, the actuator and
latency model, how the wind is sampled, and a list of named additive effects. Plant
variants (a calibrated plant, a randomised one, the virtual arena's "truth") are
different values of this model, never different code paths.

Where the numbers come from:

- mass, inertia and strips: the ``airframe`` artefact (``mass_properties.json``,
  ``strips.json``) via :meth:`PlantParams.from_airframe`;
- residual coefficients, effectiveness schedule, reference geometry, fuselage drag:
  Tables F.1 and F.9–F.12 as defaults, overridden by system identification
  (:meth:`PlantParams.with_updates` takes its nested partial mapping);
- surface limits and command lattice: eqs. B.16 and B.25;
- timing: eq. 3.3–3.5 (median case by default, :meth:`TimingParams.conservative`).

Conventions: body axes FRD at the CG; ``Inertia.Ixz`` is the tensor element as the
thesis uses it (eqs. F.4–F.5: I_b = [[Ixx, 0, Ixz], [0, Iyy, 0], [Ixz, 0, Izz]],
i.e. Ixz = -sum(m x z)). SI units and radians, degrees only in ``*_deg`` fields.

Interpretations we made where the thesis is silent (each is a field, so a later
calibration can change it): air density 1.225 kg/m³ and g = 9.81 m/s²; the strip
stall blend uses the same 14°–18° window as the residual blend; the flat-plate
post-stall drag gain k_D = 2 (so C_L and C_D post-stall are those of a normal-force
coefficient 2 sin α); the strip C_D0 and e in the airframe params and the fuselage
drag area of Table F.1 already include the Table F.9 scales (3.0, 0.31, 5.0), as the
listed strip values (C_D0 = 0.054 = 3 × 0.018) show.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from nausicaa.core.errors import InputError, ParamsError
from nausicaa.core.params import describe_validation_error, merge
from nausicaa.dynamics.effects import BoundEffect, EffectSpec, bind_effect
from nausicaa.dynamics.residuals import ResidualParams, ResidualTerm

_FROZEN = ConfigDict(extra="forbid", frozen=True)
Vec3 = tuple[float, float, float]


def _unit(value: Vec3, field: str) -> Vec3:
    norm = math.sqrt(sum(c * c for c in value))
    if abs(norm - 1.0) > 1e-3:
        raise ValueError(f"{field} must be a unit vector (norm 1 within 1e-3); found norm {norm:.6g}")
    return tuple(c / norm for c in value)  # type: ignore[return-value]


class Strip(BaseModel):
    """One aerodynamic strip (a local 2-D flat-plate section), body axes from the CG (Tables F.5–F.6)."""

    model_config = _FROZEN

    surface: str
    position_m: Vec3 = Field(description="strip centre (quarter chord), body axes from the CG")
    area_m2: float = Field(ge=0.0)
    chord_m: float = Field(gt=0.0)
    span_direction: Vec3 = Field(description="unit, pointing outboard")
    normal: Vec3 = Field(description="unit, out of the lifting side; positive alpha is flow from that side")
    aspect_ratio: float = Field(gt=0.0, description="of the strip's surface, sets a_i = 2 pi AR / (AR + 2)")
    alpha0_rad: float = Field(description="zero-lift offset of eq. F.11: alpha_eff = alpha - alpha0 + incidence")
    cd0: float = Field(ge=0.0)
    oswald_e: float = Field(gt=0.0)
    control: Vec3 = Field((0.0, 0.0, 0.0), description="effectiveness vector m_i: aileron, elevator, rudder")
    flap_scale: float = Field(0.0, ge=0.0, le=1.0, description="lambda_i, local incidence per rad of surface")

    @field_validator("span_direction", "normal")
    @classmethod
    def _is_unit(cls, value: Vec3, info) -> Vec3:
        return _unit(value, info.field_name)

    @model_validator(mode="after")
    def _normal_is_perpendicular_to_span(self) -> "Strip":
        dot = float(np.dot(self.span_direction, self.normal))
        if abs(dot) > 1e-3:
            raise ValueError(f"strip on {self.surface}: normal must be perpendicular to span_direction (dot {dot:.3g})")
        return self

    @property
    def chord_direction(self) -> np.ndarray:
        """Unit chord direction, pointing forward (body +x side)."""
        t = np.cross(self.normal, self.span_direction)
        return t if t[0] >= 0 else -t


class StripTable(BaseModel):
    """The strip table artefact (``strips.json``)."""

    model_config = _FROZEN

    strips: tuple[Strip, ...] = Field(min_length=1)

    def surfaces(self) -> dict[str, int]:
        counts: dict[str, int] = {}
        for strip in self.strips:
            counts[strip.surface] = counts.get(strip.surface, 0) + 1
        return counts


class Inertia(BaseModel):
    """Body-axis inertia about the CG, kg m² (Table F.2). Ixz is the tensor element (thesis sign)."""

    model_config = _FROZEN

    Ixx: float = Field(gt=0.0)
    Iyy: float = Field(gt=0.0)
    Izz: float = Field(gt=0.0)
    Ixz: float = 0.0

    @model_validator(mode="after")
    def _positive_definite(self) -> "Inertia":
        if self.Ixx * self.Izz - self.Ixz**2 <= 0.0:
            raise ValueError(f"inertia is not positive definite: Ixx Izz - Ixz² = {self.Ixx * self.Izz - self.Ixz**2:.3g}")
        return self

    def matrix(self) -> np.ndarray:
        return np.array([[self.Ixx, 0.0, self.Ixz], [0.0, self.Iyy, 0.0], [self.Ixz, 0.0, self.Izz]])


class ReferenceGeometry(BaseModel):
    """Reference area, span and chord that make the residual coefficients dimensional (Table F.1)."""

    model_config = _FROZEN

    s_ref_m2: float = Field(0.12606, gt=0.0)
    b_ref_m: float = Field(0.764, gt=0.0)
    c_ref_m: float = Field(0.165, gt=0.0)


class AeroParams(BaseModel):
    """Air and strip-model constants."""

    model_config = _FROZEN

    rho_kgpm3: float = Field(1.225, ge=0.0, description="air density; 0 turns every aerodynamic load off")
    fuselage_drag_area_m2: float = Field(2.4488e-4, ge=0.0, description="Table F.1, drag along the CG airflow")
    post_stall_drag_gain: float = Field(2.0, ge=0.0, description="k_D of eq. 6.14")
    stall_start_deg: float = Field(14.0, gt=0.0, le=90.0, description="strip stall blend start, |alpha_eff|")
    stall_full_deg: float = Field(18.0, gt=0.0, le=90.0, description="strip stall blend full")
    coefficient_scale: float = Field(1.0, ge=0.0, description="scales every strip C_L and C_D (Table F.16)")

    @model_validator(mode="after")
    def _stall_is_ordered(self) -> "AeroParams":
        if self.stall_full_deg <= self.stall_start_deg:
            raise ValueError(f"stall_full_deg ({self.stall_full_deg}) must exceed stall_start_deg ({self.stall_start_deg})")
        return self


class ControlParams(BaseModel):
    """Surface effectiveness schedule (Table F.10), limits (eq. B.25) and the command lattice (eq. B.16)."""

    model_config = _FROZEN

    effectiveness_attached: Vec3 = (0.85, 0.75, 0.85)
    effectiveness_transition: Vec3 = (0.55, 0.55, 0.55)
    effectiveness_post_stall: Vec3 = (0.45, 0.45, 0.40)
    effectiveness_multiplier: Vec3 = (1.0, 1.0, 1.0)  # Table F.16 multipliers (global x per axis)
    neutral_trim_rad: Vec3 = (0.0, 0.0, 0.0)
    aileron_asymmetry: float = Field(1.0, gt=0.0, description="scales the starboard aileron strips only")
    aileron_limits_deg: tuple[float, float] = (19.3, -21.5)  # deflection at command +1, -1
    elevator_limits_deg: tuple[float, float] = (23.7, -32.0)
    rudder_limits_deg: tuple[float, float] = (33.0, -33.0)
    limit_scale: float = Field(1.0, gt=0.0, le=1.5)
    lattice_step: float | None = Field(0.2, gt=0.0, le=1.0, description="command lattice; None executes raw commands")

    @field_validator("aileron_limits_deg", "elevator_limits_deg", "rudder_limits_deg")
    @classmethod
    def _limits_straddle_zero(cls, value: tuple[float, float], info) -> tuple[float, float]:
        if not (value[0] > 0.0 > value[1]):
            raise ValueError(f"{info.field_name}: expected (deflection at +1 > 0, deflection at -1 < 0); found {value}")
        return value

    def limits_rad(self) -> np.ndarray:
        """(3, 2): deflection at command +1 and at -1, radians, with the limit scale applied."""
        limits = [self.aileron_limits_deg, self.elevator_limits_deg, self.rudder_limits_deg]
        return np.radians(np.array(limits)) * self.limit_scale


class TimingParams(BaseModel):
    """Latency model (eqs. 3.3–3.5): state-feedback delay, command-to-surface delay, first-order lag."""

    model_config = _FROZEN

    state_delay_s: float = Field(0.0349, ge=0.0, le=1.0)
    command_delay_s: float = Field(0.0728, ge=0.0, le=1.0, description="median t10 onset delay")
    actuator_tau_s: Vec3 = (0.0505, 0.0505, 0.0505)
    jitter_s: float = Field(0.0, ge=0.0, le=0.2, description="each command's delay gets U(0, jitter) extra")

    @field_validator("actuator_tau_s", mode="before")
    @classmethod
    def _scalar_tau(cls, value: Any) -> Any:
        return (value, value, value) if isinstance(value, (int, float)) else value

    @field_validator("actuator_tau_s")
    @classmethod
    def _positive_tau(cls, value: Vec3) -> Vec3:
        if min(value) <= 0.0:
            raise ValueError(f"actuator_tau_s must be positive; found {value}")
        return value

    @classmethod
    def median(cls) -> "TimingParams":
        return cls()

    @classmethod
    def conservative(cls) -> "TimingParams":
        return cls(state_delay_s=0.0369, actuator_tau_s=0.1125)


class PlantParams(BaseModel):
    """One simulated glider; see the module docstring."""

    model_config = _FROZEN

    mass_kg: float = Field(gt=0.0)
    inertia: Inertia
    strips: tuple[Strip, ...] = Field(min_length=1)
    reference: ReferenceGeometry = ReferenceGeometry()
    aero: AeroParams = AeroParams()
    residuals: ResidualParams = ResidualParams()
    control: ControlParams = ControlParams()
    timing: TimingParams = TimingParams()
    gravity_mps2: float = Field(9.81, ge=0.0)
    wind_sampling: Literal["strips", "cg"] = Field(
        "strips", description="evaluate the wind at every strip centre (eq. 6.10) or only at the CG"
    )
    effects: tuple[EffectSpec, ...] = ()

    @field_validator("effects")
    @classmethod
    def _effects_are_registered(cls, value: tuple[EffectSpec, ...]) -> tuple[EffectSpec, ...]:
        for index, spec in enumerate(value):
            try:
                bind_effect(spec)
            except ValueError as exc:
                raise ValueError(f"effects[{index}]: {exc}") from None
        return value

    # -- construction ------------------------------------------------------------------------

    @classmethod
    def from_airframe(cls, mass_properties: Any, strips: Any, **updates: Any) -> "PlantParams":
        """A plant from the airframe artefact's JSON (paths, dicts or models), plus nested updates."""
        mass = _as_mapping(mass_properties, "mass_properties")
        table = _as_mapping(strips, "strips")
        for key in ("mass_kg", "inertia"):
            if key not in mass:
                raise InputError(f"mass properties: missing field {key!r} (expected the airframe's mass_properties.json)")
        if "strips" not in table:
            raise InputError("strips: missing field 'strips' (expected the airframe's strips.json)")
        data = {"mass_kg": mass["mass_kg"], "inertia": mass["inertia"], "strips": table["strips"]}
        return cls._validated(merge(data, updates), "plant from airframe")

    def with_updates(self, updates: dict[str, Any], source: str = "plant updates") -> "PlantParams":
        """A copy with a nested partial mapping merged in (mappings merge, lists replace)."""
        return self._validated(merge(self.model_dump(mode="json"), updates), source)

    @classmethod
    def _validated(cls, data: dict[str, Any], source: str) -> "PlantParams":
        from pydantic import ValidationError

        try:
            return cls.model_validate(data)
        except ValidationError as exc:
            raise ParamsError(describe_validation_error(exc, source)) from None

    def with_effects(self, *effects: dict[str, Any]) -> "PlantParams":
        """A copy with more named effects appended, e.g. ``plant.with_effects({"name": ..., "value": ...})``."""
        specs = [*(e.model_dump() for e in self.effects), *effects]
        return self.with_updates({"effects": specs}, "with_effects")

    def scaled(
        self,
        mass_scale: float = 1.0,
        inertia_scale: float | Vec3 = 1.0,
        cg_offset_m: Vec3 = (0.0, 0.0, 0.0),
        aero_scale: float = 1.0,
    ) -> "PlantParams":
        """A randomised variant in the sense of Table F.16.

        The CG offset (body axes) moves every strip by -offset; the inertia is
        scaled on its principal terms only (the thesis applies no cross-inertia
        perturbation) and is not re-referred to the moved CG.
        """
        scale = np.broadcast_to(np.asarray(inertia_scale, dtype=float), (3,))
        inertia = self.inertia.model_copy(
            update={"Ixx": self.inertia.Ixx * scale[0], "Iyy": self.inertia.Iyy * scale[1], "Izz": self.inertia.Izz * scale[2]}
        )
        offset = np.asarray(cg_offset_m, dtype=float)
        strips = tuple(s.model_copy(update={"position_m": tuple(np.asarray(s.position_m) - offset)}) for s in self.strips)
        aero = self.aero.model_copy(update={"coefficient_scale": self.aero.coefficient_scale * aero_scale})
        return self.model_copy(update={"mass_kg": self.mass_kg * mass_scale, "inertia": inertia, "strips": strips, "aero": aero})

    def in_vacuum(self) -> "PlantParams":
        """The same rigid body and actuators with no air: every aerodynamic load is zero (rho = 0)."""
        return self.model_copy(update={"aero": self.aero.model_copy(update={"rho_kgpm3": 0.0}), "effects": ()})

    # -- derived -------------------------------------------------------------------------------

    def bound_effects(self) -> list[BoundEffect]:
        return [bind_effect(spec) for spec in self.effects]

    def residual_terms(self) -> list[ResidualTerm]:
        """The thesis residuals plus every effect's residual terms, in order."""
        terms = list(self.residuals.terms())
        for effect in self.bound_effects():
            terms += effect.term.residual_terms(effect.params)
        return terms


def _as_mapping(value: Any, what: str) -> dict[str, Any]:
    if isinstance(value, BaseModel):
        return value.model_dump(mode="json")
    if isinstance(value, dict):
        return value
    path = Path(value)
    try:
        data = json.loads(path.read_text())
    except OSError as exc:
        raise InputError(f"{path}: cannot read {what} ({exc.strerror})") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"{path}: {what} is not valid JSON ({exc})") from None
    if not isinstance(data, dict):
        raise InputError(f"{path}: {what} must be a JSON object; found {type(data).__name__}")
    return data
