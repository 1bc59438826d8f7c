"""Everything Tables E.11–E.16 report about one design, from a single full evaluation."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy

from nausicaa.design.geometry import Geometry
from nausicaa.design.model import ALL_DERIVATIVES, DESIGN_VARIABLES, NOMINAL, evaluate, geometry_of
from nausicaa.design.params import MASS_GROUPS, SizingParams
from nausicaa.design.schema import (
    GeometryRecord,
    MassGroup,
    MassRecord,
    ObjectiveRecord,
    StabilityRecord,
    StructureRecord,
    TrimRecord,
    TurnRecord,
)
from nausicaa.design.turn import turn_check


def evaluate_numbers(z, params: SizingParams, derivatives=ALL_DERIVATIVES, w=NOMINAL) -> dict[str, float]:
    """Plain-float evaluation of the model (no tracing), for one-off reports."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FutureWarning)
        raw = evaluate([float(v) for v in z], [float(v) for v in w], params, derivatives)
    return {name: float(numpy.asarray(value).reshape(-1)[0]) for name, value in raw.items()}


def aileron_effectiveness(z, params: SizingParams, step_deg: float = 1.0) -> float:
    """Cl per radian of aileron, by a central difference about the trimmed command."""
    up, down = numpy.array(z, float), numpy.array(z, float)
    up[1] += step_deg
    down[1] -= step_deg
    cl_up = evaluate_numbers(up, params, derivatives=())["Cl"]
    cl_down = evaluate_numbers(down, params, derivatives=())["Cl"]
    return (cl_up - cl_down) / math.radians(2 * step_deg)


@dataclass
class DesignReport:
    z: numpy.ndarray
    outputs: dict[str, float]
    geometry: GeometryRecord
    mass: MassRecord
    trim: TrimRecord
    stability: StabilityRecord
    structure: StructureRecord
    objective: ObjectiveRecord
    turn: TurnRecord

    @property
    def decision_vector(self) -> dict[str, float]:
        return {name: float(value) for name, value in zip(DESIGN_VARIABLES, self.z)}


def describe(z, params: SizingParams) -> DesignReport:
    o = evaluate_numbers(z, params)
    g = geometry_of([float(v) for v in z], params)
    clda = aileron_effectiveness(z, params)
    return DesignReport(
        z=numpy.asarray(z, float),
        outputs=o,
        geometry=geometry_record(g),
        mass=mass_record(o, g),
        trim=trim_record(z, o, params),
        stability=StabilityRecord(
            CLa=o["CLa"], Cma=o["Cma"], CYb=o["CYb"], Clb=o["Clb"], Cnb=o["Cnb"], Clp=o["Clp"], Cnp=o["Cnp"],
            Cmq=o["Cmq"], Clr=o["Clr"], Cnr=o["Cnr"], Clda=clda,
        ),
        structure=StructureRecord(
            wing_deflection_m=o["wing_deflection_m"],
            wing_deflection_ratio=o["wing_deflection_m"] / o["wing_deflection_allowed_m"],
            htail_deflection_m=o["htail_deflection_m"],
            htail_deflection_ratio=o["htail_deflection_m"] / o["htail_deflection_allowed_m"],
            servo_utilisation=o["servo_utilisation"],
            roll_time_s=o["roll_time_s"],
        ),
        objective=ObjectiveRecord(
            total=o["J"], sink=o["J_sink"], mass=o["J_mass"], trim=o["J_trim"],
            wing_deflection=o["J_wing"], htail_deflection=o["J_htail"], roll_time=o["J_roll"],
        ),
        turn=turn_check(o, clda, float(g.span), float(g.span_projected), float(g.wing_area), params),
    )


def geometry_record(g: Geometry) -> GeometryRecord:
    return GeometryRecord(
        span_projected_m=g.span_projected, span_m=g.span, chord_m=g.chord, wing_area_m2=g.wing_area,
        aspect_ratio=g.aspect_ratio, dihedral_deg=g.planform.dihedral_deg, tail_arm_m=g.tail_arm,
        boom_length_m=g.boom_length, htail_span_m=g.htail_span, htail_chord_m=g.htail_chord,
        htail_area_m2=g.htail_area, vtail_height_m=g.vtail_height, vtail_chord_m=g.vtail_chord,
        vtail_area_m2=g.vtail_area,
    )


def mass_record(o: dict[str, float], g: Geometry) -> MassRecord:
    total = o["mass_kg"]
    groups = [
        MassGroup(group=name, mass_g=1000 * o[f"group_{k}_kg"], share=o[f"group_{k}_kg"] / total)
        for k, name in enumerate(MASS_GROUPS)
    ]
    return MassRecord(
        mass_g=1000 * total, x_cg_m=o["x_cg_m"], z_cg_m=o["z_cg_m"], x_cg_mac=o["x_cg_m"] / float(g.chord),
        Ixx_kgm2=o["Ixx"], Iyy_kgm2=o["Iyy"], Izz_kgm2=o["Izz"], Ixz_kgm2=o["Ixz"], groups=groups,
    )


def trim_record(z, o: dict[str, float], params: SizingParams) -> TrimRecord:
    return TrimRecord(
        speed_mps=params.mission.speed_mps, alpha_deg=float(z[0]), aileron_deg=float(z[1]),
        elevator_deg=float(z[2]), rudder_deg=float(z[3]), CL=o["CL"], CD=o["CD"], LD=o["LD"],
        sink_mps=o["sink_mps"], wing_loading_Nm2=o["wing_loading_Nm2"], reynolds=o["reynolds"],
        static_margin=o["static_margin"], x_np_m=o["x_np_m"], htail_volume=o["htail_volume"],
        vtail_volume=o["vtail_volume"],
    )
