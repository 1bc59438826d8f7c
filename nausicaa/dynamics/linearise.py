"""Linearisation for LQR design, and wings-level trimmed glides.

:func:`linearise` returns the continuous Jacobians A = ∂f/∂x, B = ∂f/∂ν about any
(x_ref, ν_ref) and their zero-order-hold discretisation over the command period.
The Jacobians are exact: the scalar model of :mod:`nausicaa.dynamics.kernel` is
re-bound to CasADi's symbolic functions and differentiated by automatic
differentiation (the same source the hot loop compiles, so the two cannot drift).
Effects with a ``loads`` hook are numpy code and are differentiated by central
differences instead.

ν is the normalised aggregate command; B includes the slope of the surface map
R_δ (eq. B.25) at ν_ref (at exactly 0, the mean of the two one-sided slopes). The
command lattice, the command delay and the state-feedback delay are not part of
(A, B): they are the simulator's business and the LQR design accounts for them.

The wind is held at the values it has at the reference point (``wind``: a field
sampled once at x_ref, or an explicit (S+1, 3) array), so its spatial gradients do
not enter A.

:func:`trim_glide` solves for the steady wings-level glide at a given command:
body velocity (u, w) and pitch θ such that u̇ = ẇ = q̇ = 0 with the surfaces at their
targets; the result carries speed, sink rate, flight-path angle and L/D.
"""

from __future__ import annotations

import math
import types
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg
import scipy.optimize

from nausicaa.dynamics import batch
from nausicaa.dynamics import kernel as K
from nausicaa.dynamics.commands import surface_target_slopes, surface_targets
from nausicaa.dynamics.packing import PackedPlant, pack_plant
from nausicaa.dynamics.plant import PlantParams
from nausicaa.dynamics.rollout import air_data
from nausicaa.dynamics.state import N_STATES, state_vector
from nausicaa.dynamics.wind import StillAir, WindField


@dataclass(frozen=True)
class Linearisation:
    """ẋ ≈ f_ref + A (x - x_ref) + B (ν - ν_ref); x_{k+1} - x_ref ≈ Ad (x_k - x_ref) + Bd (ν_k - ν_ref) (+ drift)."""

    A: np.ndarray  # (15, 15)
    B: np.ndarray  # (15, 3)
    Ad: np.ndarray
    Bd: np.ndarray
    dt: float
    x_ref: np.ndarray
    nu_ref: np.ndarray
    f_ref: np.ndarray  # f(x_ref, nu_ref): zero at an equilibrium


@lru_cache(maxsize=1)
def casadi_kernel() -> types.SimpleNamespace:
    """The kernel's functions re-bound to CasADi (SX) arithmetic."""
    import casadi

    symbolic = dict(sin=casadi.sin, cos=casadi.cos, atan2=casadi.atan2, sqrt=casadi.sqrt,
                    exp=casadi.exp, fmin=casadi.fmin, fmax=casadi.fmax, needed=lambda condition: True)
    namespace = dict(vars(K))
    functions = {
        name: types.FunctionType(value.__code__, namespace, name, value.__defaults__, value.__closure__)
        for name, value in vars(K).items()
        if isinstance(value, types.FunctionType) and value.__module__ == K.__name__ and name not in symbolic
    }
    namespace.update(functions)
    namespace.update(symbolic)
    return types.SimpleNamespace(**functions)


def symbolic_dynamics(packed: PackedPlant, wind: np.ndarray):
    """A CasADi Function f(x (15), dcmd (3)) -> ẋ (15) for one packed plant and a frozen wind array."""
    import casadi

    x = casadi.SX.sym("x", N_STATES)
    dcmd = casadi.SX.sym("dcmd", 3)
    rates = casadi_kernel().derivative(x, dcmd, wind, packed.scalars, packed.strips, packed.terms, np.zeros(6))
    return casadi.Function("f", [x, dcmd], [casadi.vertcat(*rates)], ["x", "dcmd"], ["xdot"])


def linearise(
    plant: PlantParams,
    x_ref: np.ndarray,
    nu_ref: np.ndarray,
    dt: float = 0.02,
    wind: WindField | np.ndarray | None = None,
    t: float = 0.0,
) -> Linearisation:
    """Continuous and discrete (A, B) about (x_ref, ν_ref); see the module docstring."""
    packed = pack_plant(plant)
    x_ref = np.asarray(x_ref, dtype=float).reshape(N_STATES)
    nu_ref = np.asarray(nu_ref, dtype=float).reshape(3)
    wind_values = frozen_wind(packed, x_ref, wind, t)
    dcmd_ref = command_targets(packed, nu_ref)
    f = symbolic_dynamics(packed, wind_values)
    import casadi

    x_sym, d_sym = casadi.SX.sym("x", N_STATES), casadi.SX.sym("d", 3)
    out = f(x_sym, d_sym)
    jac = casadi.Function("jacobians", [x_sym, d_sym], [casadi.jacobian(out, x_sym), casadi.jacobian(out, d_sym)])
    a, b_delta = (np.array(m) for m in jac(x_ref, dcmd_ref))
    f_ref = np.array(f(x_ref, dcmd_ref)).ravel()
    if packed.load_effects:
        a_fd, b_fd, f_extra = _load_effect_jacobians(packed, x_ref, dcmd_ref, wind_values, t)
        a, b_delta, f_ref = a + a_fd, b_delta + b_fd, f_ref + f_extra
    b = b_delta * surface_target_slopes(nu_ref, packed.surface_limits)[None, :]
    ad, bd = discretise(a, b, dt)
    return Linearisation(A=a, B=b, Ad=ad, Bd=bd, dt=dt, x_ref=x_ref, nu_ref=nu_ref, f_ref=f_ref)


def discretise(a: np.ndarray, b: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Zero-order-hold discretisation via the matrix exponential of [[A, B], [0, 0]] dt."""
    n, m = b.shape
    block = np.zeros((n + m, n + m))
    block[:n, :n], block[:n, n:] = a, b
    e = scipy.linalg.expm(block * dt)
    return e[:n, :n], e[:n, n:]


def command_targets(packed: PackedPlant, nu: np.ndarray) -> np.ndarray:
    """Surface targets (rad) of an executed command, neutral offsets included."""
    return surface_targets(np.asarray(nu, dtype=float), packed.surface_limits) + packed.actuator.neutral_offset_rad


def frozen_wind(packed: PackedPlant, x: np.ndarray, wind: WindField | np.ndarray | None, t: float) -> np.ndarray:
    """(S+1, 3) wind at the strip centres and CG of state x."""
    s = packed.strips.shape[0]
    if wind is None or isinstance(wind, StillAir):
        return np.zeros((s + 1, 3))
    if isinstance(wind, np.ndarray):
        if wind.shape != (s + 1, 3):
            raise ValueError(f"wind: expected an ({s + 1}, 3) array (strips, then the CG); found {wind.shape}")
        return wind.astype(float)
    points = np.zeros((1, s + 1, 3))
    batch.strip_points(x[None, :], packed.strips[None], np.array([0]), np.array([packed.wind_at_cg]), np.array([0]),
                       points)
    return np.asarray(wind.velocity(points, np.array([t])), dtype=float)[0]


def derivative(plant: PlantParams | PackedPlant, x: np.ndarray, dcmd: np.ndarray, wind: np.ndarray | None = None,
               t: float = 0.0) -> np.ndarray:
    """ẋ of one state with the compiled kernel (effect loads included), for checks and trim."""
    packed = plant if isinstance(plant, PackedPlant) else pack_plant(plant)
    wind = np.zeros((packed.strips.shape[0] + 1, 3)) if wind is None else wind
    extra = _effect_loads(packed, x, wind, t)
    return batch.evaluate(x[None, :], np.asarray(dcmd, dtype=float)[None, :], wind[None], packed.scalars[None],
                          packed.strips[None], packed.terms[None], extra[None])[0]


def _effect_loads(packed: PackedPlant, x: np.ndarray, wind: np.ndarray, t: float) -> np.ndarray:
    total = np.zeros(6)
    if not packed.load_effects:
        return total
    view = _single_batch(packed)
    air = air_data(x[None, :], wind[None], t, view, np.array([0]))
    for effect in packed.load_effects:
        total += effect.term.loads(effect.params, air)[0]
    return total


def _single_batch(packed: PackedPlant):
    return types.SimpleNamespace(scalars=packed.scalars[None], strips=packed.strips[None], plant_of=np.array([0]))


def _load_effect_jacobians(packed: PackedPlant, x: np.ndarray, dcmd: np.ndarray, wind: np.ndarray, t: float,
                           h: float = 1e-6) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Central differences of the effect loads' share of ẋ: their part of A, of B and of f_ref."""

    def share(xx: np.ndarray, dd: np.ndarray) -> np.ndarray:
        bare = batch.evaluate(xx[None, :], dd[None, :], wind[None], packed.scalars[None], packed.strips[None],
                              packed.terms[None])[0]
        return derivative(packed, xx, dd, wind, t) - bare

    a = np.zeros((N_STATES, N_STATES))
    b = np.zeros((N_STATES, 3))
    for j in range(N_STATES):
        step = np.zeros(N_STATES)
        step[j] = h * max(1.0, abs(x[j]))
        a[:, j] = (share(x + step, dcmd) - share(x - step, dcmd)) / (2 * step[j])
    for j in range(3):
        step = np.zeros(3)
        step[j] = h
        b[:, j] = (share(x, dcmd + step) - share(x, dcmd - step)) / (2 * h)
    return a, b, share(x, dcmd)


@dataclass(frozen=True)
class Glide:
    """A steady wings-level glide."""

    state: np.ndarray  # (15,) at the origin with psi = 0
    nu: np.ndarray
    airspeed_mps: float
    sink_rate_mps: float
    flight_path_deg: float
    alpha_deg: float
    lift_to_drag: float
    residual: float  # max |u̇, ẇ, q̇| left by the solver


def trim_glide(plant: PlantParams, nu=(0.0, 0.0, 0.0), speed_guess_mps: float = 5.0,
               alpha_guess_deg: float = 5.0) -> Glide:
    """The steady glide at command ν in still air (least squares on u̇ = ẇ = q̇ = 0)."""
    packed = pack_plant(plant)
    nu = np.asarray(nu, dtype=float)
    delta = command_targets(packed, nu)

    def state(z: np.ndarray) -> np.ndarray:
        speed, alpha, theta = z
        return state_vector(u=speed * math.cos(alpha), w=speed * math.sin(alpha), theta=theta,
                            delta_a=delta[0], delta_e=delta[1], delta_r=delta[2])

    def residual(z: np.ndarray) -> np.ndarray:
        rates = derivative(packed, state(z), delta)
        return np.array([rates[6], rates[8], rates[10]])

    alpha0 = math.radians(alpha_guess_deg)
    solution = scipy.optimize.least_squares(residual, [speed_guess_mps, alpha0, alpha0 - 0.1],
                                            bounds=([0.5, -0.5, -1.4], [40.0, 1.4, 1.4]), xtol=1e-14, ftol=1e-14)
    x = state(solution.x)
    rates = derivative(packed, x, delta)
    horizontal, climb = rates[0], rates[2]
    speed = float(np.linalg.norm(x[6:9]))
    return Glide(
        state=x,
        nu=nu,
        airspeed_mps=speed,
        sink_rate_mps=float(-climb),
        flight_path_deg=math.degrees(math.atan2(climb, horizontal)),
        alpha_deg=math.degrees(solution.x[1]),
        lift_to_drag=float(horizontal / -climb) if climb < 0 else math.inf,
        residual=float(np.abs(residual(solution.x)).max()),
    )


def state_derivatives(plant: PlantParams | PackedPlant, states: np.ndarray, dcmd: np.ndarray,
                      wind: WindField | np.ndarray | None = None, t: float | np.ndarray = 0.0) -> np.ndarray:
    """ẋ of many states of one plant at once, (N, 15): the batched :func:`derivative`.

    ``dcmd`` is (3,) or (N, 3); ``wind`` is None (still air), a field sampled at each state's
    strip centres at time ``t`` (scalar or (N,)), or an (S+1, 3) or (N, S+1, 3) array. The
    effects' ``loads`` hooks are evaluated once for all rows.
    """
    packed = plant if isinstance(plant, PackedPlant) else pack_plant(plant)
    states = np.ascontiguousarray(np.atleast_2d(np.asarray(states, dtype=float)))
    n = states.shape[0]
    if states.shape[1] != N_STATES:
        raise ValueError(f"states: expected (N, {N_STATES}); found {states.shape}")
    dcmd = np.ascontiguousarray(np.broadcast_to(np.asarray(dcmd, dtype=float), (n, 3)))
    winds = _winds_at(packed, states, wind, t)
    rows = np.arange(n, dtype=np.int64)
    view = types.SimpleNamespace(scalars=packed.scalars[None], strips=packed.strips[None],
                                 plant_of=np.zeros(n, dtype=np.int64))
    extra = np.zeros((n, 6))
    if packed.load_effects:
        air = air_data(states, winds, t, view, rows)
        for effect in packed.load_effects:
            extra += effect.term.loads(effect.params, air)
    return batch.evaluate(states, dcmd, winds, packed.scalars[None], packed.strips[None], packed.terms[None], extra,
                          plant_of=view.plant_of)


def _winds_at(packed: PackedPlant, states: np.ndarray, wind: WindField | np.ndarray | None,
              t: float | np.ndarray) -> np.ndarray:
    """(N, S+1, 3) wind at the strip centres and CG of every state."""
    n, s = states.shape[0], packed.strips.shape[0]
    if wind is None or isinstance(wind, StillAir):
        return np.zeros((n, s + 1, 3))
    if isinstance(wind, np.ndarray):
        if wind.shape not in ((s + 1, 3), (n, s + 1, 3)):
            raise ValueError(f"wind: expected an ({s + 1}, 3) or ({n}, {s + 1}, 3) array; found {wind.shape}")
        return np.ascontiguousarray(np.broadcast_to(wind.astype(float), (n, s + 1, 3)))
    points = np.zeros((n, s + 1, 3))
    batch.strip_points(states, packed.strips[None], np.zeros(n, dtype=np.int64), np.full(n, packed.wind_at_cg),
                       np.arange(n, dtype=np.int64), points)
    times = np.broadcast_to(np.asarray(t, dtype=float), (n,))
    return np.asarray(wind.velocity(points, times), dtype=float)
