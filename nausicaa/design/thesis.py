"""The thesis' selected design (Tables 5.1, 5.2, E.11–E.16) and the side-by-side comparison.

The reference numbers are facts quoted from the thesis; ``compare`` puts ours beside them with
the relative difference, the issue's acceptance check where there is one (geometry and sink
within 5%, every stability derivative with the thesis' sign) and, where a figure is off, the
modelling assumption that explains it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from nausicaa.design.analysis import DesignReport

# (table, quantity, symbol, unit, thesis value, check) with check in {"5%", "sign", ""}.
REFERENCE: tuple[tuple[str, str, str, str, float, str], ...] = (
    ("5.1", "Projected wing span", "b_y", "m", 0.750, "5%"),
    ("E.11", "Wing span", "b", "m", 0.7616, ""),
    ("E.11", "Wing chord", "c", "m", 0.1646, "5%"),
    ("E.11", "Wing area", "S", "m2", 0.1254, ""),
    ("E.11", "Wing aspect ratio", "AR", "-", 4.626, ""),
    ("E.11", "Tail moment arm", "l_t", "m", 0.4000, "5%"),
    ("5.1", "Boom length", "l_b", "m", 0.564, ""),
    ("E.11", "Horizontal tail span", "b_H", "m", 0.3656, "5%"),
    ("E.11", "Vertical tail height", "h_V", "m", 0.1188, "5%"),
    ("E.11", "Aircraft mass", "m", "g", 117.5, ""),
    ("E.11", "Longitudinal CG", "x_CG", "m", 0.1137, ""),
    ("E.11", "Vertical CG", "z_CG", "m", 0.0158, ""),
    ("E.12", "Trim angle of attack", "alpha_trim", "deg", 3.808, ""),
    ("E.12", "Trim elevator deflection", "delta_e,trim", "deg", -0.114, ""),
    ("E.12", "Sink speed", "V_sink", "m/s", 0.6703, "5%"),
    ("E.12", "Glide ratio", "L/D", "-", 9.697, ""),
    ("E.12", "Wing loading", "W/S", "N/m2", 9.195, ""),
    ("E.12", "Wing Reynolds number", "Re_c", "-", 7.33e4, ""),
    ("E.12", "Static margin", "SM", "MAC", 0.100, ""),
    ("E.12", "Horizontal tail volume", "V_H", "-", 0.647, ""),
    ("E.12", "Vertical tail volume", "V_V", "-", 0.030, ""),
    ("E.12", "Lift coefficient", "C_L", "-", 0.355, ""),
    ("E.12", "Drag coefficient", "C_D", "-", 0.0366, ""),
    ("E.13", "Wing and tail surfaces", "m_surfaces", "g", 29.68, ""),
    ("E.13", "Spar, tape, and slot", "m_spar", "g", 9.70, ""),
    ("E.13", "Mounts and joiners", "m_mounts", "g", 18.22, ""),
    ("E.13", "Boom and tail hardware", "m_boom", "g", 10.24, ""),
    ("E.13", "Avionics and servos", "m_avionics", "g", 40.99, ""),
    ("E.13", "Glue allowance", "m_glue", "g", 8.71, ""),
    ("E.14", "Total objective", "J", "-", 2.166, ""),
    ("E.14", "Sink speed term", "J_sink", "-", 0.670, ""),
    ("E.14", "Mass term", "J_m", "-", 0.0552, ""),
    ("E.14", "Trim effort term", "J_trim", "-", 1.72e-6, ""),
    ("E.14", "Wing deflection term", "J_dW", "-", 1.311, ""),
    ("E.14", "Horizontal tail deflection term", "J_dH", "-", 0.117, ""),
    ("E.14", "Roll time constant term", "J_tau", "-", 0.0126, ""),
    ("E.15", "Turn lift coefficient", "C_L,turn", "-", 0.355, ""),
    ("E.15", "Allowable turn radius", "R_allow", "m", 1.825, ""),
    ("E.15", "Predicted turn radius", "R_ach", "m", 2.129, ""),
    ("E.15", "Predicted turn footprint", "d_turn", "m", 2.704, ""),
    ("E.15", "Required lateral acceleration", "a_y,req", "m/s2", 8.767, ""),
    ("E.15", "Predicted lateral acceleration", "a_y,ach", "m/s2", 7.515, ""),
    ("E.15", "Lateral acceleration margin", "Delta a_y", "m/s2", -1.252, ""),
    ("E.15", "Steady roll rate", "p_ss", "rad/s", 5.240, ""),
    ("E.15", "Roll time constant", "tau_p", "s", 0.0229, ""),
    ("E.15", "Bank angle in 0.2 s", "phi(t_p)", "deg", 25.60, ""),
    ("E.16", "Wing deflection ratio", "dW/dW,max", "-", 0.272, ""),
    ("E.16", "Horizontal tail deflection ratio", "dH/dH,max", "-", 0.140, ""),
    ("E.16", "Maximum servo torque utilisation", "u_s", "-", 0.00481, ""),
    ("E.16", "Lift curve slope", "C_La", "1/rad", 5.648, "sign"),
    ("E.16", "Pitch stability", "C_ma", "1/rad", -0.565, "sign"),
    ("E.16", "Dihedral effect", "C_lb", "1/rad", -0.199, "sign"),
    ("E.16", "Directional stability", "C_nb", "1/rad", 0.0257, "sign"),
    ("E.16", "Roll damping", "C_lp", "-", -0.779, "sign"),
    ("E.16", "Pitch damping", "C_mq", "-", -11.47, "sign"),
    ("E.16", "Aileron effectiveness", "C_lda", "1/rad", -0.827, "sign"),
    ("5.1", "Worst sink rate (mean of worst 20%)", "V_sink,tail", "m/s", 0.852, ""),
    ("Fig. 5.1", "Feasible fraction of scenarios", "feasible", "-", 1.0, ""),
)

# Table 5.2: normalised sensitivity of (V_sink, m, tau_roll, SM) to each geometry increase.
SENSITIVITIES: dict[str, dict[str, float]] = {
    "span_projected_m": {"sink_mps": -0.535, "mass_kg": 0.305, "roll_time_s": -1.334, "static_margin": -8.377},
    "chord_m": {"sink_mps": 0.001, "mass_kg": 0.231, "roll_time_s": -0.417, "static_margin": -6.723},
    "tail_arm_m": {"sink_mps": 0.017, "mass_kg": 0.048, "roll_time_s": 0.113, "static_margin": 3.177},
    "htail_span_m": {"sink_mps": 0.046, "mass_kg": 0.093, "roll_time_s": -0.189, "static_margin": 8.608},
    "vtail_height_m": {"sink_mps": 0.038, "mass_kg": 0.019, "roll_time_s": 0.001, "static_margin": -0.621},
}

# The decision-vector geometry names and their symbols in REFERENCE.
GEOMETRY_SYMBOLS = {"span_projected_m": "b_y", "chord_m": "c", "tail_arm_m": "l_t", "htail_span_m": "b_H", "vtail_height_m": "h_V"}


def thesis_geometry(variable: str) -> float:
    """The thesis' selected value of one geometry variable (Table 5.1 / E.11)."""
    return next(row[4] for row in REFERENCE if row[2] == GEOMETRY_SYMBOLS[variable])


# Why a figure can differ from the thesis: shown beside a row that is off by more than 5%
# or fails its check. Each names the modelling assumption responsible.
NOTES: dict[str, str] = {
    "c": "The objective is flat in chord (see the objective profile): c* is set by small slope differences between "
    "models: the onboard-item stations (ours: the manufactured glider's, Tables E.23-E.24, shifted to the Table E.11 "
    "CG; the thesis' are not published), the roll-inertia model and the tape layout.",
    "S": "Follows the chord (S = b c).",
    "AR": "Follows the chord (AR = b / c).",
    "x_CG": "Calibrated, not predicted: the body-item stations are shifted so the mass model puts the CG of the "
    "Table 5.1 geometry at 0.1137 m; at our own optimum the CG moves with the geometry.",
    "z_CG": "Item heights are the manufactured glider's (Tables E.23-E.25) and the wing root sits on the spar "
    "station 26 mm above the boom; the thesis' sizing-model heights are not published.",
    "V_H": "V_H = S_H l_t / (S c) grows as the chord shrinks.",
    "Re_c": "Follows the chord.",
    "m_surfaces": "Follows the chord (wing foam is 33 kg/m3 x 6 mm x S).",
    "m_spar": "We tape both faces of the wing along the spar, both faces of the tail plane and both sides of the fin "
    "(the strips that give the surfaces their bending stiffness), with no separate hinge strips.",
    "m_boom": "Table E.10 lists 60 g of onboard items; the thesis' total implies about 2 g more before glue. We book "
    "it as two 1 g tail linkages in this group; the thesis' split of the fixed items between groups is not published.",
    "m_avionics": "See the boom group: the thesis' split of the fixed items between groups is not published.",
    "J_trim": "A near-zero term: its relative difference is meaningless.",
    "delta_e,trim": "A near-zero trim: its relative difference is meaningless.",
    "J_tau": "Our roll inertia is lower (component model, no wingtip items), see tau_p.",
    "tau_p": "Our I_xx comes from the component model (about 2.1e-3 kg m2 against the 2.5e-3 implied by Table E.15); "
    "eq. (5.4) with the projected span as the thesis writes it.",
    "C_L,turn": "We report W / (q S) at 4.0 m/s (lift equal to weight in the turn, which is what gives the table's "
    "7.515 m/s2); the thesis' 0.355 is its cruise C_L.",
    "p_ss": "Our aileron effectiveness (AeroBuildup with NeuralFoil flap model, 30% chord, 30-85% semispan) is lower "
    "than the thesis' -0.827; p_ss = -(Cl_da / Cl_p)(2V/b) delta_max at the full 30 deg.",
    "C_lda": "AeroBuildup's NeuralFoil control-surface model for a 30%-chord plain flap on NACA 0002; the thesis' "
    "AeroSandbox/NeuralFoil version is not recorded.",
    "phi(t_p)": "Our roll entry ramps the aileron at 0.8 x 400 deg/s into a first-order roll mode; the thesis' "
    "entry model is not published.",
    "dH/dH,max": "The tail's design load is the wing's pressure W/S over the tail chord (our assumption; the thesis "
    "does not state the tail load).",
    "u_s": "Thin-aerofoil hinge moments (conservative, no viscous relief) at the trim deflections and angle of attack.",
    "C_nb": "AeroBuildup has no wing-fin or boom-fin interference; the fin area follows V_V at its lower bound.",
    "C_mq": "C_mq scales as V_H l_t / c, and both factors grow as our chord is smaller.",
    "V_sink,tail": "Our gust is a quasi-steady angle-of-attack change that leaves the air-relative sink alone, so the "
    "tail sink comes from the drag and mass scales only; the thesis' gust and trim-time model (Table E.6) is not "
    "published.",
    "feasible": "Scenario feasibility uses flight limits (nausicaa/design/scenarios.py), not the thesis' "
    "unpublished rule.",
    "SM": "Follows the optimum: the static-margin interval [0.05, 0.10] is a constraint, active at its upper end.",
}


@dataclass(frozen=True)
class ComparisonRow:
    table: str
    quantity: str
    symbol: str
    unit: str
    thesis: float
    ours: float
    relative_difference: float
    check: str
    passes: bool | None
    note: str


def relative_difference(ours: float, thesis: float) -> float:
    return (ours - thesis) / abs(thesis) if thesis != 0 else math.nan


def our_values(report: DesignReport, tail_sink: float, feasible_fraction: float) -> dict[str, float]:
    o, g, m, t = report.outputs, report.geometry, report.mass, report.turn
    groups = {group.group: group.mass_g for group in m.groups}
    return {
        "b_y": g.span_projected_m, "b": g.span_m, "c": g.chord_m, "S": g.wing_area_m2, "AR": g.aspect_ratio,
        "l_t": g.tail_arm_m, "l_b": g.boom_length_m, "b_H": g.htail_span_m, "h_V": g.vtail_height_m,
        "m": m.mass_g, "x_CG": m.x_cg_m, "z_CG": m.z_cg_m,
        "alpha_trim": report.trim.alpha_deg, "delta_e,trim": report.trim.elevator_deg, "V_sink": o["sink_mps"],
        "L/D": o["LD"], "W/S": o["wing_loading_Nm2"], "Re_c": o["reynolds"], "SM": o["static_margin"],
        "V_H": o["htail_volume"], "V_V": o["vtail_volume"], "C_L": o["CL"], "C_D": o["CD"],
        "m_surfaces": groups["Wing and tail surfaces"], "m_spar": groups["Spar, tape, and slot"],
        "m_mounts": groups["Mounts and joiners"], "m_boom": groups["Boom and tail hardware"],
        "m_avionics": groups["Avionics and servos"], "m_glue": groups["Glue allowance"],
        "J": o["J"], "J_sink": o["J_sink"], "J_m": o["J_mass"], "J_trim": o["J_trim"], "J_dW": o["J_wing"],
        "J_dH": o["J_htail"], "J_tau": o["J_roll"],
        "C_L,turn": t.turn_lift_coefficient, "R_allow": t.allowed_radius_m, "R_ach": t.radius_m,
        "d_turn": t.footprint_m, "a_y,req": t.required_lateral_acceleration_mps2,
        "a_y,ach": t.lateral_acceleration_mps2, "Delta a_y": t.lateral_acceleration_margin_mps2,
        "p_ss": t.steady_roll_rate_radps, "tau_p": o["roll_time_s"], "phi(t_p)": t.bank_after_entry_deg,
        "dW/dW,max": report.structure.wing_deflection_ratio, "dH/dH,max": report.structure.htail_deflection_ratio,
        "u_s": o["servo_utilisation"],
        "C_La": report.stability.CLa, "C_ma": report.stability.Cma, "C_lb": report.stability.Clb,
        "C_nb": report.stability.Cnb, "C_lp": report.stability.Clp, "C_mq": report.stability.Cmq,
        "C_lda": report.stability.Clda,
        "V_sink,tail": tail_sink, "feasible": feasible_fraction,
    }


def compare(report: DesignReport, tail_sink: float, feasible_fraction: float, notes: dict[str, str] | None = None) -> list[ComparisonRow]:
    """Ours beside the thesis, row by row. ``notes`` are this run's computed notes, shown on their
    rows always; a standing NOTES entry is added where the figure is off."""
    ours = our_values(report, tail_sink, feasible_fraction)
    notes = notes or {}
    rows = []
    for table, quantity, symbol, unit, thesis, check in REFERENCE:
        value = ours[symbol]
        rel = relative_difference(value, thesis)
        if check == "5%":
            passes = abs(rel) <= 0.05
        elif check == "sign":
            passes = math.copysign(1.0, value) == math.copysign(1.0, thesis) and value != 0
        else:
            passes = None
        off = passes is False or (math.isfinite(rel) and abs(rel) > 0.05)
        standing = NOTES.get(symbol, "") if off or symbol == "x_CG" else ""
        note = " ".join(n for n in (notes.get(symbol, ""), standing) if n)
        rows.append(ComparisonRow(table, quantity, symbol, unit, thesis, value, rel, check, passes, note))
    return rows
