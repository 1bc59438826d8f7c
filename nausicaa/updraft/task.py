"""Stage `updraft`: the fluctuation field and the four updraft surrogates per fan layout (thesis ch. 4, App. D)."""

from __future__ import annotations

import csv
import html
from typing import Any, ClassVar

from pydantic import Field

from nausicaa.core import Output, Task
from nausicaa.core.parallel import pool_map
from nausicaa.core.params import StageParams
from nausicaa.lab.task import Measurements
from nausicaa.updraft.figures import errors_figure, fluctuation_figure, maps_figure
from nausicaa.updraft.fit import MODELS, FitConfig, GPSearch, LayoutFit, ParametricSearch, fit_layouts
from nausicaa.updraft.fluctuation import FluctuationSettings
from nausicaa.updraft.measurements import GRID_FILE, read_measurements
from nausicaa.updraft.reference import TABLE_4_1
from nausicaa.updraft.surrogates import SurrogateSet, TableSettings, describe_layout, lattice_arrays, tabulate, write_npz

METRIC_COLUMNS = ("layout", "model", "plane", "z_fan_m", "sae", "wrmse", "sae_lpo", "wrmse_lpo")
SEARCH_COLUMNS = ("layout", "model", "loss", "f_scale", "gamma", "inputs", "kernel", "alpha_scale", "sae", "wrmse", "train_wrmse", "tied", "score", "selected")


class UpdraftParams(StageParams):
    search: ParametricSearch = ParametricSearch()
    gp: GPSearch = GPSearch()
    fluctuation: FluctuationSettings = FluctuationSettings()
    tables: TableSettings = TableSettings()
    seed: int = 0
    workers: int = Field(2, ge=1, le=2, description="processes for independent fits (the machine has 2 cores)")

    def fit_config(self) -> FitConfig:
        return FitConfig(search=self.search, gp=self.gp, fluctuation=self.fluctuation, seed=self.seed)


class UpdraftFit(Task):
    Params = UpdraftParams
    inputs: ClassVar[dict] = {"measurements": Measurements}
    outputs = (
        Output("surrogates.json", schema=SurrogateSet, description="per-plane parameters, GP, metrics and tabulation error per layout"),
        Output("metrics.csv", description="SAE and WRMSE per layout, model and plane: in-sample and leave-one-plane-out"),
        Output("search.csv", description="every candidate of the recorded search (gp rows: errors on held-out planes), selected ones marked"),
        Output("fields.npz", description="lattices of the continuous field: sigma_i, GP residual mean and std"),
        Output("maps.png", figure=True, description="measured and fitted mean w on every plane"),
        Output("errors.png", figure=True, description="per-height SAE and WRMSE (Figs 4.11-4.12) and their leave-one-plane-out values"),
        Output("fluctuation.png", figure=True, description="the fluctuation field sigma_i with its annuli"),
    )

    def run(self, params: UpdraftParams, inputs: dict, ctx) -> dict[str, Any]:
        measurements = read_measurements(inputs["measurements"].file(GRID_FILE).parent)
        mapper = pool_map(params.workers, ctx.progress)
        fits = fit_layouts(measurements, params.fit_config(), mapper)
        tabulated = mapper(_tables_job, [(fit, params) for fit in fits.values()], "tabulating fields")
        layouts, arrays = {}, {}
        for (name, fit), (tables, tabulation) in zip(fits.items(), tabulated):
            layouts[name] = describe_layout(fit, tabulation, params.gp.standardise_target)
            arrays.update(lattice_arrays(name, tables))
            ctx.log(_summary(fit, tabulation.mean_rms_mps))
        ctx.write_json("surrogates.json", SurrogateSet(layouts=layouts))
        write_npz(ctx.path("fields.npz"), arrays)
        _write_csv(ctx.path("metrics.csv"), METRIC_COLUMNS, _metric_rows(fits))
        _write_csv(ctx.path("search.csv"), SEARCH_COLUMNS, [_search_row(row) for fit in fits.values() for row in fit.search])
        ctx.save_figure("maps.png", maps_figure(fits))
        ctx.save_figure("errors.png", errors_figure(fits))
        ctx.save_figure("fluctuation.png", fluctuation_figure(fits, params.fluctuation.annulus_width_m))
        return {name: {model: _total(fit, model) for model in MODELS} for name, fit in fits.items()}

    @classmethod
    def report_html(cls, artefact) -> str:
        surrogates = artefact.json("surrogates.json", SurrogateSet)
        parts = []
        for name, layout in surrogates.layouts.items():
            reference = TABLE_4_1.get(name, {})
            rows = []
            for model in MODELS:
                total = layout.metrics[model]["total"]
                thesis = reference.get(model, {})
                rows.append(
                    f"<tr><td>{html.escape(model)}</td><td>{total.sae:.4g}</td><td>{_cell(thesis.get('sae'))}</td>"
                    f"<td>{total.wrmse:.4g}</td><td>{_cell(thesis.get('wrmse'))}</td>"
                    f"<td>{total.sae_lpo:.4g}</td><td>{total.wrmse_lpo:.4g}</td></tr>"
                )
            parts.append(
                f"<h4>{html.escape(name)} (sigma_i: {html.escape(layout.sigma_source)}; GP {html.escape(layout.gp.inputs)} "
                f"{html.escape(layout.gp.kernel)}, "
                f"alpha_scale {layout.gp.alpha_scale:g}; GP table rms error {layout.tabulation.mean_rms_mps:.2g} m/s)</h4>"
                "<table><tr><th>model</th><th>SAE</th><th>SAE thesis</th><th>WRMSE</th><th>WRMSE thesis</th>"
                "<th>SAE, plane left out</th><th>WRMSE, plane left out</th></tr>" + "".join(rows) + "</table>"
            )
        return "".join(parts)


def _tables_job(job: tuple[LayoutFit, UpdraftParams]):
    fit, params = job
    return tabulate(fit, params.tables, params.seed)


def _total(fit: LayoutFit, model: str) -> dict[str, float]:
    return fit.metric_table()[model]["total"]


def _metric_rows(fits: dict[str, LayoutFit]) -> list[dict[str, Any]]:
    rows = []
    for name, fit in fits.items():
        heights = dict(fit.data.planes)
        for model, planes in fit.metric_table().items():
            for plane, values in planes.items():
                rows.append({"layout": name, "model": model, "plane": plane, "z_fan_m": heights.get(plane, ""), **values})
    return rows


def _search_row(row) -> dict[str, Any]:
    values = row.model_dump()
    values["f_scale"] = " ".join(f"{v:g}" for v in row.f_scale)
    values["gamma"] = " ".join(f"{v:g}" for v in row.gamma)
    values["alpha_scale"] = "" if row.alpha_scale is None else row.alpha_scale
    return values


def _write_csv(path, columns, rows) -> None:
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns, lineterminator="\n")
        writer.writeheader()
        for row in rows:
            writer.writerow({key: (repr(value) if isinstance(value, float) else value) for key, value in row.items()})


def _summary(fit: LayoutFit, table_rms: float) -> str:
    totals = fit.metric_table()
    figures = ", ".join(f"{m} SAE {totals[m]['total']['sae']:.4g} WRMSE {totals[m]['total']['wrmse']:.4g}" for m in MODELS)
    settings = fit.parametric["harmonic"][0]
    return (
        f"{fit.data.name}: {figures}; harmonic {settings.loss} f_scale {list(settings.f_scale)}; GP {fit.gp_inputs} {fit.gp_kernel} "
        f"alpha_scale {fit.gp_alpha_scale:g}; sigma_i from {fit.data.sigma_source}; GP table rms error {table_rms:.2g} m/s"
    )


def _cell(value) -> str:
    return "" if value is None else f"{value:.4g}"
