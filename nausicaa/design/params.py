"""The sizing stage's params: every number of thesis Tables E.1–E.10 and E.17, typed.

Units are SI except fields ending in ``_deg`` (degrees) and ``_g`` (grams), which
keep the units the thesis tables use. Each sub-model is a plain frozen pydantic
model, so a library user can build one in a notebook without a YAML file.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, PositiveFloat, PositiveInt, model_validator

from nausicaa.core.params import StageParams


class _Frozen(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Interval(_Frozen):
    """A closed interval [lower, upper]; lower may equal upper, never exceed it."""

    lower: float
    upper: float

    @model_validator(mode="after")
    def _ordered(self) -> "Interval":
        if self.lower > self.upper:
            raise ValueError(f"lower bound {self.lower} is greater than upper bound {self.upper}")
        return self

    @property
    def width(self) -> float:
        return self.upper - self.lower

    def contains(self, value: float, tolerance: float = 0.0) -> bool:
        return self.lower - tolerance <= value <= self.upper + tolerance


class DesignBounds(_Frozen):
    """Table E.1: bounds of the decision vector (5.1) and of the derived boom length."""

    alpha_deg: Interval = Interval(lower=-4.0, upper=8.0)
    aileron_deg: Interval = Interval(lower=-30.0, upper=30.0)
    elevator_deg: Interval = Interval(lower=-30.0, upper=30.0)
    rudder_deg: Interval = Interval(lower=-30.0, upper=30.0)
    span_projected_m: Interval = Interval(lower=0.30, upper=0.75)
    chord_m: Interval = Interval(lower=0.10, upper=0.30)
    tail_arm_m: Interval = Interval(lower=0.40, upper=0.80)
    htail_span_m: Interval = Interval(lower=0.20, upper=0.50)
    vtail_height_m: Interval = Interval(lower=0.10, upper=0.30)
    boom_length_m: Interval = Interval(lower=0.35, upper=0.70)


class Mission(_Frozen):
    """Table E.7: the flight conditions every candidate is evaluated at."""

    speed_mps: PositiveFloat = 6.5
    turn_speed_mps: PositiveFloat = 4.0
    bank_deg: float = Field(50.0, gt=0.0, lt=90.0)
    bank_entry_s: PositiveFloat = 0.20
    arena_length_m: PositiveFloat = 8.40
    arena_width_m: PositiveFloat = 4.80
    arena_height_m: PositiveFloat = 3.50
    wall_clearance_m: float = Field(0.20, ge=0.0)
    altitude_m: float = Field(0.0, ge=-500.0, le=5000.0, description="ISA altitude of the arena")
    gravity_mps2: PositiveFloat = 9.81


class Planform(_Frozen):
    """Tables E.7–E.8: the fixed platform choices (rectangular, unswept, uncambered)."""

    airfoil: str = "naca0002"
    dihedral_deg: float = Field(10.0, ge=0.0, lt=45.0)
    htail_aspect_ratio: PositiveFloat = 4.0
    vtail_aspect_ratio: PositiveFloat = 2.0
    wing_sections: int = Field(7, ge=4, description="spanwise cross-sections per wing half")
    tail_sections: int = Field(5, ge=2)
    aileron_span_fraction: Interval = Interval(lower=0.30, upper=0.85)
    aileron_chord_fraction: float = Field(0.30, gt=0.0, lt=1.0)
    elevator_chord_fraction: float = Field(0.30, gt=0.0, lt=1.0)
    rudder_chord_fraction: float = Field(0.35, gt=0.0, lt=1.0)
    nose_station_m: float = Field(-0.10, le=0.0, description="boom front end, from the wing root leading edge")
    boom_radius_m: PositiveFloat = 0.002
    wing_root_height_m: float = Field(0.026, description="wing root above the boom centreline (Table E.25 spar station)")
    spar_chord_fraction: float = Field(0.25, gt=0.0, lt=1.0)

    @model_validator(mode="after")
    def _aileron_inside_semispan(self) -> "Planform":
        if not (0.0 <= self.aileron_span_fraction.lower and self.aileron_span_fraction.upper <= 1.0):
            raise ValueError("aileron_span_fraction must lie within [0, 1] of the semispan")
        return self


class Foam(_Frozen):
    density_kgm3: PositiveFloat
    thickness_m: PositiveFloat
    modulus_Pa: PositiveFloat = Field(description="secant modulus at 10% deformation (Table E.17)")


class Tube(_Frozen):
    outer_diameter_m: PositiveFloat
    inner_diameter_m: float = Field(ge=0.0)
    density_kgm3: PositiveFloat
    modulus_Pa: PositiveFloat

    @model_validator(mode="after")
    def _wall(self) -> "Tube":
        if self.inner_diameter_m >= self.outer_diameter_m:
            raise ValueError(
                f"inner_diameter_m {self.inner_diameter_m} must be smaller than outer_diameter_m {self.outer_diameter_m}"
            )
        return self


class Tape(_Frozen):
    width_m: PositiveFloat = 0.010
    thickness_m: PositiveFloat = 0.00013
    areal_density_kgm2: PositiveFloat = 0.175
    modulus_Pa: PositiveFloat = 10e9


class Materials(_Frozen):
    """Tables E.9 and E.17."""

    wing_foam: Foam = Foam(density_kgm3=33.0, thickness_m=0.006, modulus_Pa=1.5e6)
    tail_foam: Foam = Foam(density_kgm3=40.0, thickness_m=0.003, modulus_Pa=1.0e6)
    wing_spar: Tube = Tube(outer_diameter_m=0.004, inner_diameter_m=0.003, density_kgm3=1400.0, modulus_Pa=25e9)
    boom: Tube = Tube(outer_diameter_m=0.004, inner_diameter_m=0.002, density_kgm3=1400.0, modulus_Pa=25e9)
    tape: Tape = Tape()
    glue_fraction: float = Field(0.08, ge=0.0, lt=1.0, description="glue allowance, fraction of all other mass")


MASS_GROUPS = (
    "Wing and tail surfaces",
    "Spar, tape, and slot",
    "Mounts and joiners",
    "Boom and tail hardware",
    "Avionics and servos",
    "Glue allowance",
)


class OnboardItem(_Frozen):
    """A fixed-mass component at a station tied to the body, the wing or the tail.

    ``anchor`` says what (x, y, z) mean:
    - ``body``: metres from the wing root leading edge (x aft, y starboard, z up);
    - ``wing``: x in wing chords aft of the leading edge, y in projected semispans, z in metres from the wing surface;
    - ``tail``: metres from the horizontal tail root leading edge.
    ``mirrored`` items are a port/starboard pair (``mass_g`` each, at ±y).
    """

    name: str
    mass_g: float = Field(ge=0.0)
    group: Literal["Mounts and joiners", "Boom and tail hardware", "Avionics and servos"]
    anchor: Literal["body", "wing", "tail"] = "body"
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    mirrored: bool = False


def _default_items() -> tuple[OnboardItem, ...]:
    # Table E.10 masses. The centre (28 g) and tail (4 g) modules are split into the parts of
    # Table E.24 that make them up, at the stations of Tables E.23–E.24 (z flipped to z-up).
    return (
        OnboardItem(name="wing mounts and spar joiner", mass_g=16.012, group="Mounts and joiners", x=0.0807, z=0.0105),
        OnboardItem(name="centre module core", mass_g=11.986, group="Avionics and servos", x=0.06555, z=-0.00295),
        OnboardItem(name="tail surface mounts", mass_g=2.205, group="Mounts and joiners", anchor="tail", x=0.0422, z=0.0),
        OnboardItem(name="tail module core and skid", mass_g=1.795, group="Boom and tail hardware", anchor="tail", x=0.0130, z=-0.0070),
        OnboardItem(name="battery", mass_g=5.0, group="Avionics and servos", x=0.024, z=-0.01625),
        OnboardItem(name="receiver", mass_g=6.0, group="Avionics and servos", x=0.121, z=-0.01285),
        OnboardItem(name="regulator", mass_g=1.0, group="Avionics and servos", x=0.121, z=-0.01285),
        OnboardItem(name="aileron servo", mass_g=4.0, group="Avionics and servos", anchor="wing", x=0.345, y=0.53, z=-0.01, mirrored=True),
        OnboardItem(name="elevator and rudder servo", mass_g=4.0, group="Avionics and servos", x=0.12, y=0.015, z=0.0035, mirrored=True),
        OnboardItem(name="tail linkages", mass_g=1.0, group="Boom and tail hardware", x=0.126, y=0.027, mirrored=True),
    )


class Onboard(_Frozen):
    """Table E.10: onboard items and actuation."""

    items: tuple[OnboardItem, ...] = Field(default_factory=_default_items)
    body_station_shift_m: float = Field(
        0.0, ge=-0.2, le=0.2, description="moves every body-anchored item along x (positive aft), e.g. to set the CG"
    )
    deflection_limit_deg: float = Field(30.0, gt=0.0, le=60.0)
    servo_rate_dps: PositiveFloat = 400.0
    servo_torque_Nm: PositiveFloat = 0.009


class Limits(_Frozen):
    """Table E.2 feasibility limits, plus the structural allowance of (5.3)."""

    pitch_moment_tolerance: PositiveFloat = 1e-6
    lift_coefficient_max: PositiveFloat = 1.2
    glide_ratio_min: PositiveFloat = 6.0
    reynolds_min: PositiveFloat = 2e4
    wing_loading_Nm2: Interval = Interval(lower=2.0, upper=20.0)
    static_margin: Interval = Interval(lower=0.05, upper=0.10)
    htail_volume: Interval = Interval(lower=0.50, upper=1.00)
    vtail_volume: Interval = Interval(lower=0.03, upper=0.08)
    roll_damping_min: PositiveFloat = 1e-4
    deflection_allowance: PositiveFloat = Field(0.08, description="allowed tip deflection per unit semispan (5.3)")
    softplus_sharpness_per_m: PositiveFloat = Field(25.0, description="kappa of the softplus in (5.3), 1/m")


class ObjectiveWeights(_Frozen):
    """Table E.3: scales and weights of the objective (5.2)."""

    sink_scale_mps: PositiveFloat = 1.0
    sink: float = Field(1.0, ge=0.0)
    mass_scale_kg: PositiveFloat = 0.10
    mass: float = Field(0.04699, ge=0.0)
    trim_scale_deg: PositiveFloat = 10.0
    trim: float = Field(0.01326, ge=0.0)
    trim_rudder_factor: float = Field(0.30, ge=0.0)
    trim_aileron_factor: float = Field(0.15, ge=0.0)
    wing_deflection: float = Field(2.152, ge=0.0)
    htail_deflection: float = Field(0.07831, ge=0.0)
    roll_time_scale_s: PositiveFloat = 0.45
    roll_time: float = Field(0.2471, ge=0.0)


class Solver(_Frozen):
    """Table E.4: IPOPT and multistart settings."""

    max_iterations: PositiveInt = 1000
    hessian: Literal["limited-memory", "exact"] = "limited-memory"
    n_starts: PositiveInt = 30
    seed: int = 20
    n_keep: PositiveInt = 10
    duplicate_tolerance_m: tuple[PositiveFloat, PositiveFloat, PositiveFloat] = Field(
        (0.010, 0.005, 0.010), description="span, chord and tail-dimension tolerances for 'same geometry'"
    )
    active_set_tolerance: PositiveFloat = 1e-3
    constraint_tolerance: PositiveFloat = Field(1e-5, description="post-solve audit: largest allowed relative violation")
    workers: PositiveInt = Field(2, description="processes for the multistart solves and the candidates' audits (1: serial)")


class Perturbations(_Frozen):
    """Table E.5: uncertainty intervals (the nominal value of each lies inside its interval)."""

    mass_scale: Interval = Interval(lower=1.00, upper=1.10)
    cg_shift_mac: Interval = Interval(lower=-0.06, upper=0.06)
    incidence_deg: Interval = Interval(lower=-2.0, upper=2.0)
    control_effectiveness: Interval = Interval(lower=0.85, upper=1.00)
    control_bias_deg: Interval = Interval(lower=-3.0, upper=3.0)
    inertia_scale: Interval = Interval(lower=0.90, upper=1.10)
    stiffness_scale: Interval = Interval(lower=0.80, upper=1.30)
    gust_mps: Interval = Interval(lower=-0.30, upper=0.30)
    turn_gust_mps: Interval = Interval(lower=-0.20, upper=0.20)
    drag_scale: Interval = Interval(lower=1.00, upper=1.25)


class Families(_Frozen):
    """Table E.6 scenario families and how many of the scenarios each gets."""

    mild: int = Field(25, ge=0)
    harsh: int = Field(25, ge=0)
    gust: int = Field(25, ge=0)
    compound: int = Field(25, ge=0)
    mild_fraction: float = Field(0.5, gt=0.0, le=1.0, description="mild draws use this fraction of each interval about nominal")

    @property
    def total(self) -> int:
        return self.mild + self.harsh + self.gust + self.compound


class Robustness(_Frozen):
    """Algorithm E.2 and Tables E.5–E.6: scenarios and the lexicographic selection."""

    n_scenarios: PositiveInt = 100
    seed: int = 30
    perturbations: Perturbations = Perturbations()
    families: Families = Families()
    tail_fraction: float = Field(0.20, gt=0.0, le=1.0)
    feasible_fraction_tie: float = Field(0.0, ge=0.0, description="fractions closer than this count as equal")
    tail_sink_tie_mps: float = Field(0.005, ge=0.0, description="tail sinks closer than this count as equal")
    static_margin_min: float = Field(0.0, description="a scenario must stay statically stable")
    alpha_limits_deg: Interval = Interval(lower=-4.0, upper=8.0)
    rate_utilisation: float = Field(0.80, gt=0.0, le=1.0, description="usable fraction of the servo rate in the roll entry")

    @model_validator(mode="after")
    def _families_add_up(self) -> "Robustness":
        if self.families.total != self.n_scenarios:
            raise ValueError(
                f"families mild+harsh+gust+compound = {self.families.total} must equal n_scenarios = {self.n_scenarios}"
            )
        return self


class Sensitivity(_Frozen):
    """Algorithm E.3: the relative step ladder and the round-off model."""

    relative_steps: tuple[PositiveFloat, ...] = (0.04, 0.02, 0.01, 0.005, 0.0025)
    relative_noise: PositiveFloat = Field(1e-9, description="relative round-off level of one model evaluation")
    output_floor: PositiveFloat = Field(1e-6, description="q_min of Algorithm E.3, floor of |q*| in the normalisation")


class Profile(_Frozen):
    """The objective along one geometry variable with the others re-optimised, and the designs on it.

    The profile walks `steps` values `step_m` apart each side of the optimum. Its designs within
    `near_optimal` of J* are ones the nominal objective cannot tell apart; with `candidates` on
    they join the multistart's in the robust selection (Algorithm E.2), so robustness decides
    between them.
    """

    variable: Literal["span_projected_m", "chord_m", "tail_arm_m", "htail_span_m", "vtail_height_m"] = "chord_m"
    step_m: PositiveFloat = Field(0.006, description="spacing of the profiled values, m")
    steps: int = Field(3, ge=0, le=20, description="profiled values each side of the optimum (0: no profile)")
    near_optimal: PositiveFloat = Field(1e-3, description="relative rise of J that still counts as optimal")
    candidates: bool = Field(True, description="near-optimal profiled designs join the robust selection")


class SizingParams(StageParams):
    """Everything the sizing stage needs; defaults are the thesis' numbers."""

    bounds: DesignBounds = DesignBounds()
    mission: Mission = Mission()
    planform: Planform = Planform()
    materials: Materials = Materials()
    onboard: Onboard = Onboard()
    limits: Limits = Limits()
    objective: ObjectiveWeights = ObjectiveWeights()
    solver: Solver = Solver()
    robustness: Robustness = Robustness()
    sensitivity: Sensitivity = Sensitivity()
    profile: Profile = Profile()

    @model_validator(mode="after")
    def _keep_fits_starts(self) -> "SizingParams":
        if self.solver.n_keep > self.solver.n_starts:
            raise ValueError(f"solver.n_keep {self.solver.n_keep} exceeds solver.n_starts {self.solver.n_starts}")
        return self

    @model_validator(mode="after")
    def _profile_designs_are_distinct(self) -> "SizingParams":
        """Profiled designs closer than the Table E.4 tolerance would be one candidate, and the
        float noise of the pins would decide which."""
        tolerance = duplicate_tolerance(self.solver, self.profile.variable)
        if self.profile.candidates and self.profile.steps and self.profile.step_m <= tolerance:
            raise ValueError(
                f"profile.step_m {self.profile.step_m} must exceed the de-duplication tolerance of "
                f"{self.profile.variable}, {tolerance} m (solver.duplicate_tolerance_m), when profile.candidates is on"
            )
        return self


def duplicate_tolerance(solver: Solver, variable: str) -> float:
    """The Table E.4 tolerance that applies to one geometry variable: span, chord, or a tail dimension."""
    span, chord, tail = solver.duplicate_tolerance_m
    return {"span_projected_m": span, "chord_m": chord}.get(variable, tail)
