"""PlantParams -> the flat numeric arrays the kernel reads, for a batch of rollouts.

Plants may differ in every field; they need not have the same number of strips or
residual terms (shorter tables are padded with zero-area strips and zero terms).
Identical plant objects in a batch are packed once and shared by index.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from nausicaa.dynamics import kernel as K
from nausicaa.dynamics.effects import ActuatorSettings, BoundEffect
from nausicaa.dynamics.plant import PlantParams, TimingParams


@dataclass
class PackedPlant:
    """One plant as kernel arrays, plus what the rollout needs around the kernel."""

    scalars: np.ndarray  # (N_SCALARS,)
    strips: np.ndarray  # (S, N_STRIP_COLUMNS)
    terms: np.ndarray  # (K, 4)
    actuator: ActuatorSettings
    surface_limits: np.ndarray  # (3, 2) rad at command +1 / -1
    lattice_step: float  # 0 when commands execute unquantised
    wind_at_cg: bool
    load_effects: list[BoundEffect]


@dataclass
class PackedBatch:
    """N rollouts flying P distinct plants: plant arrays once per plant, the rest once per rollout."""

    scalars: np.ndarray  # (P, N_SCALARS)
    strips: np.ndarray  # (P, S, N_STRIP_COLUMNS)
    terms: np.ndarray  # (P, K, 4)
    plant_of: np.ndarray  # (N,) which plant each rollout flies
    neutral_offset: np.ndarray  # (N, 3)
    surface_limits: np.ndarray  # (N, 3, 2)
    lattice_step: np.ndarray  # (N,)
    state_delay: np.ndarray  # (N,)
    command_delay: np.ndarray  # (N,)
    jitter: np.ndarray  # (N,)
    wind_at_cg: np.ndarray  # (N,) bool
    gravity: np.ndarray  # (N,)
    load_effects: list[list[BoundEffect]]  # per rollout

    @property
    def size(self) -> int:
        return self.plant_of.shape[0]


def pack_plant(plant: PlantParams, timing: TimingParams | None = None) -> PackedPlant:
    timing = timing or plant.timing
    effects = plant.bound_effects()
    actuator = ActuatorSettings(
        neutral_offset_rad=np.array(plant.control.neutral_trim_rad, dtype=float),
        effectiveness_scale=np.array(plant.control.effectiveness_multiplier, dtype=float),
        tau_s=np.array(timing.actuator_tau_s, dtype=float),
        state_delay_s=timing.state_delay_s,
        command_delay_s=timing.command_delay_s,
        jitter_s=timing.jitter_s,
    )
    for effect in effects:
        effect.term.adjust_actuator(effect.params, actuator)
    return PackedPlant(
        scalars=_scalars(plant, actuator),
        strips=_strip_rows(plant),
        terms=np.array([t.codes() for t in plant.residual_terms()], dtype=float).reshape(-1, 4),
        actuator=actuator,
        surface_limits=plant.control.limits_rad(),
        lattice_step=plant.control.lattice_step or 0.0,
        wind_at_cg=plant.wind_sampling == "cg",
        load_effects=[e for e in effects if e.term.has_loads()],
    )


def _scalars(plant: PlantParams, actuator: ActuatorSettings) -> np.ndarray:
    s = np.zeros(K.N_SCALARS)
    s[K.P_MASS] = plant.mass_kg
    s[K.P_IXX], s[K.P_IYY], s[K.P_IZZ], s[K.P_IXZ] = (plant.inertia.Ixx, plant.inertia.Iyy, plant.inertia.Izz,
                                                      plant.inertia.Ixz)
    s[K.P_G] = plant.gravity_mps2
    s[K.P_RHO] = plant.aero.rho_kgpm3
    s[K.P_SREF], s[K.P_BREF], s[K.P_CREF] = plant.reference.s_ref_m2, plant.reference.b_ref_m, plant.reference.c_ref_m
    s[K.P_FUSE_CDA] = plant.aero.fuselage_drag_area_m2
    s[K.P_KD] = plant.aero.post_stall_drag_gain
    s[K.P_STALL_LO], s[K.P_STALL_HI] = math.radians(plant.aero.stall_start_deg), math.radians(plant.aero.stall_full_deg)
    r = plant.residuals
    s[K.P_BLEND_LO], s[K.P_BLEND_HI] = math.radians(r.blend_start_deg), math.radians(r.blend_full_deg)
    s[K.P_RBF0], s[K.P_RBF1], s[K.P_RBF2] = np.radians(r.rbf_centres_deg)
    s[K.P_RBF_WIDTH] = math.radians(r.rbf_width_deg)
    scale = actuator.effectiveness_scale
    s[K.P_GAMMA_ATT:K.P_GAMMA_ATT + 3] = np.array(plant.control.effectiveness_attached) * scale
    s[K.P_GAMMA_TR:K.P_GAMMA_TR + 3] = np.array(plant.control.effectiveness_transition) * scale
    s[K.P_GAMMA_POST:K.P_GAMMA_POST + 3] = np.array(plant.control.effectiveness_post_stall) * scale
    s[K.P_AERO_SCALE] = plant.aero.coefficient_scale
    s[K.P_TAU:K.P_TAU + 3] = actuator.tau_s
    return s


def _strip_rows(plant: PlantParams) -> np.ndarray:
    rows = np.zeros((len(plant.strips), K.N_STRIP_COLUMNS))
    for i, strip in enumerate(plant.strips):
        span = np.asarray(strip.span_direction)
        normal = np.asarray(strip.normal)
        chord = strip.chord_direction
        rows[i, K.S_RX:K.S_RZ + 1] = strip.position_m
        rows[i, K.S_AREA] = strip.area_m2
        rows[i, K.S_SX:K.S_SZ + 1] = span
        rows[i, K.S_NX:K.S_NZ + 1] = normal
        rows[i, K.S_TX:K.S_TZ + 1] = chord
        rows[i, K.S_EX:K.S_EZ + 1] = np.cross(chord, normal)
        ar = strip.aspect_ratio
        rows[i, K.S_SLOPE] = 2.0 * math.pi * ar / (ar + 2.0)
        rows[i, K.S_KIND] = 1.0 / (math.pi * strip.oswald_e * ar)
        rows[i, K.S_ALPHA0] = strip.alpha0_rad
        rows[i, K.S_CD0] = strip.cd0
        control = np.asarray(strip.control) * strip.flap_scale
        # Left-right aileron asymmetry scales the starboard aileron strips only.
        if strip.position_m[1] > 0.0:
            control[0] *= plant.control.aileron_asymmetry
        rows[i, K.S_MA:K.S_MR + 1] = control
    return rows


def pack_batch(plants: Sequence[PlantParams], timings: Sequence[TimingParams | None]) -> PackedBatch:
    """One packed plant per distinct (plant, timing) pair, and per-rollout indices into them."""
    index: dict[tuple[int, int], int] = {}
    unique: list[PackedPlant] = []
    plant_of = np.zeros(len(plants), dtype=np.int64)
    for n, (plant, timing) in enumerate(zip(plants, timings)):
        key = (id(plant), id(timing))
        if key not in index:
            index[key] = len(unique)
            unique.append(pack_plant(plant, timing))
        plant_of[n] = index[key]
    n_strips = max(p.strips.shape[0] for p in unique)
    n_terms = max(max(p.terms.shape[0] for p in unique), 1)
    strips = np.zeros((len(unique), n_strips, K.N_STRIP_COLUMNS))
    terms = np.zeros((len(unique), n_terms, 4))
    for i, p in enumerate(unique):
        strips[i, : p.strips.shape[0]] = p.strips
        terms[i, : p.terms.shape[0]] = p.terms
    rows = [unique[i] for i in plant_of]
    return PackedBatch(
        scalars=np.stack([p.scalars for p in unique]),
        strips=strips,
        terms=terms,
        plant_of=plant_of,
        neutral_offset=np.stack([p.actuator.neutral_offset_rad for p in rows]),
        surface_limits=np.stack([p.surface_limits for p in rows]),
        lattice_step=np.array([p.lattice_step for p in rows]),
        state_delay=np.array([p.actuator.state_delay_s for p in rows]),
        command_delay=np.array([p.actuator.command_delay_s for p in rows]),
        jitter=np.array([p.actuator.jitter_s for p in rows]),
        wind_at_cg=np.array([p.wind_at_cg for p in rows]),
        gravity=np.array([p.scalars[K.P_G] for p in rows]),
        load_effects=[p.load_effects for p in rows],
    )
