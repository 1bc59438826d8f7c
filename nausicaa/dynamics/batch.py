"""The compiled hot loop: the scalar model of kernel.py over a batch of rollouts.

Every function takes the full batch arrays and an ``active`` index array, and
touches only the rollouts listed there (terminated rollouts are left frozen
without copying arrays around). Plant arrays (``scalars``, ``strips``, ``terms``)
hold each distinct plant once; ``plant_of[n]`` says which one rollout n flies, so
a batch sharing one plant keeps its strip table in cache. Compiled once and
cached on disk.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
from numba import njit

from nausicaa.dynamics import kernel


def _drop_stale_cache() -> None:
    """Numba checks only this file's timestamp before reusing its on-disk cache, not kernel.py's:
    after an edit of the model the cache would silently keep the old equations. Key it on both."""
    here = Path(__file__).resolve()
    cache = here.parent / "__pycache__"
    stamp = hashlib.sha256(here.read_bytes() + Path(kernel.__file__).read_bytes()).hexdigest()
    marker = cache / "batch.source-sha256"
    try:
        if marker.read_text() == stamp:
            return
    except OSError:
        pass
    try:
        cache.mkdir(exist_ok=True)
        for stale in [*cache.glob("batch.*.nbi"), *cache.glob("batch.*.nbc")]:
            stale.unlink(missing_ok=True)
        marker.write_text(stamp)
    except OSError:  # a read-only install: numba then caches elsewhere, and nobody edits the kernel there
        pass


_drop_stale_cache()


@njit(cache=True)
def derivatives(states, dcmd, wind, scalars, strips, terms, plant_of, extra, active, out):
    """out[n] = f(states[n]) for every n in active."""
    for k in range(active.shape[0]):
        n = active[k]
        p = plant_of[n]
        rates = kernel.derivative(states[n], dcmd[n], wind[n], scalars[p], strips[p], terms[p], extra[n])
        for j in range(15):
            out[n, j] = rates[j]


@njit(cache=True)
def loads(states, wind, scalars, strips, terms, plant_of, active, out):
    """out[n] = aerodynamic [X, Y, Z, L, M, N] in body axes for every n in active."""
    for k in range(active.shape[0]):
        n = active[k]
        p = plant_of[n]
        values = kernel.aero_loads(states[n], kernel.attitude_trig(states[n]), wind[n], scalars[p], strips[p], terms[p])
        for j in range(6):
            out[n, j] = values[j]


@njit(cache=True)
def strip_points(states, strips, plant_of, at_cg_only, rows, out):
    """Arena-frame strip centres (and the CG in the last row) for the listed rollouts."""
    for k in range(rows.shape[0]):
        n = rows[k]
        kernel.strip_centres(states[n], strips[plant_of[n]], at_cg_only[n], out[n])


@njit(cache=True)
def stage_state(states, rates, h, active, out):
    """out[n] = states[n] + h rates[n]."""
    for k in range(active.shape[0]):
        n = active[k]
        for j in range(states.shape[1]):
            out[n, j] = states[n, j] + h * rates[n, j]


@njit(cache=True)
def rk4_update(states, k1, k2, k3, k4, dt, active):
    """states[n] += dt/6 (k1 + 2 k2 + 2 k3 + k4)."""
    for k in range(active.shape[0]):
        n = active[k]
        for j in range(states.shape[1]):
            states[n, j] += dt / 6.0 * (k1[n, j] + 2.0 * k2[n, j] + 2.0 * k3[n, j] + k4[n, j])


@njit(cache=True)
def rk4_step_frozen_wind(states, dcmd, wind, scalars, strips, terms, plant_of, extra, active, dt, k1, k2, k3, k4,
                         scratch):
    """One RK4 step with the wind and extra loads held fixed over the step (still air, uniform wind).

    Fuses the four stages into one call so that the per-step Python overhead vanishes.
    """
    derivatives(states, dcmd, wind, scalars, strips, terms, plant_of, extra, active, k1)
    stage_state(states, k1, 0.5 * dt, active, scratch)
    derivatives(scratch, dcmd, wind, scalars, strips, terms, plant_of, extra, active, k2)
    stage_state(states, k2, 0.5 * dt, active, scratch)
    derivatives(scratch, dcmd, wind, scalars, strips, terms, plant_of, extra, active, k3)
    stage_state(states, k3, dt, active, scratch)
    derivatives(scratch, dcmd, wind, scalars, strips, terms, plant_of, extra, active, k4)
    rk4_update(states, k1, k2, k3, k4, dt, active)


def evaluate(states: np.ndarray, dcmd: np.ndarray, wind: np.ndarray, scalars: np.ndarray, strips: np.ndarray,
             terms: np.ndarray, extra: np.ndarray | None = None, plant_of: np.ndarray | None = None) -> np.ndarray:
    """Convenience: dx/dt for a whole batch (no active subset), e.g. for tests and trim.

    Without ``plant_of``, row n uses plant n (or plant 0 when only one is given).
    """
    n = states.shape[0]
    out = np.zeros((n, 15))
    extra = np.zeros((n, 6)) if extra is None else extra
    if plant_of is None:
        plant_of = np.arange(n) if scalars.shape[0] == n else np.zeros(n, dtype=np.int64)
    derivatives(np.ascontiguousarray(states, dtype=float), np.ascontiguousarray(dcmd, dtype=float),
                np.ascontiguousarray(wind, dtype=float), scalars, strips, terms, plant_of, extra,
                np.arange(n, dtype=np.int64), out)
    return out


# Event codes of face_events; rollout.py maps them to nausicaa.arena.Outcome.
EVENT_NONE, EVENT_EXIT, EVENT_FLOOR, EVENT_CEILING, EVENT_WALL, EVENT_NUMERICAL = 0, 1, 2, 3, 4, 5


@njit(cache=True)
def face_events(previous, states, lo, hi, exit_x, speed_limit, rate_limit, active, code, fraction, min_margin):
    """Classify the step previous -> states of each active rollout.

    code[n]: EVENT_* of the earliest face crossed during the step (or a numerical failure);
    fraction[n]: where in the step it happened (0..1, linear in the CG position);
    min_margin[n]: updated with the margin to X_safe at the end of the step (exit face excluded).
    """
    for k in range(active.shape[0]):
        n = active[k]
        code[n] = EVENT_NONE
        fraction[n] = 1.0
        finite = True
        for j in range(states.shape[1]):
            if not np.isfinite(states[n, j]):
                finite = False
        speed = np.sqrt(states[n, 6] ** 2 + states[n, 7] ** 2 + states[n, 8] ** 2)
        rate = max(abs(states[n, 9]), abs(states[n, 10]), abs(states[n, 11]))
        if not finite or speed > speed_limit or rate > rate_limit or abs(np.cos(states[n, 4])) < 1e-6:
            code[n] = EVENT_NUMERICAL
            fraction[n] = 0.0
            continue
        best = 2.0
        for face in range(6):
            g0 = _face_margin(previous[n], lo, hi, exit_x, face)
            g1 = _face_margin(states[n], lo, hi, exit_x, face)
            if g1 < 0.0:
                f = g0 / (g0 - g1) if g0 > 0.0 else 0.0
                if f < best:
                    best = f
                    code[n] = _face_code(face)
        if code[n] != EVENT_NONE:
            fraction[n] = best
        margin = _safety_margin(states[n], lo, hi)
        if margin < min_margin[n]:
            min_margin[n] = margin


@njit(cache=True)
def _face_margin(x, lo, hi, exit_x, face):
    if face == 0:
        return exit_x - x[0]
    if face == 1:
        return x[2] - lo[2]
    if face == 2:
        return hi[2] - x[2]
    if face == 3:
        return x[1] - lo[1]
    if face == 4:
        return hi[1] - x[1]
    return x[0] - lo[0]


@njit(cache=True)
def _face_code(face):
    if face == 0:
        return EVENT_EXIT
    if face == 1:
        return EVENT_FLOOR
    if face == 2:
        return EVENT_CEILING
    return EVENT_WALL


@njit(cache=True)
def _safety_margin(x, lo, hi):
    return min(x[0] - lo[0], x[1] - lo[1], hi[1] - x[1], x[2] - lo[2], hi[2] - x[2])


@njit(cache=True)
def safety_margins(states, lo, hi, out):
    for n in range(states.shape[0]):
        out[n] = _safety_margin(states[n], lo, hi)
