"""Stage `sysid`: calibrate theta_aero on launch records (Algorithms F.1, F.2) and report held-out replay (Table F.8)."""

from __future__ import annotations

import html
from typing import Any

from pydantic import BaseModel, Field

from nausicaa.airframe.task import Airframe
from nausicaa.core import Output, Task
from nausicaa.core.errors import InputError
from nausicaa.core.params import StageParams
from nausicaa.dynamics.plant import PlantParams
from nausicaa.flight.records import read_mcap
from nausicaa.lab.task import Throws
from nausicaa.sysid.calibrate import Calibration, CalibrationSettings, Calibrator, heldout_report
from nausicaa.sysid.figures import replay_overlay
from nausicaa.sysid.metrics import THESIS_TABLE_F8, record_metrics
from nausicaa.sysid.parameters import CalibrationParameter
from nausicaa.sysid.replay import replay


class SysidParams(StageParams):
    calibration: CalibrationSettings = CalibrationSettings()
    parameters: list[CalibrationParameter] | None = Field(None, description="the residual family; default eq. 6.17")
    plant: dict[str, Any] = Field(default_factory=dict, description="nested updates on the airframe's plant")


class CalibrationSummary(BaseModel):
    estimates: dict[str, tuple[float, float]]  # name -> (prior, estimate)
    heldout_before: dict[str, float | None]
    heldout_after: dict[str, float | None]
    thesis_table_f8: dict[str, float]
    train: list[str]
    heldout: list[str]
    pulse_train: list[str]
    pulse_heldout: list[str]
    rejected: dict[str, str]


class SystemIdentification(Task):
    Params = SysidParams
    inputs = {"airframe": Airframe, "throws": Throws}
    outputs = (
        Output("plant.json", schema=PlantParams, description="the calibrated plant every later stage flies"),
        Output("calibration.json", schema=CalibrationSummary, description="estimates, Table F.8 before/after, splits"),
        Output("candidates.csv", description="candidate audit: train and held-out scores, accepted, chosen"),
        Output("heldout.csv", description="per held-out record: Table F.8 quantities before and after"),
        Output("replay_overlay.png", figure=True, description="held-out replays: flight, prior model, calibrated"),
    )
    code = ("nausicaa.dynamics", "nausicaa.flight")

    def run(self, params: SysidParams, inputs, ctx) -> dict[str, Any]:
        airframe = inputs["airframe"]
        base = PlantParams.from_airframe(airframe.file("mass_properties.json"), airframe.file("strips.json"), **params.plant)
        records = read_mcap(inputs["throws"].file("throws.mcap"))
        if not records:
            raise InputError(f"{inputs['throws'].path}: the throws artefact holds no usable launch record")
        calibrator = Calibrator(base, params.calibration, params.parameters)
        ticks = iter(ctx.progress(range(calibrator.planned_fits), calibrator.planned_fits, "sysid candidate fits"))
        calibrator.on_fit = lambda candidate: next(ticks, None)
        try:
            calibration = calibrator.calibrate(records)
        except ValueError as exc:
            raise InputError(f"{inputs['throws'].path}: {exc}") from None
        for _ in ticks:  # surfaces without pulse launches are not fitted: finish the bar
            pass
        before, after = heldout_report(calibration, params.calibration.weights)
        ctx.write_json("plant.json", calibration.plant)
        ctx.write_json("calibration.json", summary(calibration, before, after))
        ctx.write_csv("candidates.csv", [c.row() for c in calibration.candidates])
        ctx.write_csv("heldout.csv", heldout_rows(calibration))
        prior_replays = replay(calibration.heldout, calibration.prior_plant)
        fitted_replays = replay(calibration.heldout, calibration.plant)
        ctx.save_figure("replay_overlay.png", replay_overlay(prior_replays, fitted_replays, "held-out neutral launches"))
        ctx.log(f"{len(calibration.train)} train, {len(calibration.heldout)} held-out neutral; "
                f"{len(calibration.pulse_train)} + {len(calibration.pulse_heldout)} pulse; "
                f"held-out score {before['heldout_score']:.3g} -> {after['heldout_score']:.3g}")
        return {
            **{key: after[key] for key in ("heldout_score", "dx_mae_m", "dy_mae_m", "alt_loss_mae_m", "sink_mae_mps",
                                           "roll_mae_deg", "pitch_mae_deg", "yaw_mae_deg")},
            "heldout_score_before": before["heldout_score"],
            "n_train": len(calibration.train) + len(calibration.pulse_train),
            "n_heldout": len(calibration.heldout) + len(calibration.pulse_heldout),
            "n_rejected": len(calibration.rejected) + _rejected_upstream(inputs["throws"]),
        }

    @classmethod
    def report_html(cls, artefact) -> str:
        data = artefact.json("calibration.json", CalibrationSummary)
        rows = "".join(
            f"<tr><td>{html.escape(k)}</td><td>{_fmt(data.heldout_before.get(k))}</td>"
            f"<td>{_fmt(data.heldout_after.get(k))}</td><td>{_fmt(v)}</td></tr>"
            for k, v in data.thesis_table_f8.items()
        )
        table = ("<h3>Held-out replay (Table F.8)</h3><table><tr><th>metric</th><th>prior model</th>"
                 f"<th>calibrated</th><th>thesis</th></tr>{rows}</table>")
        moved = "".join(f"<tr><td>{html.escape(k)}</td><td>{a:.5g}</td><td>{b:.5g}</td></tr>"
                        for k, (a, b) in data.estimates.items() if abs(a - b) > 1e-12)
        return table + f"<h3>Parameters moved</h3><table><tr><th>parameter</th><th>prior</th><th>estimate</th></tr>{moved}</table>"


def summary(calibration: Calibration, before: dict, after: dict) -> CalibrationSummary:
    ids = lambda records: [r.id for r in records]  # noqa: E731
    return CalibrationSummary(
        estimates=calibration.estimates,
        heldout_before={k: _finite(v) for k, v in before.items()},
        heldout_after={k: _finite(v) for k, v in after.items()},
        thesis_table_f8=THESIS_TABLE_F8,
        train=ids(calibration.train), heldout=ids(calibration.heldout),
        pulse_train=ids(calibration.pulse_train), pulse_heldout=ids(calibration.pulse_heldout),
        rejected={r.id: r.reason for r in calibration.rejected},
    )


def heldout_rows(calibration: Calibration) -> list[dict]:
    records = calibration.heldout + calibration.pulse_heldout
    rows = []
    for prior, fitted in zip(replay(records, calibration.prior_plant), replay(records, calibration.plant)):
        row = {"id": fitted.record.id, "session": fitted.record.session, "case": fitted.record.case}
        row.update({f"{k}_before": v for k, v in record_metrics(prior).items()})
        row.update({f"{k}_after": v for k, v in record_metrics(fitted).items()})
        rows.append(row)
    return rows


def _rejected_upstream(throws) -> int:
    return int(throws.metrics.get("rejected", 0) or 0)


def _finite(value: float) -> float | None:
    return value if value == value and abs(value) != float("inf") else None


def _fmt(value) -> str:
    return "—" if value is None else f"{value:.4g}"
