"""Batched fixed-step RK4 rollouts: the one simulation loop every stage uses (DESIGN.md section 9).

``rollout(plants, x0, controller, wind, ...)`` flies N gliders at once. Each rollout
has its own initial state, plant (``PlantParams``, randomised or not), wind field,
timing (state-feedback delay, command delay, actuator time constants, jitter) and
controller. The loop, per integration step of ``dt`` (200 Hz by default):

1. at every command instant (50 Hz): the controller sees the state ``state_delay_s``
   ago, its output is saturated and rounded to the lattice (eq. B.16), mapped to
   surface targets (eq. B.25) plus any neutral offset, and queued to arrive
   ``command_delay_s`` (+ jitter) later;
2. each actuator moves toward the latest command that has arrived, by the
   first-order lag of eq. 6.7, integrated with the rest of the state (targets change
   only at step boundaries, so arrival times are resolved to one step);
3. one RK4 step of the 15-state model; the wind is sampled at every strip centre
   (or only at the CG) at every stage, and effect ``loads`` hooks are added;
4. events: the CG crossing a face of the flight volume (exit face = success,
   floor, ceiling, lateral walls and the upstream face = wall) ends the rollout at
   the interpolated crossing; a non-finite state, |v| > ``speed_limit``, a body rate
   above ``rate_limit`` or cos θ ≈ 0 ends it as a numerical failure. Terminated
   rollouts stay frozen while the others go on.

Outputs are summaries for every rollout (outcome, end time and state, minimum
safety margin, change of specific energy H = z + |v|²/2g, time in useful lift) and,
with ``record_every=k``, the state every k steps and every executed command.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from nausicaa.arena import EXIT_X, SAFE_VOLUME, Outcome
from nausicaa.core.errors import InputError, ParamsError
from nausicaa.dynamics import batch
from nausicaa.dynamics import kernel as K
from nausicaa.dynamics.commands import quantise, surface_targets
from nausicaa.dynamics.controllers import Controller, NeutralCommand
from nausicaa.dynamics.effects import AirData, BoundEffect
from nausicaa.dynamics.packing import PackedBatch, pack_batch
from nausicaa.dynamics.plant import PlantParams, TimingParams
from nausicaa.dynamics.state import N_STATES, body_to_arena, specific_energy
from nausicaa.dynamics.wind import StillAir, WindField

_OUTCOMES = {
    batch.EVENT_NONE: Outcome.IN_FLIGHT,
    batch.EVENT_EXIT: Outcome.EXIT,
    batch.EVENT_FLOOR: Outcome.FLOOR,
    batch.EVENT_CEILING: Outcome.CEILING,
    batch.EVENT_WALL: Outcome.WALL,
    batch.EVENT_NUMERICAL: Outcome.NUMERICAL_FAILURE,
}


@dataclass(frozen=True)
class Faces:
    """The flight-volume faces that end a rollout: an axis-aligned box (arena frame) and the exit plane x = exit_x."""

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]
    exit_x: float

    @classmethod
    def arena(cls) -> "Faces":
        """X_safe of eq. 6.2 with its downstream face as the exit (nausicaa.arena)."""
        return cls(lo=SAFE_VOLUME.lo, hi=SAFE_VOLUME.hi, exit_x=EXIT_X)

    @classmethod
    def unbounded(cls) -> "Faces":
        """No faces: only the horizon or a numerical failure ends a rollout."""
        return cls(lo=(-math.inf,) * 3, hi=(math.inf,) * 3, exit_x=math.inf)


@dataclass
class RolloutResult:
    """Per-rollout summaries, and trajectories when they were recorded."""

    outcome: np.ndarray  # (N,) Outcome values as strings, e.g. "exit"
    t_end: np.ndarray  # (N,) s
    final_state: np.ndarray  # (N, 15) at t_end
    min_margin: np.ndarray  # (N,) m, smallest distance to a face of X_safe (exit face excluded)
    energy_change: np.ndarray  # (N,) m, H(t_end) - H(0)
    time_in_lift: np.ndarray  # (N,) s with the vertical wind at the CG above useful_lift_mps
    t: np.ndarray | None = None  # (T,) recording times
    states: np.ndarray | None = None  # (N, T, 15), NaN after termination
    t_command: np.ndarray | None = None  # (C,) command instants
    commands: np.ndarray | None = None  # (N, C, 3) executed (saturated, quantised) commands, NaN when not issued

    def counts(self) -> dict[str, int]:
        values, counts = np.unique(self.outcome, return_counts=True)
        return {str(v): int(c) for v, c in zip(values, counts)}


def rollout(
    plants: PlantParams | Sequence[PlantParams],
    x0: np.ndarray,
    controller: Controller | Sequence[Controller] | None = None,
    wind: WindField | Sequence[WindField] | None = None,
    *,
    duration: float = 3.0,
    dt: float = 1.0 / 200.0,
    command_period: float = 0.02,
    timing: TimingParams | Sequence[TimingParams] | None = None,
    faces: Faces | None = None,
    record_every: int | None = None,
    useful_lift_mps: float = 0.3,
    seed: int = 0,
    speed_limit: float = 60.0,
    rate_limit: float = 100.0,
) -> RolloutResult:
    """Fly a batch of rollouts; see the module docstring.

    ``plants``, ``controller``, ``wind`` and ``timing`` are each one object for every
    rollout or a sequence with one per rollout. ``timing`` defaults to each plant's own.
    ``seed`` drives the command-delay jitter; rollout n draws from ``default_rng([seed, n])``,
    so its numbers do not depend on the rest of the batch.
    """
    simulation = _Simulation(plants, x0, controller, wind, duration, dt, command_period, timing,
                             faces or Faces.arena(), record_every, useful_lift_mps, seed, speed_limit, rate_limit)
    return simulation.run()


class _Simulation:
    def __init__(self, plants, x0, controller, wind, duration, dt, command_period, timing, faces, record_every,
                 useful_lift_mps, seed, speed_limit, rate_limit):
        self.x0 = _initial_states(x0)
        n = self.n = self.x0.shape[0]
        self.dt, self.n_steps, self.steps_per_command = _step_counts(duration, dt, command_period)
        plant_list = _per_rollout(plants, n, "plants")
        timing_list = _per_rollout(timing, n, "timing")
        self.plant = pack_batch(plant_list, timing_list)
        self.controllers = _groups(controller, n, NeutralCommand(), "controller")
        self.winds = _groups(wind, n, StillAir(), "wind")
        self.faces = faces
        self.lo, self.hi = np.asarray(faces.lo, dtype=float), np.asarray(faces.hi, dtype=float)
        self.record_every = record_every
        self.useful_lift = useful_lift_mps
        self.speed_limit, self.rate_limit = speed_limit, rate_limit
        self.load_groups = _effect_groups(self.plant.load_effects)
        self.frozen_wind = all(getattr(field, "steady_uniform", False) for field, _ in self.winds) and not self.load_groups
        self._allocate(seed)

    # -- setup ---------------------------------------------------------------------------------

    def _allocate(self, seed: int) -> None:
        n, s = self.n, self.plant.strips.shape[1]
        self.states = self.x0.copy()
        self.k = [np.zeros((n, N_STATES)) for _ in range(4)]
        self.scratch = self.x0.copy()
        self.previous = self.x0.copy()
        self.wind = np.zeros((n, s + 1, 3))
        self.points = np.zeros((n, s + 1, 3))
        self.extra = np.zeros((n, 6))
        self.dcmd = self.x0[:, 12:15].copy()
        self.active_mask = np.ones(n, dtype=bool)
        self.code = np.zeros(n, dtype=np.int64)
        self.fraction = np.ones(n)
        self.outcome = np.full(n, batch.EVENT_NONE, dtype=np.int64)
        self.t_end = np.full(n, self.n_steps * self.dt)
        self.final = self.x0.copy()
        self.min_margin = np.full(n, np.inf)
        batch.safety_margins(self.x0, self.lo, self.hi, self.min_margin)
        self.time_in_lift = np.zeros(n)
        n_commands = -(-self.n_steps // self.steps_per_command)  # command instants before the horizon
        self.commands = np.full((n, n_commands, 3), np.nan)
        self.targets = np.zeros((n, n_commands, 3))
        self.arrival = self._arrival_times(n_commands, seed)
        self.pointer = np.full(n, -1)
        self.history_length = int(math.ceil(self.plant.state_delay.max() / self.dt)) + 2
        self.history = np.zeros((self.history_length, n, N_STATES))
        self.history[0] = self.x0
        if self.record_every:
            n_records = self.n_steps // self.record_every + 1
            self.recorded = np.full((n, n_records, N_STATES), np.nan)
            self.recorded[:, 0] = self.x0

    def _arrival_times(self, n_commands: int, seed: int) -> np.ndarray:
        issue = np.arange(n_commands) * self.steps_per_command * self.dt
        arrival = issue[None, :] + self.plant.command_delay[:, None]
        for n in np.flatnonzero(self.plant.jitter > 0.0):
            arrival[n] += np.random.default_rng([seed, int(n)]).uniform(0.0, self.plant.jitter[n], n_commands)
        # A command never overtakes an earlier one.
        return np.maximum.accumulate(arrival, axis=1)

    # -- the loop --------------------------------------------------------------------------------

    def run(self) -> RolloutResult:
        self._initial_events()
        if self.frozen_wind:
            self._sample_wind(self.states, 0.0)
        for step in range(self.n_steps):
            active = np.flatnonzero(self.active_mask)
            if active.size == 0:
                break
            t = step * self.dt
            if step % self.steps_per_command == 0:
                self._issue_commands(step // self.steps_per_command, t)
            self._advance_targets(t, active)
            self.previous[active] = self.states[active]
            self._integrate(t, active)
            self._handle_events(step, active)
            self.history[(step + 1) % self.history_length] = self.states
            if self.record_every and (step + 1) % self.record_every == 0:
                index = (step + 1) // self.record_every
                live = self.active_mask
                self.recorded[live, index] = self.states[live]
        return self._result()

    def _initial_events(self) -> None:
        """A rollout that starts outside the volume or with a bad state ends at t = 0."""
        all_rows = np.arange(self.n)
        # A zero-length step from x0 to x0 flags any face x0 is already beyond.
        batch.face_events(self.x0, self.x0, self.lo, self.hi, self.faces.exit_x, self.speed_limit, self.rate_limit,
                          all_rows, self.code, self.fraction, self.min_margin)
        for n in np.flatnonzero(self.code != batch.EVENT_NONE):
            self._terminate(n, self.code[n], 0.0, self.x0[n])

    def _integrate(self, t: float, active: np.ndarray) -> None:
        dt = self.dt
        p = self.plant
        if self.frozen_wind:
            batch.rk4_step_frozen_wind(self.states, self.dcmd, self.wind, p.scalars, p.strips, p.terms, p.plant_of,
                                       self.extra, active, dt, *self.k, self.scratch)
            self._count_lift(active)
            return
        k1, k2, k3, k4 = self.k
        self._rates(self.states, t, active, k1)
        self._count_lift(active)
        batch.stage_state(self.states, k1, 0.5 * dt, active, self.scratch)
        self._rates(self.scratch, t + 0.5 * dt, active, k2)
        batch.stage_state(self.states, k2, 0.5 * dt, active, self.scratch)
        self._rates(self.scratch, t + 0.5 * dt, active, k3)
        batch.stage_state(self.states, k3, dt, active, self.scratch)
        self._rates(self.scratch, t + dt, active, k4)
        batch.rk4_update(self.states, k1, k2, k3, k4, dt, active)

    def _rates(self, states: np.ndarray, t: float, active: np.ndarray, out: np.ndarray) -> None:
        p = self.plant
        self._sample_wind(states, t)
        if self.load_groups:
            self.extra[:] = 0.0
            for effect, rows in self.load_groups:
                live = rows[self.active_mask[rows]]
                if live.size:
                    self.extra[live] += effect.term.loads(effect.params, air_data(states, self.wind, t, p, live))
        batch.derivatives(states, self.dcmd, self.wind, p.scalars, p.strips, p.terms, p.plant_of, self.extra, active, out)

    def _sample_wind(self, states: np.ndarray, t: float) -> None:
        for field, rows in self.winds:
            if isinstance(field, StillAir):
                continue
            batch.strip_points(states, self.plant.strips, self.plant.plant_of, self.plant.wind_at_cg, rows, self.points)
            velocity = np.asarray(field.velocity(self.points[rows], np.full(rows.size, t)), dtype=float)
            if velocity.shape != (rows.size, self.points.shape[1], 3):
                raise InputError(
                    f"wind field {field!r}: velocity() returned shape {velocity.shape}; "
                    f"expected {(rows.size, self.points.shape[1], 3)} (one vector per point)"
                )
            self.wind[rows] = velocity

    def _count_lift(self, active: np.ndarray) -> None:
        rising = self.wind[active, -1, 2] > self.useful_lift
        self.time_in_lift[active[rising]] += self.dt

    # -- commands and delays ---------------------------------------------------------------------

    def _issue_commands(self, index: int, t: float) -> None:
        x_hat = self._delayed_states(t)
        raw = np.zeros((self.n, 3))
        times = np.full(self.n, t)
        for controller, rows in self.controllers:
            u = np.asarray(controller.command(times[rows], x_hat[rows]), dtype=float)
            if u.shape != (rows.size, 3):
                raise InputError(f"controller {controller!r}: command() returned shape {u.shape}; expected {(rows.size, 3)}")
            raw[rows] = u
        nu = quantise(raw, self.plant.lattice_step)
        live = self.active_mask
        self.commands[live, index] = nu[live]
        self.targets[:, index] = surface_targets(nu, self.plant.surface_limits) + self.plant.neutral_offset

    def _delayed_states(self, t: float) -> np.ndarray:
        """Each rollout's state state_delay ago, linearly interpolated between steps (x0 before t = 0)."""
        step = int(round(t / self.dt))
        delayed = (t - self.plant.state_delay) / self.dt
        before_start = delayed <= 0.0
        lower = np.clip(np.floor(delayed).astype(int), 0, step)
        upper = np.minimum(lower + 1, step)
        weight = np.clip(delayed - lower, 0.0, 1.0)[:, None]
        rows = np.arange(self.n)
        a = self.history[lower % self.history_length, rows]
        b = self.history[upper % self.history_length, rows]
        x_hat = a + weight * (b - a)
        x_hat[before_start] = self.x0[before_start]
        return x_hat

    def _advance_targets(self, t: float, active: np.ndarray) -> None:
        n_commands = self.arrival.shape[1]
        while True:
            nxt = self.pointer[active] + 1
            ready = nxt < n_commands
            ready[ready] = self.arrival[active[ready], nxt[ready]] <= t + 1e-9
            if not ready.any():
                break
            self.pointer[active[ready]] += 1
        moved = active[self.pointer[active] >= 0]
        self.dcmd[moved] = self.targets[moved, self.pointer[moved]]

    # -- events ------------------------------------------------------------------------------------

    def _handle_events(self, step: int, active: np.ndarray) -> None:
        batch.face_events(self.previous, self.states, self.lo, self.hi, self.faces.exit_x, self.speed_limit,
                          self.rate_limit, active, self.code, self.fraction, self.min_margin)
        for n in active[self.code[active] != batch.EVENT_NONE]:
            f = self.fraction[n]
            if self.code[n] == batch.EVENT_NUMERICAL:
                state = self.previous[n]
            else:
                state = self.previous[n] + f * (self.states[n] - self.previous[n])
            self._terminate(n, self.code[n], (step + f) * self.dt, state)

    def _terminate(self, n: int, code: int, t: float, state: np.ndarray) -> None:
        self.active_mask[n] = False
        self.outcome[n] = code
        self.t_end[n] = t
        self.final[n] = state
        self.states[n] = state
        self.scratch[n] = state
        if code != batch.EVENT_NUMERICAL:
            self.min_margin[n] = min(self.min_margin[n], _margin(state, self.lo, self.hi))

    def _result(self) -> RolloutResult:
        live = self.active_mask
        self.final[live] = self.states[live]
        gravity = self.plant.gravity  # H uses each plant's own g
        energy = specific_energy(self.final, gravity)
        energy0 = specific_energy(self.x0, gravity)
        result = RolloutResult(
            outcome=np.array([_OUTCOMES[int(c)].value for c in self.outcome]),
            t_end=self.t_end,
            final_state=self.final,
            min_margin=self.min_margin,
            energy_change=energy - energy0,
            time_in_lift=self.time_in_lift,
            t_command=np.arange(self.commands.shape[1]) * self.steps_per_command * self.dt,
            commands=self.commands,
        )
        if self.record_every:
            result.t = np.arange(self.recorded.shape[1]) * self.record_every * self.dt
            result.states = self.recorded
        return result


# -- helpers ------------------------------------------------------------------------------------


def air_data(states: np.ndarray, wind: np.ndarray, t: float, plant: PackedBatch, rows: np.ndarray) -> AirData:
    """Air data at the CG for the listed rollouts, as the kernel computes it (for effect ``loads`` hooks)."""
    x = states[rows]
    c = body_to_arena(x[:, 3:6])
    w_cg = wind[rows, -1] * np.array([1.0, 1.0, -1.0])
    air = x[:, 6:9] - np.einsum("mji,mj->mi", c, w_cg)
    u, v, w = air.T
    v2 = np.sum(air**2, axis=1)
    speed = np.sqrt(v2 + K.V_EPS**2)
    sc = plant.scalars[plant.plant_of[rows]]
    b, cr = sc[:, K.P_BREF], sc[:, K.P_CREF]
    strips = plant.strips[plant.plant_of[rows]]
    return AirData(
        t=np.full(rows.size, t),
        state=x,
        air_velocity=air,
        airspeed=speed,
        alpha=np.arctan2(w, u),
        beta=np.arctan2(v, np.sqrt(u**2 + w**2)),
        p_hat=x[:, 9] * b / (2 * speed),
        q_hat=x[:, 10] * cr / (2 * speed),
        r_hat=x[:, 11] * b / (2 * speed),
        qbar=0.5 * sc[:, K.P_RHO] * v2,
        wind=wind[rows],
        strip_position=strips[:, :, K.S_RX:K.S_RZ + 1],
        strip_normal=strips[:, :, K.S_NX:K.S_NZ + 1],
        strip_area=strips[:, :, K.S_AREA],
        s_ref=sc[:, K.P_SREF],
        b_ref=b,
        c_ref=cr,
    )


def _margin(state: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> float:
    return float(min(state[0] - lo[0], state[1] - lo[1], hi[1] - state[1], state[2] - lo[2], hi[2] - state[2]))


def _initial_states(x0: Any) -> np.ndarray:
    x = np.array(x0, dtype=float)
    if x.ndim == 1:
        x = x[None, :]
    if x.ndim != 2 or x.shape[1] != N_STATES:
        raise InputError(f"x0: expected (N, {N_STATES}) initial states (or one ({N_STATES},) state); found shape {x.shape}")
    if x.shape[0] == 0:
        raise InputError("x0: at least one initial state is needed")
    return x


def _step_counts(duration: float, dt: float, command_period: float) -> tuple[float, int, int]:
    if dt <= 0.0 or duration <= 0.0:
        raise ParamsError(f"rollout: dt and duration must be positive; found dt={dt}, duration={duration}")
    ratio = command_period / dt
    if command_period <= 0.0 or abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
        raise ParamsError(f"rollout: command_period ({command_period} s) must be a whole multiple of dt ({dt} s)")
    return dt, int(round(duration / dt)), int(round(ratio))


def _per_rollout(value: Any, n: int, what: str) -> list[Any]:
    if isinstance(value, (list, tuple)):
        if len(value) != n:
            raise InputError(f"{what}: expected one per rollout ({n}); found {len(value)}")
        return list(value)
    return [value] * n


def _groups(value: Any, n: int, default: Any, what: str) -> list[tuple[Any, np.ndarray]]:
    """[(object, rows using it)] in order of first use."""
    objects = _per_rollout(default if value is None else value, n, what)
    order: dict[int, tuple[Any, list[int]]] = {}
    for row, obj in enumerate(objects):
        if obj is None:
            raise InputError(f"{what}[{row}]: None; give an object for every rollout")
        order.setdefault(id(obj), (obj, []))[1].append(row)
    return [(obj, np.array(rows, dtype=np.int64)) for obj, rows in order.values()]


def _effect_groups(per_rollout: list[list[BoundEffect]]) -> list[tuple[BoundEffect, np.ndarray]]:
    groups: dict[int, tuple[BoundEffect, list[int]]] = {}
    for row, effects in enumerate(per_rollout):
        for effect in effects:
            groups.setdefault(id(effect), (effect, []))[1].append(row)
    return [(effect, np.array(rows, dtype=np.int64)) for effect, rows in groups.values()]
