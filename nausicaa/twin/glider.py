"""The truth glider: the Appendix F plant plus named truth effects the pipeline's models do not declare.

Truth effects are declared by name with a coefficient, e.g.::

    effects: {elevator_neutral_offset: -0.012, cl_beta_error: -0.03, ground_effect: 0.5}

and applied to a copy of the plant through the dynamics package's own effect
vocabulary (so the one simulation loop flies the truth too), through a plant
transformation (CG offset), or through the air the glider flies in (lateral
gusts). ``effects: {}`` turns every one of them off: the twin's glider is then
exactly the plant.
"""

from __future__ import annotations

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from nausicaa.dynamics.effects import AirData, EffectParams, EffectTerm, register_effect
from nausicaa.dynamics.plant import PlantParams
from nausicaa.twin.turbulence import ModeSpectrum, RandomModes

AXES = ("aileron", "elevator", "rudder")
# Residual-derivative errors: name -> (coefficient, feature) of nausicaa.dynamics.residuals.
DERIVATIVE_ERRORS = {
    "cy_beta_error": ("CY", "beta"),
    "cl_beta_error": ("Cl", "beta"),
    "cn_beta_error": ("Cn", "beta"),
    "cl_p_error": ("Cl", "p_hat"),
    "cn_p_error": ("Cn", "p_hat"),
    "cl_r_error": ("Cl", "r_hat"),
    "cn_r_error": ("Cn", "r_hat"),
    "cm_q_error": ("Cm", "q_hat"),
}
VOCABULARY = {
    **{f"{axis}_neutral_offset": f"the {axis} sits this many rad from where it is commanded" for axis in AXES},
    **{f"{axis}_effectiveness_scale": f"multiplies the {axis}'s aerodynamic effectiveness" for axis in AXES},
    "extra_command_delay": "seconds added to the command-to-surface delay",
    "extra_drag": "Delta C_D added at the CG (bias)",
    "pitch_moment_bias": "Delta C_m added at the CG (bias)",
    **{name: f"Delta {c}_{f} (per rad or per normalised rate)" for name, (c, f) in DERIVATIVE_ERRORS.items()},
    "cg_offset_x": "m the true CG lies forward of the modelled one (body x)",
    "cg_offset_y": "m to starboard (body y)",
    "cg_offset_z": "m downward (body z)",
    "ground_effect": "gain of the extra lift near the floor: Delta C_L = gain a alpha exp(-h / (b/2))",
    "span_gradient_roll": "Cl per unit (Wz starboard - Wz port) / V: roll from updraft gradients across the span",
    "lateral_gusts": "standard deviation (m/s) of horizontal room draughts the glider flies through",
}

# On by default, so the twin is not the plant: small, plausible build and model errors.
DEFAULT_EFFECTS = {
    "elevator_neutral_offset": -0.012,
    "aileron_neutral_offset": 0.006,
    "rudder_effectiveness_scale": 0.85,
    "extra_command_delay": 0.010,
    "extra_drag": 0.006,
    "cl_beta_error": -0.03,
    "cn_r_error": -0.012,
    "ground_effect": 0.5,
    "lateral_gusts": 0.08,
}


class TruthGlider(BaseModel):
    """The twin's glider: which truth effects are on, and how strong."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    effects: dict[str, float] = Field(default_factory=lambda: dict(DEFAULT_EFFECTS))
    gust_spectrum: ModeSpectrum = ModeSpectrum(length_scale_m=2.0, correlation_time_s=1.5, n_modes=16)

    def model_post_init(self, _context) -> None:
        unknown = sorted(set(self.effects) - set(VOCABULARY))
        if unknown:
            raise ValueError(f"unknown truth effect {unknown[0]!r}; the vocabulary is: {', '.join(VOCABULARY)}")
        for axis in AXES:
            scale = self.effects.get(f"{axis}_effectiveness_scale", 1.0)
            if scale <= 0.0:
                raise ValueError(f"{axis}_effectiveness_scale must be positive; found {scale}")
        if self.effects.get("lateral_gusts", 0.0) < 0.0 or self.effects.get("extra_command_delay", 0.0) < 0.0:
            raise ValueError("lateral_gusts and extra_command_delay cannot be negative")

    @classmethod
    def exact(cls) -> "TruthGlider":
        """Every truth effect off: the plant itself."""
        return cls(effects={})

    def plant(self, base: PlantParams) -> PlantParams:
        """The base plant with the truth effects applied."""
        specs = [spec for name, value in self.effects.items() for spec in _effect_specs(name, value)]
        plant = base.with_effects(*specs) if specs else base
        offset = tuple(self.effects.get(f"cg_offset_{axis}", 0.0) for axis in "xyz")
        if any(offset):
            plant = plant.scaled(cg_offset_m=offset)
        return plant

    def gusts(self, seed: int) -> "LateralGusts | None":
        sigma = self.effects.get("lateral_gusts", 0.0)
        return LateralGusts(sigma, self.gust_spectrum, seed) if sigma > 0.0 else None


def _effect_specs(name: str, value: float) -> list[dict]:
    """The dynamics-package effect entries for one truth effect (none for those applied elsewhere)."""
    if name.endswith("_neutral_offset"):
        return [{"name": name, "value": value}] if value else []
    if name.endswith("_effectiveness_scale"):
        return [{"name": "effectiveness_scale", "axis": name.split("_")[0], "value": value}] if value != 1.0 else []
    if name == "extra_command_delay":
        return [{"name": "extra_command_delay", "value": value}] if value else []
    residuals = {"extra_drag": ("CD", "bias"), "pitch_moment_bias": ("Cm", "bias"), **DERIVATIVE_ERRORS}
    if name in residuals:
        target, feature = residuals[name]
        return [{"name": "residual_coefficient", "target": target, "feature": feature, "value": value}] if value else []
    if name == "ground_effect":
        return [{"name": GroundEffect.name, "value": value}] if value else []
    if name == "span_gradient_roll":
        return [{"name": name, "value": value}] if value else []
    return []  # cg_offset_* and lateral_gusts act on the plant geometry and on the air


class _Gain(EffectParams):
    value: float = Field(ge=0.0)


@register_effect
class GroundEffect(EffectTerm):
    """Near the floor the wing's downwash is blocked and it lifts more (a truth effect of the virtual arena)."""

    # Prefixed so the dynamics package stays free to register a model "ground_effect" of its own.
    name = "truth_ground_effect"
    description = "Delta C_L = value * a * alpha * exp(-h / (b/2)) at the CG, h the CG height above the floor"
    Params = _Gain
    LIFT_SLOPE = 2.0 * np.pi * 4.63 / (4.63 + 2.0)  # eq. 6.12 with the wing's aspect ratio (Table F.3)

    def loads(self, p: _Gain, air: AirData) -> np.ndarray:
        height = np.maximum(air.state[:, 2], 0.0)
        delta_cl = p.value * self.LIFT_SLOPE * air.alpha * np.exp(-height / (0.5 * air.b_ref))
        lift = air.qbar * air.s_ref * delta_cl
        out = np.zeros((air.t.shape[0], 6))
        out[:, 0] = lift * np.sin(air.alpha)  # lift is normal to the airflow in the body x-z plane, upward (-z)
        out[:, 2] = -lift * np.cos(air.alpha)
        return out


class LateralGusts:
    """Horizontal room draughts: a smooth random field, sigma m/s in x and y, nothing vertical."""

    def __init__(self, sigma_mps: float, spectrum: ModeSpectrum, seed: int):
        self.sigma_mps = sigma_mps
        self._modes = RandomModes(spectrum, seed=seed, components=2)

    def velocity(self, points: np.ndarray, t: np.ndarray | float) -> np.ndarray:
        points = np.asarray(points, dtype=float)
        out = np.zeros(points.shape)
        out[..., :2] = self.sigma_mps * self._modes(points, t)
        return out


class SumOfFields:
    """Wind fields added together (e.g. the fans and the draughts)."""

    def __init__(self, *fields):
        self.fields = [f for f in fields if f is not None]

    def velocity(self, points: np.ndarray, t: np.ndarray | float) -> np.ndarray:
        total = np.zeros(np.shape(points))
        for field in self.fields:
            total += field.velocity(points, t)
        return total


class SessionClock:
    """A field seen by a batch of rollouts, row k at its own time in the session: t + start_s[k].

    The simulator's time restarts at 0 for every rollout; the air does not.
    """

    def __init__(self, field, start_s: np.ndarray):
        self.field = field
        self.start_s = np.asarray(start_s, dtype=float)

    def velocity(self, points: np.ndarray, t: np.ndarray) -> np.ndarray:
        """points (N, S, 3) with t (N,): the protocol of nausicaa.dynamics.wind, one row per rollout."""
        return self.field.velocity(points, np.asarray(t, dtype=float) + self.start_s)
