"""The 4.0 m/s turn check (Table E.15): turn footprint against the arena and the roll entry.

Turn: at the commanded bank the glider keeps lift equal to its weight, so its lateral
acceleration is g sin(phi) and its radius V^2 / (g sin phi); it must fit in half the arena
width less the wall clearance and its own semispan.

Roll entry: the aileron ramps at the usable servo rate (rate utilisation x servo rate) to its
deflection limit; roll rate follows the first-order roll mode with time constant (5.4) at the
turn speed towards p_ss = -(Cl_da / Cl_p) (2 V / b) delta_a. The bank reached after the entry
time is compared with the commanded bank. Both are reported; the thesis' own selected design
misses the lateral-acceleration target (Table E.15, margin -1.252 m/s^2), so neither is a
feasibility constraint of the sizing problem.
"""

from __future__ import annotations

import math

import numpy

from nausicaa.design.params import SizingParams
from nausicaa.design.schema import TurnRecord


def roll_entry_bank(p_ss: float, tau: float, ramp_time: float, entry_time: float, steps: int = 2000) -> float:
    """Bank angle (rad) after entry_time: aileron ramp (held per step), first-order roll mode integrated exactly."""
    dt = entry_time / steps
    decay = math.exp(-dt / tau)
    p = phi = 0.0
    for k in range(steps):
        command = p_ss * min(1.0, (k + 0.5) * dt / ramp_time) if ramp_time > 0 else p_ss
        phi += command * dt + (p - command) * tau * (1 - decay)
        p = command + (p - command) * decay
    return phi


def turn_check(outputs: dict[str, float], aileron_effectiveness: float, geometry_span: float, span_projected: float, wing_area: float, params: SizingParams) -> TurnRecord:
    mission, onboard = params.mission, params.onboard
    g, v = mission.gravity_mps2, mission.turn_speed_mps
    bank = math.radians(mission.bank_deg)
    rho = 2 * outputs["dynamic_pressure_Pa"] / mission.speed_mps**2
    q_turn = 0.5 * rho * v**2
    allowed = mission.arena_width_m / 2 - mission.wall_clearance_m - span_projected / 2
    lateral = g * math.sin(bank)
    radius = v**2 / lateral
    required = v**2 / allowed
    tau_turn = outputs["roll_time_s"] * mission.speed_mps / v  # (5.4) scales as 1/V at fixed derivatives
    deflection = math.radians(onboard.deflection_limit_deg)
    p_ss = -(aileron_effectiveness / outputs["Clp"]) * (2 * v / geometry_span) * deflection
    ramp = onboard.deflection_limit_deg / (params.robustness.rate_utilisation * onboard.servo_rate_dps)
    phi = roll_entry_bank(abs(p_ss), tau_turn, ramp, mission.bank_entry_s)
    return TurnRecord(
        turn_lift_coefficient=outputs["weight_N"] / (q_turn * wing_area),
        allowed_radius_m=allowed,
        radius_m=radius,
        footprint_m=radius + span_projected / 2 + mission.wall_clearance_m,
        required_lateral_acceleration_mps2=required,
        lateral_acceleration_mps2=lateral,
        lateral_acceleration_margin_mps2=lateral - required,
        steady_roll_rate_radps=abs(p_ss),
        roll_time_constant_s=tau_turn,
        bank_after_entry_deg=float(numpy.degrees(phi)),
        bank_target_deg=mission.bank_deg,
    )
