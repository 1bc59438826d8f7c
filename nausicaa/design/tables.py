"""Rows of the stage's CSV tables, built from a ``SizingOutcome``."""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any

import numpy

from nausicaa.design.model import DESIGN_VARIABLES, PERTURBATIONS
from nausicaa.design.scenarios import alpha_margin_deg
from nausicaa.design.thesis import SENSITIVITIES, ComparisonRow
from nausicaa.design.workflow import SizingOutcome
from nausicaa.design.params import SizingParams


def write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]) if rows else ["empty"], lineterminator="\n")
        writer.writeheader()
        writer.writerows({k: _cell(v) for k, v in row.items()} for row in rows)


def _cell(value: Any) -> Any:
    if isinstance(value, (bool, numpy.bool_)):
        return "true" if value else "false"
    if isinstance(value, (float, numpy.floating)):
        return "" if math.isnan(value) else repr(float(value))  # repr: shortest exact text; float(): no "np.float64(...)"
    return value


def multistart_rows(outcome: SizingOutcome) -> list[dict[str, Any]]:
    result = outcome.multistart
    retained = {s.start for s in result.retained}
    rank = {a.candidate: k + 1 for k, a in enumerate(outcome.audits)}
    rows = []
    for s in result.solutions:
        row = {
            "start": s.start, "origin": s.origin, "status": s.status, "converged": s.converged, "audit_passed": not s.audit,
            "feasible": s.feasible, "iterations": s.iterations, "seconds": round(s.seconds, 3),
            "objective": s.objective, "audit": "; ".join(s.audit),
            "duplicate_of": result.duplicate_of.get(s.start, ""), "retained": s.start in retained,
            "robust_rank": rank.get(s.start, ""), "selected": s.start == outcome.selected.candidate,
        }
        row.update({f"initial_{name}": float(v) for name, v in zip(DESIGN_VARIABLES, s.initial)})
        row.update({name: float(v) for name, v in zip(DESIGN_VARIABLES, s.z)})
        rows.append(row)
    return rows


def candidate_rows(outcome: SizingOutcome) -> list[dict[str, Any]]:
    rows = []
    for rank, audit in enumerate(outcome.audits, start=1):
        solution = outcome.solution(audit)
        z = solution.z
        row = {
            "robust_rank": rank, "start": audit.candidate, "origin": solution.origin, "selected": rank == 1,
            "feasible_fraction": audit.feasible_fraction, "n_feasible": sum(r.feasible for r in audit.results),
            "tail_sink_mps": audit.tail_sink_mps, "objective": audit.objective,
        }
        row.update({name: float(v) for name, v in zip(DESIGN_VARIABLES, z)})
        rows.append(row)
    return rows


def scenario_rows(outcome: SizingOutcome, params: SizingParams) -> list[dict[str, Any]]:
    rows = []
    for audit in outcome.audits:
        for r in audit.results:
            o = r.outputs
            row: dict[str, Any] = {"candidate": audit.candidate, "scenario": r.scenario.index, "family": r.scenario.family}
            row.update({name: r.scenario.value(name) for name in PERTURBATIONS})
            row.update({"trimmed": r.trimmed, "feasible": r.feasible, "failures": "; ".join(r.failures)})
            if o:
                row.update({
                    "alpha_deg": float(r.z[0]), "elevator_deg": float(r.z[2]), "sink_mps": o["sink_mps"],
                    "LD": o["LD"], "static_margin": o["static_margin"], "roll_time_s": o["roll_time_s"],
                    "alpha_margin_deg": alpha_margin_deg(o, params.robustness),
                    "wing_deflection_ratio": o["wing_deflection_m"] / o["wing_deflection_allowed_m"],
                    "htail_deflection_ratio": o["htail_deflection_m"] / o["htail_deflection_allowed_m"],
                })
            else:
                row.update({k: math.nan for k in ("alpha_deg", "elevator_deg", "sink_mps", "LD", "static_margin", "roll_time_s", "alpha_margin_deg", "wing_deflection_ratio", "htail_deflection_ratio")})
            rows.append(row)
    return rows


def sensitivity_rows(outcome: SizingOutcome) -> list[dict[str, Any]]:
    """Table 5.2 beside ours; `at_thesis_design`: ours at the profile's thesis point, for the profiled variable."""
    at_reference = {(e.parameter, e.output): e.value for e in outcome.reference_sensitivities or []}
    rows = []
    for e in outcome.sensitivities:
        thesis = SENSITIVITIES[e.parameter][e.output]
        rows.append({
            "output": e.output, "parameter": e.parameter, "sensitivity": e.value, "thesis": thesis,
            "same_sign": math.isfinite(e.value) and math.copysign(1, e.value) == math.copysign(1, thesis),
            "at_thesis_design": at_reference.get((e.parameter, e.output), ""),
            "derivative": e.derivative, "step_m": e.step, "scheme": e.scheme, "error": e.error, "status": e.status,
        })
    return rows


def profile_rows(outcome: SizingOutcome) -> list[dict[str, Any]]:
    """One row per profiled value: the re-optimised design with that variable pinned."""
    profile = outcome.profile
    if profile is None:
        return []
    rows = []
    for point in profile.points:
        s, o = point.solution, point.solution.outputs
        row = {
            profile.variable: point.value, "reference": point.reference, "status": s.status, "feasible": s.feasible,
            "objective": s.objective, "rise": profile.rise(point),
        }
        row.update({key: o.get(key, math.nan) for key in ("sink_mps", "mass_kg", "static_margin", "J_sink", "J_mass", "J_wing", "J_htail", "J_roll")})
        row.update({name: float(v) for name, v in zip(DESIGN_VARIABLES, s.z)})
        rows.append(row)
    return rows


def comparison_rows(rows: list[ComparisonRow]) -> list[dict[str, Any]]:
    return [
        {
            "table": r.table, "quantity": r.quantity, "symbol": r.symbol, "unit": r.unit, "thesis": r.thesis,
            "ours": r.ours, "relative_difference": r.relative_difference, "check": r.check,
            "passes": "" if r.passes is None else r.passes, "note": r.note,
        }
        for r in rows
    ]
