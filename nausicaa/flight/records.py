"""Throw records: one hand launch, from the launch gate to the end of the flight (thesis 6.1.1, 6.2.3).

A ThrowRecord holds the launch-gate state (interpolated to the launch plane
x = 1.3 m, accepted only after two consecutive frames inside X_launch,
eq. 6.3), the processed 200 Hz state stream (time and the 15 states in the
order of eq. 6.1), the logged normalised aggregate commands with the times
they were issued, and what is known of the throw: session, case, fan layout
and outcome. Times are seconds since the launch-gate crossing.

Three ways in and out:

- the lab's CSV throw folders (``metrics/state_samples.csv`` and either
  ``metrics/command_schedule.csv`` for the calibration launches or
  ``metrics/controller_decisions.csv`` for the flight tests; column sets differ
  between sessions, so every column is read by name), and a writer of the same
  layout;
- MCAP files with JSON-schema channels that Foxglove can show (``/pose``,
  ``/state``, ``/command``, ``/event``), several throws per file.

A folder that cannot be a throw (missing file, frame numbers going backwards,
NaN poses, launch outside the gate, no gate crossing) comes back as a
Rejection naming the folder and the reason; reading never raises on bad data.
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable

import numpy as np

from nausicaa.arena.geometry import LAUNCH_GATE, LAUNCH_PLANE_X, SAFE_VOLUME, EXIT_X, LaunchGate, Outcome
from nausicaa.core.errors import InputError

STATE_NAMES = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "delta_a", "delta_e", "delta_r")
LAB_STATE_COLUMNS = ("x_w", "y_w", "z_w") + STATE_NAMES[3:]
COMMAND_NAMES = ("delta_a", "delta_e", "delta_r")
LAB_COMMAND_COLUMNS = tuple(f"{name}_cmd_norm" for name in COMMAND_NAMES)
POSE = slice(0, 6)

STATE_FILE = "metrics/state_samples.csv"
SCHEDULE_FILE = "metrics/command_schedule.csv"
DECISIONS_FILE = "metrics/controller_decisions.csv"
EVENTS_FILE = "metrics/runtime_events.csv"
FANS_FILE = "metrics/fan_positions.csv"
POSTHOC_FILE = "metrics/posthoc_throw.csv"
SUMMARY_FILES = ("manifests/glider_calibration_throw_summary.json", "manifests/real_flight_runtime_summary.json")
IDENTITY_FILE = "manifests/nausicaa_record.json"  # written by write_throw_folder; the lab's folders lack it

# A record that starts past the launch plane (the lab recorded from the handoff) is
# extrapolated back to it over at most this distance: about 25 ms at launch speed.
MAX_BACK_EXTRAPOLATION_M = 0.15


@dataclass(frozen=True)
class Rejection:
    """A throw folder or stream that is not a usable record, and why."""

    source: str  # the folder or file
    kind: str  # missing_file, missing_column, bad_value, frame_order, time_order, nan_pose, nan_state,
    #            too_short, launch_outside_gate, no_gate_crossing
    reason: str
    id: str = ""  # the record id the source would have had

    def __str__(self) -> str:
        return f"{self.source}: rejected ({self.kind}): {self.reason}"


@dataclass(frozen=True, eq=False)
class ThrowRecord:
    """One launch. Arrays: t_s (K,), frame (K,), states (K, 15), launch (15,), command_t_s (M,), commands (M, 3)."""

    id: str
    session: str
    case: str
    t_s: np.ndarray
    frame: np.ndarray
    states: np.ndarray
    launch: np.ndarray
    command_t_s: np.ndarray
    commands: np.ndarray
    outcome: Outcome = Outcome.IN_FLIGHT
    termination: str = ""  # the source's own termination reason, verbatim
    fan_layout: tuple[tuple[float, float], ...] | None = None  # None: not known; (): no fans
    launch_source: str = "plane_crossing"  # or "extrapolated" (the stream starts past the plane)
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        k, m = len(self.t_s), len(self.command_t_s)
        checks = {
            "frame": (self.frame.shape, (k,)),
            "states": (self.states.shape, (k, len(STATE_NAMES))),
            "launch": (self.launch.shape, (len(STATE_NAMES),)),
            "commands": (self.commands.shape, (m, len(COMMAND_NAMES))),
        }
        for name, (found, expected) in checks.items():
            if found != expected:
                raise ValueError(f"ThrowRecord {self.id}: {name} has shape {found}, expected {expected}")

    @property
    def duration_s(self) -> float:
        return float(self.t_s[-1]) if len(self.t_s) else 0.0

    def command_at(self, t_s: np.ndarray | float) -> np.ndarray:
        """The logged command in force at each time (sample and hold); neutral before the first."""
        t = np.asarray(t_s, dtype=float)
        index = np.searchsorted(self.command_t_s, t, side="right") - 1
        held = self.commands[np.clip(index, 0, None)] if len(self.commands) else np.zeros(t.shape + (3,))
        return np.where((index >= 0)[..., None], held, 0.0)

    def same_as(self, other: "ThrowRecord") -> bool:
        """Exact equality of every field (arrays bit for bit)."""
        arrays = ("t_s", "frame", "states", "launch", "command_t_s", "commands")
        scalars = ("id", "session", "case", "outcome", "termination", "fan_layout", "launch_source")
        return all(np.array_equal(getattr(self, a), getattr(other, a)) for a in arrays) and all(
            getattr(self, s) == getattr(other, s) for s in scalars
        )


# -- the launch gate (eq. 6.3) ------------------------------------------------------------------


@dataclass(frozen=True)
class GateCrossing:
    t_s: float
    state: np.ndarray
    source: str


def launch_gate_crossing(t_s: np.ndarray, states: np.ndarray, gate: LaunchGate = LAUNCH_GATE,
                         plane_x: float = LAUNCH_PLANE_X, approved: int | None = None) -> GateCrossing | tuple[str, str]:
    """Where the launch is accepted: the state interpolated to the plane x = plane_x.

    A launch is accepted after two consecutive frames inside the gate; `approved`
    names a frame the source itself certified (the lab's runtime applied the same
    rule to frames before its record began). Returns the crossing, or
    (rejection kind, reason).
    """
    inside = np.array([gate.contains(s) for s in states])
    if approved is None:
        pairs = np.flatnonzero(inside[:-1] & inside[1:])
        if len(pairs) == 0:
            if inside.all():
                return "too_short", f"{len(states)} frame(s): the launch gate needs two consecutive frames"
            outside = int(np.flatnonzero(~inside)[0])
            return "launch_outside_gate", (
                "no two consecutive frames inside the launch gate X_launch (eq. 6.3); "
                f"frame {outside + 1} of the stream violates: {', '.join(gate.violations(states[outside]))}"
            )
    elif not inside[approved]:
        return "launch_outside_gate", f"the approved launch state violates the gate on: {', '.join(gate.violations(states[approved]))}"

    x = states[:, 0]
    crossing = _plane_crossing(t_s, states, plane_x)
    if crossing is None:
        if x[0] >= plane_x and len(x) > 1 and x[0] - plane_x <= MAX_BACK_EXTRAPOLATION_M and x[1] > x[0]:
            crossing = _interpolate(t_s, states, 0, (plane_x - x[0]) / (x[1] - x[0]), "extrapolated")
            crossing.state[0] = plane_x
        else:
            where = f"starts at x = {x[0]:.3f} m" if x[0] >= plane_x else f"reaches at most x = {x.max():.3f} m"
            return "no_gate_crossing", f"the stream never crosses the launch plane x = {plane_x} m (it {where})"
    violated = gate.violations(crossing.state)
    if violated:
        values = ", ".join(f"{name}" for name in violated)
        return "launch_outside_gate", f"the state at the launch plane violates X_launch on: {values}"
    return crossing


def _plane_crossing(t_s: np.ndarray, states: np.ndarray, plane_x: float) -> GateCrossing | None:
    x = states[:, 0]
    segments = np.flatnonzero((x[:-1] < plane_x) & (x[1:] >= plane_x))
    if len(segments) == 0:
        return None
    j = int(segments[0])
    crossing = _interpolate(t_s, states, j, (plane_x - x[j]) / (x[j + 1] - x[j]), "plane_crossing")
    crossing.state[0] = plane_x  # exactly on the plane, not one rounding error before it
    return crossing


def _interpolate(t_s: np.ndarray, states: np.ndarray, j: int, fraction: float, source: str) -> GateCrossing:
    # (1 - f) a + f b is exact at both ends, so a written launch frame reads back bit for bit.
    state = (1.0 - fraction) * states[j] + fraction * states[j + 1]
    t = (1.0 - fraction) * t_s[j] + fraction * t_s[j + 1]
    return GateCrossing(t_s=float(t), state=state, source=source)


# -- outcomes -------------------------------------------------------------------------------------


def outcome_from_reason(reason: str) -> Outcome | None:
    """Map a termination reason (the lab's, e.g. 'exit_gate_front_wall', or an Outcome value) to an Outcome."""
    text = reason.strip().lower()
    if not text:
        return None
    try:
        return Outcome(text)
    except ValueError:
        pass
    keywords = (
        (("front_wall", "exit_face", "exit_plane"), Outcome.EXIT),
        (("floor",), Outcome.FLOOR),
        (("ceiling",), Outcome.CEILING),
        (("wall", "side", "lateral"), Outcome.WALL),
        (("occlu", "tracking"), Outcome.TRACKING_LOSS),
        (("timeout", "runtime", "time_limit"), Outcome.RUNTIME_LIMIT),
    )
    for words, outcome in keywords:
        if any(word in text for word in words):
            return outcome
    return None


def outcome_from_final_state(state: np.ndarray, tolerance_m: float = 0.02) -> Outcome:
    """The face of X_safe the last frame is at or beyond; in flight if none."""
    x, y, z = state[:3]
    if x >= EXIT_X - tolerance_m:
        return Outcome.EXIT
    lo, hi = SAFE_VOLUME.lo, SAFE_VOLUME.hi
    if z <= lo[2] + tolerance_m:
        return Outcome.FLOOR
    if z >= hi[2] - tolerance_m:
        return Outcome.CEILING
    if y <= lo[1] + tolerance_m or y >= hi[1] - tolerance_m or x <= lo[0] + tolerance_m:
        return Outcome.WALL
    return Outcome.IN_FLIGHT


# -- reading the lab's CSV folders -------------------------------------------------------------


class _Reject(Exception):
    def __init__(self, kind: str, reason: str):
        self.kind, self.reason = kind, reason


def find_throw_folders(root: Path | str) -> list[Path]:
    """Every folder under root that holds a metrics/state_samples.csv, sorted."""
    return sorted(path.parent.parent for path in Path(root).rglob("state_samples.csv") if path.parent.name == "metrics")


def read_throws(root: Path | str) -> list[ThrowRecord | Rejection]:
    """Every throw folder under root, ids relative to root."""
    root = Path(root)
    return [read_throw_folder(folder, record_id=folder.relative_to(root).as_posix()) for folder in find_throw_folders(root)]


def read_throw_folder(folder: Path | str, record_id: str | None = None) -> ThrowRecord | Rejection:
    """A lab throw folder (calibration vNNN or flight throw_NNN layout) as a record, or why not."""
    folder = Path(folder)
    record_id = record_id or _default_id(folder)
    try:
        return _read_folder(folder, record_id)
    except _Reject as rejected:
        return Rejection(source=str(folder), kind=rejected.kind, reason=rejected.reason, id=record_id)


def _read_folder(folder: Path, record_id: str) -> ThrowRecord:
    identity = _read_json(folder / IDENTITY_FILE)
    host_t, frame, states = _read_state_stream(folder / STATE_FILE)
    events = _read_events(folder / EVENTS_FILE)
    approved_state, approved_t = _approved_launch(events, host_t, states)

    gate_t, gate_states, approved = host_t, states, None
    if approved_state is not None:
        at = int(np.searchsorted(host_t, approved_t, side="right"))
        gate_t = np.insert(host_t, at, approved_t)
        gate_states = np.insert(states, at, approved_state, axis=0)
        approved = at
    crossing = launch_gate_crossing(gate_t, gate_states, approved=approved)
    if isinstance(crossing, tuple):
        raise _Reject(*crossing)
    t0 = crossing.t_s

    command_host_t, commands = _read_commands(folder, host_t, events)
    session, case = _session_and_case(folder, identity)
    termination = _termination_reason(folder, events, identity)
    outcome = _outcome(identity, termination, states[-1])
    return ThrowRecord(
        id=identity.get("id", record_id),
        session=session,
        case=case,
        t_s=host_t - t0,
        frame=frame,
        states=states,
        launch=crossing.state,
        command_t_s=command_host_t - t0,
        commands=commands,
        outcome=outcome,
        termination=termination,
        fan_layout=_fan_layout(folder, identity),
        launch_source=identity.get("launch_source", crossing.source),
        meta={"folder": str(folder)},
    )


def _read_state_stream(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rows = _read_csv(path, required=("t_host_s", "frame_number") + LAB_STATE_COLUMNS)
    if len(rows) < 2:
        raise _Reject("too_short", f"{path.name} has {len(rows)} frame(s); a throw needs at least two")
    host_t = _column(rows, "t_host_s", path)
    frame = _column(rows, "frame_number", path)
    states = np.column_stack([_column(rows, name, path) for name in LAB_STATE_COLUMNS])

    bad_pose = ~np.isfinite(states[:, POSE]).all(axis=1)
    if bad_pose.any():
        row = int(np.flatnonzero(bad_pose)[0])
        raise _Reject("nan_pose", f"{path.name} row {row + 2}: the pose (x_w .. psi) has NaN or missing values")
    bad_state = ~np.isfinite(states).all(axis=1) | ~np.isfinite(host_t) | ~np.isfinite(frame)
    if bad_state.any():
        row = int(np.flatnonzero(bad_state)[0])
        raise _Reject("nan_state", f"{path.name} row {row + 2}: NaN or missing values in time, frame or state")
    steps = np.diff(frame)
    if np.any(steps < 0):
        row = int(np.flatnonzero(steps < 0)[0]) + 1
        raise _Reject("frame_order", f"{path.name} row {row + 2}: frame_number goes backwards ({frame[row - 1]:.0f} then {frame[row]:.0f})")
    # A repeated frame number is the same pose delivered twice: keep the first.
    keep = np.concatenate([[True], steps > 0])
    host_t, frame, states = host_t[keep], frame[keep], states[keep]
    if np.any(np.diff(host_t) <= 0):
        row = int(np.flatnonzero(np.diff(host_t) <= 0)[0]) + 1
        raise _Reject("time_order", f"{path.name}: t_host_s does not increase at frame {frame[row]:.0f}")
    return host_t, frame.astype(np.int64), states


def _approved_launch(events: list[dict], host_t: np.ndarray, states: np.ndarray) -> tuple[np.ndarray | None, float]:
    """The launch-gate state the source's runtime approved, when it logged one.

    Some sessions logged the approved pose and rates but only the speed, not the
    body velocities: those are taken from the first recorded frame after the
    approval (a few milliseconds later), so eq. 6.3 can still be checked on them.
    """
    for event in events:
        if not event["event"].startswith("launch_gate_approved"):
            continue
        d, t = event["details"], event["t_host_s"]
        after = states[min(int(np.searchsorted(host_t, t)), len(states) - 1)]
        try:
            angles = [d[f"{a}_rad"] if f"{a}_rad" in d else math.radians(d[f"{a}_deg"]) for a in ("phi", "theta", "psi")]
            pose = [d["x_w_m"], d["y_w_m"], d["z_w_m"], *angles]
        except (KeyError, TypeError, ValueError):
            continue  # an approval without a usable pose: fall back to the two-frame rule
        keys = ("u_m_s", "v_m_s", "w_m_s", "p_rad_s", "q_rad_s", "r_rad_s", "delta_a_rad", "delta_e_rad", "delta_r_rad")
        rest = [d.get(key, after[6 + i] if i < 6 else 0.0) for i, key in enumerate(keys)]
        try:
            values = np.array(pose + rest, dtype=float)
        except (TypeError, ValueError):
            continue
        if np.isfinite(values).all():
            return values, t
    return None, math.nan


def _read_commands(folder: Path, host_t: np.ndarray, events: list[dict]) -> tuple[np.ndarray, np.ndarray]:
    """Logged normalised aggregate commands [aileron, elevator, rudder] and their host times."""
    schedule, decisions = folder / SCHEDULE_FILE, folder / DECISIONS_FILE
    if schedule.is_file():
        rows = _read_csv(schedule, required=("t_host_s",) + LAB_COMMAND_COLUMNS)
        times = _column(rows, "t_host_s", schedule)
        commands = np.column_stack([_column(rows, name, schedule) for name in LAB_COMMAND_COLUMNS])
        if not np.isfinite(commands).all() or not np.isfinite(times).all():
            raise _Reject("bad_value", f"{schedule.name}: NaN or missing command values")
        order = np.argsort(times, kind="stable")
        return times[order], commands[order]
    if (folder / "metrics" / "posthoc_throw.csv").is_file() or decisions.is_file():
        return _flight_commands(folder, host_t, events)
    raise _Reject("missing_file", f"neither {SCHEDULE_FILE} (calibration launch) nor {DECISIONS_FILE} / {POSTHOC_FILE} (flight test) found")


def _flight_commands(folder: Path, host_t: np.ndarray, events: list[dict]) -> tuple[np.ndarray, np.ndarray]:
    """Flight tests: neutral through the launch handoff, then each decision's command; neutral while tracking is lost."""
    times, commands = [host_t[0]], [np.zeros(3)]
    decisions = folder / DECISIONS_FILE
    if decisions.is_file():
        for index, row in enumerate(_read_csv(decisions, required=("t_host_s", "command_norm"))):
            try:
                command = np.array(json.loads(row["command_norm"]), dtype=float)
                t = float(row["t_host_s"])
            except (ValueError, TypeError):
                raise _Reject("bad_value", f"{decisions.name} row {index + 2}: command_norm is not a JSON list of three numbers") from None
            if command.shape != (3,) or not np.isfinite(command).all() or not math.isfinite(t):
                raise _Reject("bad_value", f"{decisions.name} row {index + 2}: command_norm must hold three finite numbers")
            times.append(t)
            commands.append(command)
    for event in events:
        if event["event"] == "vicon_invalid_neutral_command":
            times.append(event["t_host_s"])
            commands.append(np.zeros(3))
    times = np.array(times)
    order = np.argsort(times, kind="stable")
    return times[order], np.array(commands)[order]


def _session_and_case(folder: Path, identity: dict) -> tuple[str, str]:
    if "session" in identity and "case" in identity:
        return identity["session"], identity["case"]
    parts = folder.resolve().parts
    if folder.name.startswith("throw_") and len(parts) >= 3:  # <case>/<session>/throw_NNN
        return parts[-2], parts[-3]
    if len(parts) >= 4:  # <block>/<session>/<case_id>/vNNN
        return parts[-3], f"{parts[-4]}/{parts[-2]}"
    return "", folder.name


def _termination_reason(folder: Path, events: list[dict], identity: dict) -> str:
    if "termination" in identity:
        return identity["termination"]
    for name in SUMMARY_FILES:
        summary = _read_json(folder / name)
        if summary.get("termination_reason"):
            return str(summary["termination_reason"])
    posthoc = folder / POSTHOC_FILE
    if posthoc.is_file():
        try:
            rows = _read_csv(posthoc, required=("termination_reason",))
            if rows and rows[0]["termination_reason"]:
                return rows[0]["termination_reason"]
        except _Reject:
            pass
    for event in events:
        if "terminate" in event["event"] and isinstance(event["details"].get("reason"), str):
            return event["details"]["reason"]
    return ""


def _outcome(identity: dict, termination: str, last_state: np.ndarray) -> Outcome:
    if "outcome" in identity:
        return Outcome(identity["outcome"])
    return outcome_from_reason(termination) or outcome_from_final_state(last_state)


def _fan_layout(folder: Path, identity: dict) -> tuple[tuple[float, float], ...] | None:
    if "fan_layout" in identity:
        layout = identity["fan_layout"]
        return None if layout is None else tuple((float(x), float(y)) for x, y in layout)
    path = folder / FANS_FILE
    if not path.is_file():
        return None
    try:
        rows = _read_csv(path, required=("fan_subject", "visible", "x_w", "y_w"))
    except _Reject:
        return None
    seen: dict[str, list[tuple[float, float]]] = {}
    for row in rows:
        if row["visible"].strip().lower() == "true":
            try:
                seen.setdefault(row["fan_subject"], []).append((float(row["x_w"]), float(row["y_w"])))
            except ValueError:
                continue
    return tuple(tuple(np.mean(points, axis=0).tolist()) for _, points in sorted(seen.items()))


def _read_events(path: Path) -> list[dict]:
    if not path.is_file():
        return []
    try:
        rows = _read_csv(path, required=("t_host_s", "event"))
    except _Reject:
        return []
    events = []
    for row in rows:
        try:
            t = float(row["t_host_s"])
        except ValueError:
            continue
        try:
            details = json.loads(row.get("details_json") or "{}")
        except json.JSONDecodeError:
            details = {}
        events.append({"t_host_s": t, "event": row["event"], "details": details if isinstance(details, dict) else {}})
    return events


def _read_csv(path: Path, required: Iterable[str]) -> list[dict[str, str]]:
    if not path.is_file():
        raise _Reject("missing_file", f"{path.parent.name}/{path.name} not found")
    with open(path, newline="") as handle:
        reader = csv.DictReader(handle)
        header = reader.fieldnames or []
        missing = [name for name in required if name not in header]
        if missing:
            raise _Reject("missing_column", f"{path.name} lacks column{'s' if len(missing) > 1 else ''} {', '.join(missing)}")
        return list(reader)


def _column(rows: list[dict[str, str]], name: str, path: Path) -> np.ndarray:
    values = np.empty(len(rows))
    for index, row in enumerate(rows):
        cell = (row[name] or "").strip()
        if cell == "":
            values[index] = math.nan
            continue
        try:
            values[index] = float(cell)
        except ValueError:
            raise _Reject("bad_value", f"{path.name} row {index + 2}, column {name}: expected a number, found {cell!r}") from None
    return values


def _read_json(path: Path) -> dict:
    if not path.is_file():
        return {}
    try:
        value = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return {}
    return value if isinstance(value, dict) else {}


def _default_id(folder: Path) -> str:
    parts = folder.resolve().parts
    depth = 3 if folder.name.startswith("throw_") else 4
    return "/".join(parts[-depth:])


# -- writing the lab's CSV layout ------------------------------------------------------------------


def write_throw_folder(record: ThrowRecord, folder: Path | str) -> Path:
    """Write a record in the lab's calibration-folder layout; read_throw_folder reads it back exactly."""
    folder = Path(folder)
    (folder / "metrics").mkdir(parents=True, exist_ok=True)
    (folder / "manifests").mkdir(parents=True, exist_ok=True)
    case_id = record.case.rsplit("/", 1)[-1]
    _write_csv(
        folder / STATE_FILE,
        ("t_host_s", "t_s", "frame_number") + LAB_STATE_COLUMNS,
        ([t, t, int(n), *s] for t, n, s in zip(record.t_s.tolist(), record.frame.tolist(), record.states.tolist())),
    )
    _write_csv(
        folder / SCHEDULE_FILE,
        ("t_host_s", "t_s", "case_id") + LAB_COMMAND_COLUMNS,
        ([t, t, case_id, *c] for t, c in zip(record.command_t_s.tolist(), record.commands.tolist())),
    )
    _write_csv(folder / EVENTS_FILE, ("t_host_s", "event", "details_json"), _events_rows(record))
    summary = {
        "case_id": case_id,
        "termination_reason": record.termination or record.outcome.value,
        "launch_gate_approved": True,
        "state_sample_count": len(record.t_s),
        "packet_count": len(record.command_t_s),
    }
    (folder / SUMMARY_FILES[0]).write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    identity = {
        "id": record.id,
        "session": record.session,
        "case": record.case,
        "outcome": record.outcome.value,
        "termination": record.termination,
        "fan_layout": None if record.fan_layout is None else [list(p) for p in record.fan_layout],
        "launch_source": record.launch_source,  # how the launch state was first obtained
    }
    (folder / IDENTITY_FILE).write_text(json.dumps(identity, indent=2, sort_keys=True) + "\n")
    return folder


def _events_rows(record: ThrowRecord) -> list[list]:
    s = record.launch.tolist()
    launch = {
        "approved": True,
        "reason": "approved_launch_gate",
        "required_consecutive_frames": 2,
        "x_w_m": s[0], "y_w_m": s[1], "z_w_m": s[2],
        "phi_rad": s[3], "theta_rad": s[4], "psi_rad": s[5],
        "phi_deg": math.degrees(s[3]), "theta_deg": math.degrees(s[4]), "psi_deg": math.degrees(s[5]),
        "u_m_s": s[6], "v_m_s": s[7], "w_m_s": s[8], "p_rad_s": s[9], "q_rad_s": s[10], "r_rad_s": s[11],
        "delta_a_rad": s[12], "delta_e_rad": s[13], "delta_r_rad": s[14],
    }
    end = {"reason": record.termination or record.outcome.value}
    return [
        [0.0, "launch_gate_approved_start_calibration_record", json.dumps(launch, sort_keys=True)],
        [record.duration_s, "exit_gate_terminate_calibration_record", json.dumps(end, sort_keys=True)],
    ]


def _write_csv(path: Path, header: tuple[str, ...], rows: Iterable[list]) -> None:
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(header)
        for row in rows:
            writer.writerow([repr(v) if isinstance(v, float) else v for v in row])


# -- MCAP --------------------------------------------------------------------------------------

MCAP_PROFILE = "nausicaa.throws"
RECORD_SPACING_S = 1000.0  # records are laid end to end on the MCAP clock, this far apart


def _schema(title: str, properties: dict) -> bytes:
    return json.dumps({"title": title, "type": "object", "properties": properties}, sort_keys=True).encode()


_NUMBER, _STRING, _INTEGER = {"type": "number"}, {"type": "string"}, {"type": "integer"}
_TIME = {"type": "object", "properties": {"sec": _INTEGER, "nsec": _INTEGER}}
SCHEMAS = {
    "/pose": ("foxglove.PoseInFrame", {
        "timestamp": _TIME, "frame_id": _STRING,
        "pose": {"type": "object", "properties": {
            "position": {"type": "object", "properties": {k: _NUMBER for k in "xyz"}},
            "orientation": {"type": "object", "properties": {k: _NUMBER for k in "xyzw"}},
        }},
    }),
    "/state": ("nausicaa.State", {"record": _STRING, "t_s": _NUMBER, "frame": _INTEGER, **{n: _NUMBER for n in STATE_NAMES}}),
    "/command": ("nausicaa.Command", {"record": _STRING, "t_s": _NUMBER, **{n: _NUMBER for n in COMMAND_NAMES}}),
    "/event": ("nausicaa.Event", {"record": _STRING, "t_s": _NUMBER, "event": _STRING, "details": _STRING}),
}


def write_mcap(records: list[ThrowRecord], path: Path | str) -> Path:
    """All records in one MCAP file; read_mcap reads them back exactly. Deterministic bytes for equal input."""
    from mcap.writer import Writer

    path = Path(path)
    with open(path, "wb") as handle:
        writer = Writer(handle)
        writer.start(profile=MCAP_PROFILE, library="nausicaa")
        channels = {}
        for topic, (title, properties) in SCHEMAS.items():
            schema = writer.register_schema(name=title, encoding="jsonschema", data=_schema(title, properties))
            channels[topic] = writer.register_channel(topic=topic, message_encoding="json", schema_id=schema)
        for index, record in enumerate(records):
            offset = index * RECORD_SPACING_S + RECORD_SPACING_S / 2
            for topic, t, message in _messages(record, offset):
                log_ns = int(round((offset + t) * 1e9))
                writer.add_message(channels[topic], log_time=log_ns, publish_time=log_ns,
                                   data=json.dumps(message, sort_keys=True, allow_nan=False).encode())
        writer.finish()
    return path


def _messages(record: ThrowRecord, offset_s: float):
    header = {
        "id": record.id, "session": record.session, "case": record.case, "outcome": record.outcome.value,
        "termination": record.termination, "launch_source": record.launch_source,
        "fan_layout": None if record.fan_layout is None else [list(p) for p in record.fan_layout],
        "launch": record.launch.tolist(),
    }
    start = min(float(record.t_s[0]), float(record.command_t_s[0]) if len(record.command_t_s) else math.inf)
    yield "/event", start, {"record": record.id, "t_s": start, "event": "record", "details": json.dumps(header, sort_keys=True)}
    for t, n, s in zip(record.t_s.tolist(), record.frame.tolist(), record.states.tolist()):
        yield "/state", t, {"record": record.id, "t_s": t, "frame": int(n), **dict(zip(STATE_NAMES, s))}
        yield "/pose", t, _pose_message(offset_s + t, s)
    for t, c in zip(record.command_t_s.tolist(), record.commands.tolist()):
        yield "/command", t, {"record": record.id, "t_s": t, **dict(zip(COMMAND_NAMES, c))}
    yield "/event", 0.0, {"record": record.id, "t_s": 0.0, "event": "launch_gate", "details": json.dumps({"state": record.launch.tolist()})}
    yield "/event", record.duration_s, {"record": record.id, "t_s": record.duration_s, "event": "termination",
                                         "details": json.dumps({"outcome": record.outcome.value, "reason": record.termination})}


def _pose_message(t: float, state: list[float]) -> dict:
    """Foxglove pose in the arena frame (z up); t on the MCAP clock."""
    phi, theta, psi = state[3:6]
    w, x, y, z = _quaternion_z_up(phi, theta, psi)
    seconds = math.floor(t)
    return {
        "timestamp": {"sec": int(seconds), "nsec": int(round((t - seconds) * 1e9)) % 1_000_000_000},
        "frame_id": "arena",
        "pose": {"position": {"x": state[0], "y": state[1], "z": state[2]}, "orientation": {"x": x, "y": y, "z": z, "w": w}},
    }


def _quaternion_z_up(phi: float, theta: float, psi: float) -> tuple[float, float, float, float]:
    # Positions map as D_z C_wb (eq. 6.5); R = D_z C_wb D_z is the proper rotation taking the body's
    # (forward, starboard, up) axes to the arena's (x, y, z up): nose and top of the glider point right.
    cf, sf, ct, st, cp, sp = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta), math.cos(psi), math.sin(psi)
    c = np.array([
        [ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
        [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
        [-st, sf * ct, cf * ct],
    ])
    d_z = np.diag([1.0, 1.0, -1.0])
    r = d_z @ c @ d_z
    w = math.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2.0
    if w > 1e-6:
        return w, (r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w), (r[1, 0] - r[0, 1]) / (4 * w)
    # Near a half turn: take the largest diagonal element's axis.
    i = int(np.argmax(np.diag(r)))
    j, k = (i + 1) % 3, (i + 2) % 3
    q = np.zeros(4)
    q[i + 1] = math.sqrt(max(0.0, 1.0 + r[i, i] - r[j, j] - r[k, k])) / 2.0
    q[0] = (r[k, j] - r[j, k]) / (4 * q[i + 1])
    q[j + 1] = (r[j, i] + r[i, j]) / (4 * q[i + 1])
    q[k + 1] = (r[k, i] + r[i, k]) / (4 * q[i + 1])
    return tuple(q.tolist())


def read_mcap(path: Path | str) -> list[ThrowRecord]:
    """The records of an MCAP file written by write_mcap (or any file with the same channels)."""
    from mcap.reader import make_reader

    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: MCAP file not found")
    parts: dict[str, dict] = {}
    try:
        with open(path, "rb") as handle:
            for _, channel, message in make_reader(handle).iter_messages(topics=["/state", "/command", "/event"]):
                payload = json.loads(message.data)
                entry = parts.setdefault(payload["record"], {"states": [], "commands": [], "header": None})
                if channel.topic == "/state":
                    entry["states"].append(payload)
                elif channel.topic == "/command":
                    entry["commands"].append(payload)
                elif payload["event"] == "record":
                    entry["header"] = json.loads(payload["details"])
    except (OSError, ValueError, KeyError) as exc:
        raise InputError(f"{path}: not a readable throw MCAP file ({exc})") from None
    records = []
    for record_id, entry in parts.items():
        if entry["header"] is None:
            raise InputError(f"{path}: record {record_id!r} has no 'record' event on /event; expected one per record")
        records.append(_record_from_messages(entry))
    return records


def _record_from_messages(entry: dict) -> ThrowRecord:
    header, states, commands = entry["header"], entry["states"], entry["commands"]
    layout = header["fan_layout"]
    return ThrowRecord(
        id=header["id"],
        session=header["session"],
        case=header["case"],
        t_s=np.array([m["t_s"] for m in states], dtype=float),
        frame=np.array([m["frame"] for m in states], dtype=np.int64),
        states=np.array([[m[n] for n in STATE_NAMES] for m in states], dtype=float).reshape(-1, len(STATE_NAMES)),
        launch=np.array(header["launch"], dtype=float),
        command_t_s=np.array([m["t_s"] for m in commands], dtype=float),
        commands=np.array([[m[n] for n in COMMAND_NAMES] for m in commands], dtype=float).reshape(-1, 3),
        outcome=Outcome(header["outcome"]),
        termination=header["termination"],
        fan_layout=None if layout is None else tuple((float(x), float(y)) for x, y in layout),
        launch_source=header["launch_source"],
    )
