"""The schema of design.json: the selected design and how it was chosen."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class _Record(BaseModel):
    model_config = ConfigDict(extra="forbid")


class GeometryRecord(_Record):
    span_projected_m: float
    span_m: float
    chord_m: float
    wing_area_m2: float
    aspect_ratio: float
    dihedral_deg: float
    tail_arm_m: float
    boom_length_m: float
    htail_span_m: float
    htail_chord_m: float
    htail_area_m2: float
    vtail_height_m: float
    vtail_chord_m: float
    vtail_area_m2: float


class MassGroup(_Record):
    group: str
    mass_g: float
    share: float


class MassRecord(_Record):
    mass_g: float
    x_cg_m: float
    z_cg_m: float
    x_cg_mac: float
    Ixx_kgm2: float
    Iyy_kgm2: float
    Izz_kgm2: float
    Ixz_kgm2: float
    groups: list[MassGroup]


class TrimRecord(_Record):
    speed_mps: float
    alpha_deg: float
    aileron_deg: float
    elevator_deg: float
    rudder_deg: float
    CL: float
    CD: float
    LD: float
    sink_mps: float
    wing_loading_Nm2: float
    reynolds: float
    static_margin: float
    x_np_m: float
    htail_volume: float
    vtail_volume: float


class StabilityRecord(_Record):
    """Body-axis derivatives about the CG, AeroSandbox conventions (per rad; rates non-dimensional)."""

    CLa: float
    Cma: float
    CYb: float
    Clb: float
    Cnb: float
    Clp: float
    Cnp: float
    Cmq: float
    Clr: float
    Cnr: float
    Clda: float


class StructureRecord(_Record):
    wing_deflection_m: float
    wing_deflection_ratio: float
    htail_deflection_m: float
    htail_deflection_ratio: float
    servo_utilisation: float
    roll_time_s: float


class ObjectiveRecord(_Record):
    total: float
    sink: float
    mass: float
    trim: float
    wing_deflection: float
    htail_deflection: float
    roll_time: float


class TurnRecord(_Record):
    turn_lift_coefficient: float
    allowed_radius_m: float
    radius_m: float
    footprint_m: float
    required_lateral_acceleration_mps2: float
    lateral_acceleration_mps2: float
    lateral_acceleration_margin_mps2: float
    steady_roll_rate_radps: float
    roll_time_constant_s: float
    bank_after_entry_deg: float
    bank_target_deg: float


class RobustnessRecord(_Record):
    candidate_start: int
    candidate_origin: str = "multistart"  # or the profile pin that produced the selected design
    n_scenarios: int
    n_feasible: int
    feasible_fraction: float
    tail_sink_mps: float
    worst_sink_mps: float
    min_alpha_margin_deg: float
    min_static_margin: float


class MultistartRecord(_Record):
    n_starts: int
    n_converged: int
    n_feasible: int
    n_unique: int  # unique feasible multistart optima
    n_profile_candidates: int = 0  # near-optimal profile designs offered beside them
    n_retained: int
    failures: dict[str, int]


class SelectedDesign(_Record):
    frame: str
    decision_vector: dict[str, float]
    geometry: GeometryRecord
    mass: MassRecord
    trim: TrimRecord
    stability: StabilityRecord
    structure: StructureRecord
    objective: ObjectiveRecord
    turn: TurnRecord
    robustness: RobustnessRecord
    multistart: MultistartRecord
    modelling_notes: list[str]
