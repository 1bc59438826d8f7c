"""System-identification launches in the virtual arena (thesis 6.2.3, App. F.1.2).

The lab's calibration campaign, re-enacted: blocks of hand launches through the
launch gate with neutral commands (``n30``) or a sustained pulse on one surface
(``pa30``, ``pe30``, ``pr30``: aileron, elevator, rudder), the launch state drawn
inside X_launch with the spread of the thesis' own launches. The truth glider
flies each one in the batched simulator of nausicaa.dynamics, under the truth
command-chain timing, through the truth air; the virtual Vicon observes it and
the lab's processing turns the poses into the record, exactly as a real throw
folder would hold it. Seeded and reproducible.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from nausicaa.arena.geometry import LAUNCH_GATE, LAUNCH_PLANE_X, Outcome
from nausicaa.dynamics.controllers import CommandSchedule
from nausicaa.dynamics.plant import PlantParams
from nausicaa.dynamics.rollout import RolloutResult, rollout
from nausicaa.dynamics.state import STATE_NAMES
from nausicaa.dynamics.wind import StillAir
from nausicaa.flight.records import Rejection, ThrowRecord, launch_gate_crossing
from nausicaa.twin.airframe import thesis_glider
from nausicaa.twin.fans import FanField, FanFieldParams, preset_fans
from nausicaa.twin.glider import SessionClock, SumOfFields, TruthGlider
from nausicaa.twin.instruments import CommandChain, Vicon, nominal_surface_estimate

AXIS_INDEX = {"aileron": 0, "elevator": 1, "rudder": 2}
# How the lab logged the end of a throw (runtime_events / summaries).
TERMINATION = {
    Outcome.EXIT: "exit_gate_front_wall",
    Outcome.FLOOR: "exit_gate_floor",
    Outcome.CEILING: "exit_gate_ceiling",
    Outcome.WALL: "exit_gate_side_wall",
    Outcome.NUMERICAL_FAILURE: "numerical_failure",
    Outcome.IN_FLIGHT: "horizon",
}


class Frozen(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class LaunchSpread(Frozen):
    """Hand-launch variation at the launch plane: a normal per state, truncated to X_launch.

    Defaults: mean and standard deviation of the thesis' accepted calibration
    launches (23 real throws read by nausicaa.flight.records).
    """

    mean: dict[str, float] = {"y": 2.11, "z": 1.46, "phi": 0.086, "theta": -0.026, "psi": -0.083,
                              "u": 5.17, "v": 0.88, "w": 0.29, "p": 0.007, "q": 0.28, "r": -0.31}
    std: dict[str, float] = {"y": 0.053, "z": 0.082, "phi": 0.073, "theta": 0.07, "psi": 0.079,
                             "u": 0.61, "v": 0.32, "w": 0.32, "p": 0.34, "q": 0.29, "r": 0.31}

    @model_validator(mode="after")
    def _names_are_states(self) -> "LaunchSpread":
        allowed = set(STATE_NAMES[1:12])
        for field in ("mean", "std"):
            unknown = sorted(set(getattr(self, field)) - allowed)
            if unknown:
                raise ValueError(f"{field}: {unknown[0]!r} is not a launch state; expected some of {', '.join(sorted(allowed))}")
        if any(value < 0 for value in self.std.values()):
            raise ValueError("std: standard deviations cannot be negative")
        return self

    def sample(self, n: int, rng: np.random.Generator, max_tries: int = 10_000) -> np.ndarray:
        """(n, 15) launch states at x = 1.3 m, surfaces neutral, every one inside the gate."""
        mean = np.array([self.mean.get(name, 0.0) for name in STATE_NAMES])
        std = np.array([self.std.get(name, 0.0) for name in STATE_NAMES])
        mean[0], std[0], std[12:] = LAUNCH_PLANE_X, 0.0, 0.0
        out = np.empty((n, 15))
        for k in range(n):
            for _ in range(max_tries):
                state = mean + std * rng.standard_normal(15)
                if LAUNCH_GATE.contains(state):
                    out[k] = state
                    break
            else:
                raise ValueError(f"no launch inside X_launch after {max_tries} draws: is the launch spread inside the gate?")
        return out


class ThrowBlock(Frozen):
    """A block of launches: neutral, or a sustained step on one surface (the lab's n30 / pa30 / pe30 / pr30)."""

    axis: Literal["neutral", "aileron", "elevator", "rudder"] = "neutral"
    amplitudes: tuple[float, ...] = Field((0.0,), min_length=1, description="normalised commands, cycled over the block")
    throws: int = Field(30, ge=0)
    pulse_start_s: float = Field(0.16, ge=0.0, description="the step starts this long after the launch (lab: 0.15-0.21 s)")

    @model_validator(mode="after")
    def _amplitudes_fit(self) -> "ThrowBlock":
        if any(abs(a) > 1.0 for a in self.amplitudes):
            raise ValueError(f"amplitudes must lie in [-1, 1]; found {self.amplitudes}")
        if self.axis == "neutral" and any(self.amplitudes):
            raise ValueError("a neutral block takes amplitudes (0.0,)")
        return self

    def case_id(self, amplitude: float) -> str:
        if self.axis == "neutral":
            return "c0_neu"
        return f"c1_{self.axis[0]}_{'p' if amplitude > 0 else 'n'}{round(abs(amplitude) * 10):02d}"

    def command(self, amplitude: float) -> np.ndarray:
        command = np.zeros(3)
        if self.axis != "neutral":
            command[AXIS_INDEX[self.axis]] = amplitude
        return command


def thesis_blocks() -> dict[str, ThrowBlock]:
    return {
        "n30": ThrowBlock(axis="neutral", throws=30),
        "pa30": ThrowBlock(axis="aileron", amplitudes=(-0.8, -0.4, -0.2, 0.2, 0.4, 0.8), throws=30),
        "pe30": ThrowBlock(axis="elevator", amplitudes=(-0.4, -0.2, 0.2, 0.4), throws=30),
        "pr30": ThrowBlock(axis="rudder", amplitudes=(-0.6, -0.4, 0.4, 0.6), throws=30),
    }


class ThrowCampaign(Frozen):
    """Everything that defines a set of twin launches."""

    blocks: dict[str, ThrowBlock] = Field(default_factory=thesis_blocks)
    throws_per_session: int = Field(10, ge=1)
    duration_s: float = Field(3.0, gt=0.0, le=20.0, description="horizon; throws end earlier at a face of X_safe")
    fans: Literal["none", "single", "four"] = "none"
    seconds_between_throws: float = Field(60.0, gt=0.0, description="session time from one launch to the next")
    glider: TruthGlider = TruthGlider()
    vicon: Vicon = Vicon()
    chain: CommandChain = CommandChain()
    launch: LaunchSpread = LaunchSpread()

    @classmethod
    def exact(cls, **changes) -> "ThrowCampaign":
        """The plant itself observed perfectly: no truth effect, ideal instruments (each may be overridden)."""
        exact = {"glider": TruthGlider.exact(), "vicon": Vicon.ideal(), "chain": CommandChain.ideal()}
        return cls(**{**exact, **changes})


@dataclass(frozen=True)
class PlannedThrow:
    id: str
    session: str
    case: str
    command: np.ndarray
    pulse_start_s: float


def plan(campaign: ThrowCampaign) -> list[PlannedThrow]:
    """The launches in order: ids, sessions and cases as the lab would have named them."""
    planned = []
    for block_name, block in campaign.blocks.items():
        versions: dict[tuple[str, str], int] = {}
        for k in range(block.throws):
            amplitude = block.amplitudes[k % len(block.amplitudes)]
            session = f"twin_{block_name}_s{k // campaign.throws_per_session:02d}"
            case_id = block.case_id(amplitude)
            version = versions[(session, case_id)] = versions.get((session, case_id), 0) + 1
            planned.append(PlannedThrow(
                id=f"twin/{block_name}/{session}/{case_id}/v{version:03d}",
                session=session,
                case=f"{block_name}/{case_id}",
                command=block.command(amplitude),
                pulse_start_s=block.pulse_start_s,
            ))
    return planned


def fly_campaign(campaign: ThrowCampaign, seed: int = 0, base: PlantParams | None = None,
                 fan_field_params: FanFieldParams | None = None) -> list[ThrowRecord | Rejection]:
    """Fly every planned launch in one batch and observe it; a launch the Vicon sees outside the gate is a Rejection."""
    throws = plan(campaign)
    if not throws:
        return []
    base = base or thesis_glider()
    truth = campaign.glider.plant(base)
    x0 = campaign.launch.sample(len(throws), np.random.default_rng([seed, 1]))
    times = np.array([0.0, throws[0].pulse_start_s])
    commands = np.stack([np.stack([np.zeros(3), t.command]) for t in throws])
    pulse_times = np.array([[0.0, t.pulse_start_s] for t in throws])
    controller = CommandSchedule(pulse_times if len({t.pulse_start_s for t in throws}) > 1 else times, commands)
    wind, layout = _truth_air(campaign, len(throws), seed, fan_field_params)
    result = rollout(truth, x0, controller, wind, duration=campaign.duration_s, timing=campaign.chain.timing(truth),
                     record_every=1, seed=seed)
    return [
        _observe(campaign, base, result, n, planned, layout, np.random.default_rng([seed, 2, n]))
        for n, planned in enumerate(throws)
    ]


def _truth_air(campaign: ThrowCampaign, n: int, seed: int, fan_field_params: FanFieldParams | None):
    fans = preset_fans(campaign.fans)
    layout = tuple((f.x_m, f.y_m) for f in fans) if campaign.fans != "none" else ()
    field = None
    if fans:
        params = (fan_field_params or FanFieldParams()).model_copy(update={"fans": fans, "seed": seed})
        field = FanField(params)
    gusts = campaign.glider.gusts(seed)
    if field is None and gusts is None:
        return StillAir(), layout
    starts = campaign.seconds_between_throws * np.arange(n)
    return SessionClock(SumOfFields(field, gusts), starts), layout


def _observe(campaign: ThrowCampaign, base: PlantParams, result: RolloutResult, n: int, planned: PlannedThrow,
             layout, rng: np.random.Generator) -> ThrowRecord | Rejection:
    t, states = _trajectory(result, n)
    issued = np.isfinite(result.commands[n, :, 0])
    command_t, commands = result.t_command[issued], result.commands[n, issued]
    estimate = nominal_surface_estimate(base, command_t, commands)
    seen = campaign.vicon.observe(t, states, float(result.t_end[n]), estimate, rng, first_frame=1_000_000 + 10_000 * n)
    crossing = launch_gate_crossing(seen.host_t, seen.states)
    if isinstance(crossing, tuple):
        kind, reason = crossing
        return Rejection(source=planned.id, kind=kind, reason=reason, id=planned.id)
    outcome = Outcome(str(result.outcome[n]))
    return ThrowRecord(
        id=planned.id, session=planned.session, case=planned.case,
        t_s=seen.host_t - crossing.t_s, frame=seen.frame, states=seen.states, launch=crossing.state,
        command_t_s=command_t - crossing.t_s, commands=commands,
        outcome=outcome, termination=TERMINATION.get(outcome, outcome.value),
        fan_layout=layout, launch_source=crossing.source,
    )


def _trajectory(result: RolloutResult, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Recorded states up to the end of rollout n, with the state at the interpolated end appended."""
    live = np.isfinite(result.states[n, :, 0])
    t, states = result.t[live], result.states[n, live]
    t_end = float(result.t_end[n])
    if t_end > t[-1] + 1e-9:
        t = np.append(t, t_end)
        states = np.vstack([states, result.final_state[n]])
    return t, states
