"""Stage `discover`: trace the calibrated plant's residuals to named effects it lacks, adopt, refit, report."""

from __future__ import annotations

import html
from collections.abc import Sequence
from typing import Any

import numpy as np
from pydantic import BaseModel, Field

from nausicaa.core import Output, Task
from nausicaa.core.errors import InputError, ParamsError
from nausicaa.core.params import StageParams
from nausicaa.discovery.adopt import adoption_yaml, prior_plant, refit
from nausicaa.discovery.attribution import AttributionSettings
from nausicaa.discovery.candidates import Candidate, Library, default_library
from nausicaa.discovery.discover import CandidateResult, Discovery, DiscoverySettings, Evaluation, discover, evaluate
from nausicaa.discovery.figures import coefficient_figure, replay_error_figure, residual_figure
from nausicaa.discovery.residuals import AXES, Differentiation, measure_motions
from nausicaa.dynamics.plant import PlantParams
from nausicaa.flight.records import ThrowRecord, read_mcap
from nausicaa.lab.task import Throws
from nausicaa.sysid.replay import CHANNELS
from nausicaa.sysid.task import CalibrationSummary, SysidParams, SystemIdentification


BOLD = ' style="font-weight:bold"'


class DiscoverParams(StageParams):
    differentiation: Differentiation = Differentiation()
    attribution: AttributionSettings = AttributionSettings()
    candidates: list[Candidate] | None = Field(None, description="the candidate library; None: the default library")
    extra_candidates: list[Candidate] = Field(default_factory=list, description="added to the library")
    min_heldout_improvement: float = Field(0.05, gt=0.0, lt=1.0, description="fall of the held-out replay error "
                                           "(median over throws, fraction of the calibrated plant's) an effect must bring")
    heldout_alpha: float = Field(0.05, gt=0.0, lt=1.0, description="level of the Wilcoxon test of that gain")
    max_found: int = Field(5, ge=1)
    refine_iterations: int = Field(4, ge=0)
    refit: bool = Field(True, description="recalibrate with sysid's Calibrator, the found effects in its prior")
    figure_throws: int = Field(3, ge=1, description="held-out throws shown in the residual figure")

    def library(self) -> Library:
        candidates = list(self.candidates) if self.candidates is not None else list(default_library().candidates)
        try:
            return Library(candidates=tuple(candidates + list(self.extra_candidates)))
        except ValueError as exc:
            raise ParamsError(f"candidates: {exc}") from None

    def settings(self, sysid: SysidParams) -> DiscoverySettings:
        return DiscoverySettings(differentiation=self.differentiation, attribution=self.attribution,
                                 library=self.library(), min_heldout_improvement=self.min_heldout_improvement,
                                 heldout_alpha=self.heldout_alpha, max_found=self.max_found, refine_iterations=self.refine_iterations,
                                 weights=sysid.calibration.weights)


class CandidateRow(BaseModel):
    name: str
    unit: str
    excited: bool
    selected: bool
    coefficient: float | None
    low: float | None
    high: float | None
    p_value: float | None
    q_value: float | None
    variance_explained: float | None
    rank: int
    heldout_improvement: float | None
    heldout_p: float | None
    marginal_improvement: float | None
    marginal_p: float | None
    found: bool
    note: str


class Errors(BaseModel):
    replay_error: float | None = Field(description="median over held-out throws of the per-throw replay objective")
    replay_score: float | None = Field(description="mean over held-out throws (sysid's held-out score)")
    equation_rms: dict[str, float | None]
    table_f8: dict[str, float | None]


class FoundEffect(BaseModel):
    name: str
    effect: dict[str, Any]
    coefficient: float
    low: float
    high: float
    unit: str


class DiscoveryReport(BaseModel):
    """effects.json."""

    plant_artefact: str
    found: list[FoundEffect]
    candidates: list[CandidateRow]
    before: Errors
    found_only: Errors = Field(description="the calibrated plant plus the found effects, before any refit")
    after: Errors
    refit: bool
    refit_note: str = ""
    noise: dict[str, float]
    train: list[str]
    heldout: list[str]
    skipped: dict[str, str]
    settings: dict[str, Any]


class Discover(Task):
    Params = DiscoverParams
    inputs = {"sysid": SystemIdentification, "throws": Throws}
    outputs = (
        Output("effects.json", schema=DiscoveryReport, description="found effects, every candidate's evidence, "
               "errors before and after"),
        Output("candidates.csv", description="one row per candidate: coefficient, interval, q, variance explained, "
               "held-out improvement, found"),
        Output("adopt.yaml", description="the params patch for params/sysid.yaml that adopts the found effects"),
        Output("residuals.csv", description="equation error per valid sample, before and after, every throw used"),
        Output("replay_errors.csv", description="output error: replay minus flight per channel over time, held-out"),
        Output("residuals.png", figure=True, description="equation error of a few held-out throws before and after"),
        Output("coefficients.png", figure=True, description="the leading candidates' coefficients with intervals"),
        Output("replay_errors.png", figure=True, description="held-out replay error per channel, before and after"),
    )
    code = ("nausicaa.sysid", "nausicaa.dynamics", "nausicaa.flight")

    def run(self, params: DiscoverParams, inputs, ctx) -> dict[str, Any]:
        sysid = inputs["sysid"]
        plant = sysid.json("plant.json", PlantParams)
        calibration = sysid.json("calibration.json", CalibrationSummary)
        sysid_params = SysidParams.model_validate(sysid.manifest.params or {})
        records = read_mcap(inputs["throws"].file("throws.mcap"))
        train, heldout, excluded = split_records(records, calibration, str(inputs["throws"].path))
        settings = params.settings(sysid_params)
        try:
            discovery = discover(plant, train, heldout, settings, progress=ctx.log)
        except ValueError as exc:
            raise InputError(f"{inputs['throws'].path}: {exc}") from None
        discovery.skipped.update(excluded)
        after, note = after_adoption(params, discovery, plant, calibration, sysid_params, records, heldout, settings)
        ctx.log(note)
        report = build_report(discovery, after, params, sysid.id, note, train, heldout)
        ctx.write_json("effects.json", report)
        ctx.write_csv("candidates.csv", [row.model_dump() for row in report.candidates])
        existing = list((sysid_params.plant or {}).get("effects", []))
        ctx.path("adopt.yaml").write_text(adoption_yaml(discovery.found_specs, existing, f"from sysid {sysid.id[:19]}"))
        ctx.write_csv("residuals.csv", residual_rows(discovery, after))
        ctx.write_csv("replay_errors.csv", replay_rows(discovery.before, after))
        ctx.save_figure("residuals.png", residual_figure(discovery.before.errors, after.errors,
                                                         "equation error, held-out throws", params.figure_throws))
        ctx.save_figure("coefficients.png", coefficient_figure(discovery.candidates, "candidate coefficients "
                                                               "(bootstrap intervals over throws)"))
        ctx.save_figure("replay_errors.png", replay_error_figure(discovery.before.replays, after.replays,
                                                                 "held-out replay error"))
        return metrics(discovery, after, len(train), len(heldout))

    @classmethod
    def report_html(cls, artefact) -> str:
        report = artefact.json("effects.json", DiscoveryReport)
        rows = "".join(
            f"<tr{BOLD if r.found else ''}><td>{r.rank}</td><td>{html.escape(r.name)}</td>"
            f"<td>{_fmt(r.coefficient)} {html.escape(r.unit)}</td><td>[{_fmt(r.low)}, {_fmt(r.high)}]</td>"
            f"<td>{_pct(r.variance_explained)}</td><td>{_pct(r.heldout_improvement)} (p {_fmt(r.heldout_p)})</td>"
            f"<td>{_fmt(r.p_value)} / {_fmt(r.q_value)}</td><td>{'yes' if r.found else ''}</td></tr>"
            for r in sorted(report.candidates, key=lambda r: r.rank) if r.excited
        )
        candidates = ("<h3>Candidate effects</h3><table><tr><th>rank</th><th>candidate</th><th>coefficient</th>"
                      "<th>interval</th><th>variance explained</th><th>held-out improvement</th><th>p / q</th>"
                      f"<th>found</th></tr>{rows}</table>")
        replay = (f"<tr><td>replay error (median over throws)</td><td>{_fmt(report.before.replay_error)}</td>"
                  f"<td>{_fmt(report.after.replay_error)}</td></tr>")
        axes = "".join(f"<tr><td>{a}</td><td>{_fmt(report.before.equation_rms.get(a))}</td>"
                       f"<td>{_fmt(report.after.equation_rms.get(a))}</td></tr>" for a in AXES)
        f8 = "".join(f"<tr><td>{html.escape(k)}</td><td>{_fmt(v)}</td><td>{_fmt(report.after.table_f8.get(k))}</td></tr>"
                     for k, v in report.before.table_f8.items())
        errors = ("<h3>Held-out errors before and after</h3><table><tr><th>equation-error RMS</th><th>before</th>"
                  f"<th>after</th></tr>{axes}</table><table><tr><th>replay (Table F.8)</th><th>before</th>"
                  f"<th>after</th></tr>{replay}{f8}</table><p>{html.escape(report.refit_note)}</p>")
        return candidates + errors


def after_adoption(params: DiscoverParams, discovery: Discovery, plant: PlantParams, calibration: CalibrationSummary,
                   sysid_params: SysidParams, records, heldout, settings: DiscoverySettings) -> tuple[Evaluation, str]:
    """The held-out errors after adoption: refitted with sysid's Calibrator, or the found effects alone."""
    if not discovery.found:
        return discovery.after, "nothing found: the plant is unchanged"
    if not params.refit:
        return discovery.after, "refit off: after = the calibrated plant plus the found effects"
    prior = prior_plant(plant, calibration.estimates, sysid_params.parameters)
    try:
        refitted = refit(prior, discovery.found_specs, records, sysid_params.calibration, sysid_params.parameters)
    except ValueError as exc:
        return discovery.after, f"refit failed ({exc}); after = the calibrated plant plus the found effects"
    held = {r.id for r in refitted.heldout + refitted.pulse_heldout}
    note = "refitted with sysid's Calibrator, the found effects in its prior"
    if held != set(calibration.heldout + calibration.pulse_heldout):
        note += "; WARNING: the refit's held-out split differs from sysid's"
    motions, _ = measure_motions(heldout, settings.differentiation)
    return evaluate(refitted.plant, motions, heldout, settings), note


def split_records(records: Sequence[ThrowRecord], calibration: CalibrationSummary, source: str
                  ) -> tuple[list[ThrowRecord], list[ThrowRecord], dict[str, str]]:
    """sysid's training and held-out records (neutral and pulse), still-air throws only."""
    by_id = {r.id: r for r in records}
    wanted = {"train": calibration.train + calibration.pulse_train,
              "heldout": calibration.heldout + calibration.pulse_heldout}
    missing = sorted(i for ids in wanted.values() for i in ids if i not in by_id)
    if missing:
        raise InputError(f"{source}: the throws artefact lacks {len(missing)} record(s) sysid's calibration.json "
                         f"names (e.g. {missing[0]}); re-run sysid on these throws")
    excluded, split = {}, {}
    for name, ids in wanted.items():
        split[name] = []
        for i in ids:
            if by_id[i].fan_layout:
                excluded[i] = "flown through fans: discovery assumes still air"
            else:
                split[name].append(by_id[i])
    return split["train"], split["heldout"], excluded


def _finite(value) -> float | None:
    return float(value) if value is not None and value == value and abs(value) != float("inf") else None


def _errors(evaluation: Evaluation) -> Errors:
    return Errors(replay_error=_finite(evaluation.replay_error), replay_score=_finite(evaluation.replay_score),
                  equation_rms={k: _finite(v) for k, v in evaluation.equation_rms.items()},
                  table_f8={k: _finite(v) for k, v in evaluation.table_f8.items()})


def _row(r: CandidateResult) -> CandidateRow:
    return CandidateRow(name=r.name, unit=r.unit, excited=r.excited, selected=r.selected,
                        coefficient=_finite(r.coefficient), low=_finite(r.low), high=_finite(r.high),
                        p_value=_finite(r.p_value), q_value=_finite(r.q_value),
                        variance_explained=_finite(r.variance_explained), rank=r.rank,
                        heldout_improvement=_finite(r.heldout_improvement), heldout_p=_finite(r.heldout_p),
                        marginal_improvement=_finite(r.marginal_improvement), marginal_p=_finite(r.marginal_p),
                        found=r.found, note=r.note)


def build_report(discovery: Discovery, after: Evaluation, params: DiscoverParams, plant_id: str, note: str,
                 train, heldout) -> DiscoveryReport:
    library = params.library()
    found = [FoundEffect(name=name, effect=library[name].spec(value), coefficient=value,
                         low=discovery.candidate(name).low, high=discovery.candidate(name).high,
                         unit=library[name].unit) for name, value in discovery.found.items()]
    noise = dict(zip(AXES, (float(v) for v in discovery.noise)))
    return DiscoveryReport(
        plant_artefact=plant_id, found=found, candidates=[_row(r) for r in discovery.ranked],
        before=_errors(discovery.before), found_only=_errors(discovery.after), after=_errors(after),
        refit=params.refit and bool(discovery.found), refit_note=note, noise=noise,
        train=[r.id for r in train], heldout=[r.id for r in heldout], skipped=discovery.skipped,
        settings={"fdr": params.attribution.fdr, "min_heldout_improvement": params.min_heldout_improvement,
                  "heldout_alpha": params.heldout_alpha,
                  "bootstrap_draws": params.attribution.bootstrap_draws, "candidates": len(library)},
    )


def metrics(discovery: Discovery, after: Evaluation, n_train: int, n_heldout: int) -> dict[str, Any]:
    top = {r.name for r in discovery.ranked[:5] if r.excited} | set(discovery.found)
    return {
        "found": list(discovery.found),
        "coefficients": {r.name: {"value": _finite(r.coefficient), "low": _finite(r.low), "high": _finite(r.high)}
                         for r in discovery.ranked if r.name in top},
        "heldout_replay_error_before": _finite(discovery.before.replay_error),
        "heldout_replay_error_after": _finite(after.replay_error),
        "heldout_score_before": _finite(discovery.before.replay_score),
        "heldout_score_after": _finite(after.replay_score),
        "equation_rms_before": {k: _finite(v) for k, v in discovery.before.equation_rms.items()},
        "equation_rms_after": {k: _finite(v) for k, v in after.equation_rms.items()},
        "n_train": n_train,
        "n_heldout": n_heldout,
        "n_candidates": len(discovery.candidates),
    }


def residual_rows(discovery: Discovery, after: Evaluation) -> list[dict]:
    """Every valid sample of every throw used: equation error before and after (held-out: after the refit)."""
    pairs = [("train", b, a) for b, a in zip(discovery.train_errors, discovery.train_after)]
    pairs += [("heldout", b, a) for b, a in zip(discovery.before.errors, after.errors)]
    rows = []
    for split, before, later in pairs:
        for k in np.flatnonzero(before.valid):
            row = {"id": before.id, "split": split, "t_s": round(float(before.motion.t[k]), 6)}
            row.update({f"{a}_before": float(before.residual[k, i]) for i, a in enumerate(AXES)})
            row.update({f"{a}_after": float(later.residual[k, i]) for i, a in enumerate(AXES)})
            rows.append(row)
    return rows


def replay_rows(before: Evaluation, after: Evaluation) -> list[dict]:
    rows = []
    for b, a in zip(before.replays, after.replays):
        eb, ea = b.errors, a.errors
        for k, t in enumerate(a.record.t_s):
            row = {"id": a.record.id, "t_s": float(t)}
            row.update({f"e_{c}_before": _finite(eb[k, i]) for i, c in enumerate(CHANNELS)})
            row.update({f"e_{c}_after": _finite(ea[k, i]) for i, c in enumerate(CHANNELS)})
            rows.append(row)
    return rows


def _fmt(value) -> str:
    return "—" if value is None else f"{value:.4g}"


def _pct(value) -> str:
    return "—" if value is None else f"{100 * value:.1f}%"
