"""The simulation core: the 15-state glider model and the one batched simulator every stage uses.

Model (thesis 6.2, App. F.1): rigid body with I_xz (eqs. F.1–F.5), 24 flat-plate strips with the
wind sampled at each strip (eq. 6.10), finite-aspect-ratio lift slope and a smooth stall blend
(eqs. 6.11–6.14), the calibrated residuals (eqs. F.17–F.22), fuselage drag, and first-order
actuators behind a command delay (eqs. 3.4–3.5, 6.7), fed through the 0.2 command lattice and the
measured surface limits (eqs. B.16, B.25).

The contract later stages build on:

``PlantParams`` (:mod:`~nausicaa.dynamics.plant`)
    One glider as data: mass, inertia, strips, residual coefficients, effectiveness schedule,
    surface limits, lattice, timing, ``wind_sampling`` ("strips" or "cg") and ``effects``.
    ``PlantParams.from_airframe(mass_properties, strips, **updates)``, ``.with_updates(dict)``,
    ``.with_effects(...)``, ``.scaled(...)`` (Table F.16 randomisation), ``.in_vacuum()``.
Effects (:mod:`~nausicaa.dynamics.effects`)
    Named additive terms ``{name: ..., <fields>}`` from a registry; an effect contributes residual
    coefficients (compiled into the hot loop), adjusts the actuator/latency settings, or adds a
    numpy ``loads`` hook. ``register_effect`` adds new types; ``registered_effects()`` lists them.
Wind fields (:mod:`~nausicaa.dynamics.wind`)
    ``velocity(points (N, S, 3), t (N,)) -> (N, S, 3)`` in the arena frame; ``StillAir``,
    ``UniformWind``, ``GaussianUpdraft``.
Controllers (:mod:`~nausicaa.dynamics.controllers`)
    ``command(t (M,), x_hat (M, 15)) -> (M, 3)`` raw normalised commands, called at 50 Hz on the
    delayed state; ``CommandSchedule`` (replay), ``AffineFeedback`` (ν = ν_ref − K (x̂ − x_ref)),
    ``NeutralCommand``, ``ConstantCommand``. Saturation and the lattice are applied by the simulator.
``rollout(plants, x0, controller, wind, ...)`` (:mod:`~nausicaa.dynamics.rollout`)
    N rollouts, fixed-step RK4 at 200 Hz, events at the faces of X_safe (``Faces``) and on numerical
    failure, per-rollout termination; summaries always, trajectories with ``record_every``.
``linearise(plant, x_ref, nu_ref)`` and ``trim_glide(plant, nu)`` (:mod:`~nausicaa.dynamics.linearise`)
    Exact (CasADi) continuous and ZOH-discrete (A, B) for LQR design; steady wings-level glides.

The equations live once, in :mod:`~nausicaa.dynamics.kernel` (scalar code compiled by numba in
:mod:`~nausicaa.dynamics.batch` and traced by CasADi for the Jacobians).
"""

from nausicaa.dynamics.commands import (
    decode_packet_codes,
    packet_codes,
    quantise,
    servo_commands,
    surface_targets,
)
from nausicaa.dynamics.controllers import (
    AffineFeedback,
    CommandSchedule,
    ConstantCommand,
    Controller,
    NeutralCommand,
)
from nausicaa.dynamics.effects import (
    ActuatorSettings,
    AirData,
    EffectParams,
    EffectTerm,
    register_effect,
    registered_effects,
)
from nausicaa.dynamics.linearise import Glide, Linearisation, linearise, trim_glide
from nausicaa.dynamics.plant import (
    AeroParams,
    ControlParams,
    Inertia,
    PlantParams,
    ReferenceGeometry,
    Strip,
    StripTable,
    TimingParams,
)
from nausicaa.dynamics.residuals import ResidualParams, ResidualTerm
from nausicaa.dynamics.rollout import Faces, RolloutResult, rollout
from nausicaa.dynamics.state import STATE_NAMES, specific_energy, state_vector
from nausicaa.dynamics.wind import GaussianUpdraft, StillAir, UniformWind, WindField

__all__ = [
    "ActuatorSettings",
    "AeroParams",
    "AffineFeedback",
    "AirData",
    "CommandSchedule",
    "ConstantCommand",
    "ControlParams",
    "Controller",
    "EffectParams",
    "EffectTerm",
    "Faces",
    "GaussianUpdraft",
    "Glide",
    "Inertia",
    "Linearisation",
    "NeutralCommand",
    "PlantParams",
    "ReferenceGeometry",
    "ResidualParams",
    "ResidualTerm",
    "RolloutResult",
    "STATE_NAMES",
    "StillAir",
    "Strip",
    "StripTable",
    "TimingParams",
    "UniformWind",
    "WindField",
    "decode_packet_codes",
    "linearise",
    "packet_codes",
    "quantise",
    "registered_effects",
    "register_effect",
    "rollout",
    "servo_commands",
    "specific_energy",
    "state_vector",
    "surface_targets",
    "trim_glide",
]
