"""Stage ``sizing``: the pipeline adapter of ``nausicaa.design.workflow.run_sizing``."""

from __future__ import annotations

import csv
import html
import math
from typing import Any, ClassVar

from nausicaa.core import Output, Task
from nausicaa.design.figures import empty_figure, profile_figure, robustness_map, three_view
from nausicaa.design.model import DESIGN_VARIABLES, geometry_of
from nausicaa.design.params import SizingParams
from nausicaa.design.schema import MultistartRecord, RobustnessRecord, SelectedDesign
from nausicaa.design.scenarios import alpha_margin_deg
from nausicaa.design.tables import (
    candidate_rows,
    comparison_rows,
    multistart_rows,
    profile_rows,
    scenario_rows,
    sensitivity_rows,
    write_csv,
)
from nausicaa.design.thesis import GEOMETRY_SYMBOLS, SENSITIVITIES, compare, thesis_geometry
from nausicaa.design.workflow import SizingOutcome, run_sizing

FRAME = "AeroSandbox geometry axes: origin at the wing root leading edge on the boom centreline; x aft, y starboard, z up (m)"
MODELLING_NOTES = [
    "Aerodynamics: AeroSandbox AeroBuildup (NeuralFoil 'small', NACA 0002 sections); no wing downwash at the tail.",
    "Tail arm l_t: wing root leading edge to tail leading edge; the boom runs from the nose station to the elevator hinge.",
    "Level-flight sizing point: lift = weight, sink = V D / L.",
    "Onboard items at the manufactured glider's stations (Tables E.23-E.24), body items shifted by onboard.body_station_shift_m.",
    "Tip deflection: root-fixed cantilever halves under the wing pressure W/S times the local chord; EI from foam, spar and face tape.",
    "Turn and roll entry at 4.0 m/s are reported, not constrained (the thesis' design misses its lateral-acceleration target).",
    "Candidates: the unique multistart optima and the profile's designs within profile.near_optimal of J*; the robust ranking chooses.",
]


class Sizing(Task):
    """Glider sizing with AeroSandbox: multistart IPOPT, 100 uncertainty scenarios, sensitivities, objective profile."""

    Params: ClassVar[type[SizingParams]] = SizingParams
    inputs: ClassVar[dict[str, type[Task]]] = {}
    outputs = (
        Output("design.json", schema=SelectedDesign, description="the selected design (Tables 5.1, E.11-E.16)"),
        Output("comparison.csv", description="ours beside the thesis, with relative differences and checks"),
        Output("multistart.csv", description="every candidate solve (multistart, then profile): origin, status, audit, duplicate, retained"),
        Output("candidates.csv", description="retained candidates (multistart optima, near-optimal profile designs), lexicographic order"),
        Output("scenarios.csv", description="every scenario of every retained candidate"),
        Output("sensitivities.csv", description="normalised local sensitivities (5.6), Table 5.2"),
        Output("robustness_map.png", figure=True, description="scenario map of the selected candidate (Fig. 5.1)"),
        Output("three_view.png", figure=True, description="three-view of the selected design"),
        Output("profile.csv", description="the objective along params.profile.variable, the others re-optimised; its near-optimal designs are candidates"),
        Output("objective_profile.png", figure=True, description="rise of J along the profiled variable, thesis' value, selected design and candidates' feasible fractions"),
    )

    def run(self, params: SizingParams, inputs: dict, ctx) -> dict[str, Any]:
        progress = lambda items, total, description: ctx.progress(items, total=total, description=description)  # noqa: E731
        outcome = run_sizing(params, progress=progress, log=ctx.log, profile_through=thesis_geometry(params.profile.variable))
        selected = outcome.selected
        notes = {"feasible": feasibility_note(outcome), **profile_notes(outcome)}
        comparison = compare(outcome.report, selected.tail_sink_mps, selected.feasible_fraction, notes)

        ctx.write_json("design.json", design_record(outcome))
        write_csv(ctx.path("comparison.csv"), comparison_rows(comparison))
        write_csv(ctx.path("multistart.csv"), multistart_rows(outcome))
        write_csv(ctx.path("candidates.csv"), candidate_rows(outcome))
        write_csv(ctx.path("scenarios.csv"), scenario_rows(outcome, params))
        write_csv(ctx.path("sensitivities.csv"), sensitivity_rows(outcome))
        ctx.save_figure("robustness_map.png", robustness_map(selected, outcome.report.outputs, outcome.report.z, params, outcome.audits))
        report = outcome.report
        geometry = geometry_of(list(report.z), params)
        ctx.save_figure("three_view.png", three_view(geometry, report.mass.x_cg_m, report.trim.x_np_m, report.mass.z_cg_m))
        write_csv(ctx.path("profile.csv"), profile_rows(outcome))
        ctx.save_figure("objective_profile.png", objective_profile_figure(outcome))
        for row in comparison:
            if row.passes is False:
                ctx.log(f"off the thesis: {row.symbol} ours {row.ours:.4g} vs {row.thesis:.4g} ({row.relative_difference:+.1%}): {row.note}")
        if feasibility_note(outcome):
            ctx.log(f"{selected.feasible_fraction:.0%} of {len(selected.results)} scenarios feasible. {feasibility_note(outcome)}")
        for row in sensitivity_rows(outcome):
            if not row["same_sign"]:
                at_thesis = f"; at the thesis' design {row['at_thesis_design']:+.3g}" if row["at_thesis_design"] != "" else ""
                ctx.log(f"sensitivity of {row['output']} to {row['parameter']}: ours {row['sensitivity']:.3g}, Table 5.2 {row['thesis']:.3g} (sign differs{at_thesis})")
        return metrics(outcome)

    @classmethod
    def report_html(cls, artefact) -> str:
        sections = [
            ("Selected design beside the thesis (Tables 5.1, E.11–E.16)", "comparison.csv",
             ["table", "quantity", "symbol", "unit", "thesis", "ours", "relative_difference", "check", "passes", "note"]),
            ("Normalised sensitivities beside Table 5.2", "sensitivities.csv",
             ["parameter", "output", "thesis", "sensitivity", "same_sign", "at_thesis_design", "scheme", "step_m", "status"]),
            ("Objective along the profiled variable, the others re-optimised", "profile.csv",
             ["chord_m", "reference", "feasible", "objective", "rise", "sink_mps", "mass_kg", "htail_span_m", "vtail_height_m"]),
            ("Retained candidates, lexicographic order", "candidates.csv",
             ["robust_rank", "start", "origin", "feasible_fraction", "tail_sink_mps", "objective", "span_projected_m", "chord_m",
              "tail_arm_m", "htail_span_m", "vtail_height_m"]),
        ]
        return "\n".join(_html_table(title, artefact.file(name), columns) for title, name, columns in sections)


def metrics(outcome: SizingOutcome) -> dict[str, float]:
    r = outcome.report
    return {
        "span_projected_m": r.geometry.span_projected_m,
        "chord_m": r.geometry.chord_m,
        "tail_arm_m": r.geometry.tail_arm_m,
        "htail_span_m": r.geometry.htail_span_m,
        "vtail_height_m": r.geometry.vtail_height_m,
        "mass_kg": r.mass.mass_g / 1000,
        "wing_loading_Nm2": r.trim.wing_loading_Nm2,
        "LD": r.trim.LD,
        "static_margin": r.trim.static_margin,
        "sink_mps": r.trim.sink_mps,
        "alpha_trim_deg": r.trim.alpha_deg,
        "CLa": r.stability.CLa,
        "Cma": r.stability.Cma,
        "Clb": r.stability.Clb,
        "Cnb": r.stability.Cnb,
        "Clp": r.stability.Clp,
        "Cmq": r.stability.Cmq,
        "feasible_fraction": outcome.selected.feasible_fraction,
    }


def design_record(outcome: SizingOutcome) -> SelectedDesign:
    r, selected, ms = outcome.report, outcome.selected, outcome.multistart
    feasible = [x for x in selected.results if x.feasible]
    trimmed = [x for x in selected.results if x.trimmed]
    starts = [s for s in ms.solutions if s.origin == "multistart"]
    failures: dict[str, int] = {}
    for s in starts:
        if not s.feasible:
            key = s.status if not s.converged else "audit: " + s.audit[0]
            failures[key] = failures.get(key, 0) + 1
    return SelectedDesign(
        frame=FRAME,
        decision_vector=r.decision_vector,
        geometry=r.geometry,
        mass=r.mass,
        trim=r.trim,
        stability=r.stability,
        structure=r.structure,
        objective=r.objective,
        turn=r.turn,
        robustness=RobustnessRecord(
            candidate_start=selected.candidate,
            candidate_origin=outcome.solution(selected).origin,
            n_scenarios=len(selected.results),
            n_feasible=len(feasible),
            feasible_fraction=selected.feasible_fraction,
            tail_sink_mps=selected.tail_sink_mps if feasible else -1.0,
            worst_sink_mps=max((x.metric("sink_mps") for x in feasible), default=-1.0),
            min_alpha_margin_deg=min((alpha_margin_deg(x.outputs, outcome.params.robustness) for x in trimmed), default=-1.0),
            min_static_margin=min((x.metric("static_margin") for x in trimmed), default=-1.0),
        ),
        multistart=MultistartRecord(
            n_starts=len(starts),
            n_converged=sum(s.converged for s in starts),
            n_feasible=sum(s.feasible for s in starts),
            n_unique=sum(s.feasible and s.start not in ms.duplicate_of for s in starts),
            n_profile_candidates=len(ms.solutions) - len(starts),
            n_retained=len(ms.retained),
            failures=failures,
        ),
        modelling_notes=MODELLING_NOTES,
    )


def objective_profile_figure(outcome: SizingOutcome):
    """The profile with the selected design and each audited candidate's feasible fraction."""
    profile = outcome.profile
    if profile is None:
        return empty_figure("no profile (profile.steps = 0)")
    k = DESIGN_VARIABLES.index(profile.variable)
    fractions = [(float(outcome.solution(a).z[k]), a.feasible_fraction) for a in outcome.audits]
    return profile_figure(profile, outcome.params.profile.near_optimal, selected=float(outcome.report.z[k]), feasible_fractions=fractions)


def profile_notes(outcome: SizingOutcome) -> dict[str, str]:
    """What the profile and the selection among its designs say, for the profiled variable's comparison row."""
    profile, settings = outcome.profile, outcome.params.profile
    if profile is None:
        return {}
    symbol = GEOMETRY_SYMBOLS[profile.variable]
    low, high = profile.near_optimal_interval(settings.near_optimal)
    parts = [f"J is within {settings.near_optimal:.1%} of its optimum for {symbol} in [{low:.4g}, {high:.4g}] m (the other variables re-optimised; profile.csv)."]
    parts.append(selection_note(outcome, symbol))
    reference = profile.reference
    if reference is not None and reference.solution.feasible:
        o = reference.solution.outputs
        z = dict(zip(DESIGN_VARIABLES, reference.solution.z))
        parts.append(
            f"At the thesis' {symbol} = {reference.value:.4g} m, J is {profile.rise(reference):+.3%} above the optimum, with V_sink "
            f"{o['sink_mps']:.4f} m/s, m {1000 * o['mass_kg']:.1f} g, b_H {z['htail_span_m']:.4f} m, h_V {z['vtail_height_m']:.4f} m."
        )
        for e in outcome.reference_sensitivities or []:
            if e.output == "sink_mps":
                parts.append(f"There the sink's sensitivity to {symbol} is {e.value:+.4f} (Table 5.2: {SENSITIVITIES[e.parameter][e.output]:+.3f}).")
    return {symbol: " ".join(p for p in parts if p)}


def selection_note(outcome: SizingOutcome, symbol: str) -> str:
    """Why the selected design is not the best optimum, when it is not."""
    chosen = outcome.solution(outcome.selected)
    optima = [a for a in outcome.audits if outcome.solution(a).origin == "multistart"]
    if chosen.origin == "multistart" or not optima:
        return ""
    best = min(optima, key=lambda a: a.objective)
    value = chosen.z[DESIGN_VARIABLES.index(outcome.params.profile.variable)]
    return (
        f"The robust ranking (Algorithm E.2) chose the profiled design {symbol} = {value:.4g} m, "
        f"{outcome.selected.feasible_fraction:.0%} of scenarios feasible and tail sink {outcome.selected.tail_sink_mps:.4f} m/s, "
        f"over the optimum's {best.feasible_fraction:.0%} and {best.tail_sink_mps:.4f} m/s, at J {chosen.objective / best.objective - 1:+.3%}."
    )


def feasibility_note(outcome: SizingOutcome) -> str:
    counts = outcome.failure_counts()
    if not counts:
        return ""
    parts = ", ".join(f"{reason} ({count})" for reason, count in sorted(counts.items(), key=lambda kv: -kv[1]))
    return f"Scenarios fail on: {parts}."


def _html_table(title: str, path, columns: list[str]) -> str:
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    head = "".join(f"<th>{html.escape(c)}</th>" for c in columns)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(_fmt(c, row.get(c, '')))}</td>" for c in columns) + "</tr>" for row in rows)
    return f"<h3>{html.escape(title)}</h3>\n<table class='nausicaa'><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _fmt(column: str, text: str) -> str:
    try:
        value = float(text)
    except ValueError:
        return text
    if math.isnan(value):
        return ""
    return f"{value:+.1%}" if column == "relative_difference" else f"{value:.4g}"
