"""Fitted surrogates as files, and continuous fields built from them.

``surrogates.json`` (schema ``SurrogateSet``) holds, per layout, the per-plane
parameters and selected settings of the parametric models, the GP's kernel,
hyper-parameters and training set (so a GP can be rebuilt exactly), the metrics
and the tabulation errors. ``fields.npz`` holds the lattices of the continuous
field: the empirical sigma_i and the GP residual mean and standard deviation.
``load_field(folder, layout, model)`` turns the two into an UpdraftField.
"""

from __future__ import annotations

import io
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydantic import BaseModel, ConfigDict
from scipy.spatial import cKDTree

from nausicaa.arena.geometry import HALL, NET_VOLUME
from nausicaa.updraft.annular import FitSettings, RingModel
from nausicaa.updraft.field import Lattice, UpdraftField, full_parameters, parameter_table
from nausicaa.updraft.fit import MODELS, LayoutData, LayoutFit, harmonic_order
from nausicaa.updraft.gp import FittedGP, GPInputs, gp_with_params, residual_inputs
from nausicaa.updraft.height import HeightInterpolant

SCHEMA_VERSION = 1


class TableSettings(BaseModel):
    """Lattice steps (x, y, z_fan) of the tabulated parts of the field, and the error check."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    sigma_step_m: tuple[float, float, float] = (0.05, 0.05, 0.05)
    gp_mean_step_m: tuple[float, float, float] = (0.1, 0.1, 0.05)
    gp_std_step_m: tuple[float, float, float] = (0.2, 0.2, 0.1)
    error_points: int = 4000


# -- schema of surrogates.json ----------------------------------------------------------------


class PlaneParameters(BaseModel):
    plane: str
    z_fan_m: float
    theta: list[float]


class ParametricSurrogate(BaseModel):
    model: str
    parameter_names: list[str]
    settings: FitSettings
    planes: list[PlaneParameters]


class GPSurrogate(BaseModel):
    inputs: str = "polar"  # "polar" (eq. 4.15) or "polar_fan" (and the nearest fan's centre)
    kernel: str
    alpha_scale: float
    standardise_target: bool
    log_params: list[float]
    hyperparameters: dict[str, float | list[float]]
    log_marginal_likelihood: float
    features: list[list[float]]  # raw inputs of the training points (r, cos, sin, z_fan[, x_fan, y_fan])
    owner: list[int] | None = None  # the survey point of each row of features (GPInputs); None: one row per point
    weight: list[float] | None = None
    residual: list[float]
    sigma: list[float]


class TabulationError(BaseModel):
    """|tabulated - exact| of the GP residual at random points of the lattice volume and at the survey points."""

    mean_rms_mps: float
    mean_p99_mps: float
    mean_max_mps: float
    mean_max_at_survey_points_mps: float
    std_rms_mps: float
    std_max_mps: float
    n_points: int


class MetricRow(BaseModel):
    sae: float
    wrmse: float
    sae_lpo: float
    wrmse_lpo: float


class LayoutSurrogates(BaseModel):
    model_config = ConfigDict(extra="forbid")

    layout: str
    fans: list[tuple[float, float]]
    outlet_height_m: float
    planes: list[tuple[str, float]]
    sigma_source: str
    parametric: dict[str, ParametricSurrogate]
    gp: GPSurrogate
    metrics: dict[str, dict[str, MetricRow]]  # model -> plane or "total" -> metrics
    tabulation: TabulationError


class SurrogateSet(BaseModel):
    model_config = ConfigDict(extra="forbid")

    schema_version: int = SCHEMA_VERSION
    models: list[str] = list(MODELS)
    layouts: dict[str, LayoutSurrogates]


# -- lattices ---------------------------------------------------------------------------------


def lattice_extent(data: LayoutData) -> tuple[np.ndarray, np.ndarray]:
    """From the lowest plane to the net ceiling (or the top plane) over the survey footprint, in z_fan."""
    lo = np.array([data.xy[:, 0].min(), data.xy[:, 1].min(), data.plane_heights.min()])
    top = max(NET_VOLUME.hi[2] - data.outlet_height_m, data.plane_heights.max())
    hi = np.array([data.xy[:, 0].max(), data.xy[:, 1].max(), top])
    return lo, hi


def sigma_lattice(data: LayoutData, step) -> Lattice:
    """sigma_i of the nearest survey point on each plane, then the height interpolant between planes."""
    lo, hi = lattice_extent(data)
    origin, step, (xs, ys, zs) = Lattice.spanning(lo, hi, step)
    nodes = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    maps = []
    for plane, _ in data.planes:
        rows = data.rows(plane)
        nearest = cKDTree(data.xy[rows]).query(nodes)[1]
        maps.append(data.sigma[rows][nearest].reshape(len(xs), len(ys)))
    values = HeightInterpolant(data.plane_heights, np.asarray(maps))(zs)  # (nz, nx, ny)
    values = np.maximum(values, float(np.min(data.sigma)))
    return Lattice(origin, step, np.ascontiguousarray(np.moveaxis(values, 0, -1), dtype=np.float32))


def gp_lattices(fit: LayoutFit, settings: TableSettings, seed: int) -> tuple[Lattice, Lattice, TabulationError]:
    data = fit.data
    lo, hi = lattice_extent(data)
    mean = _tabulate(lambda p: fit.gp_residual(p[:, :2], p[:, 2]), lo, hi, settings.gp_mean_step_m)
    std = _tabulate(lambda p: fit.gp_residual(p[:, :2], p[:, 2], return_std=True)[1], lo, hi, settings.gp_std_step_m)
    rng = np.random.default_rng(seed)
    points = rng.uniform(lo, hi, size=(settings.error_points, 3))
    exact_mean, exact_std = fit.gp_residual(points[:, :2], points[:, 2], return_std=True)
    mean_error = np.abs(mean(points[:, 0], points[:, 1], points[:, 2]) - exact_mean)
    std_error = np.abs(std(points[:, 0], points[:, 1], points[:, 2]) - exact_std)
    survey = np.abs(mean(data.xy[:, 0], data.xy[:, 1], data.z_fan) - fit.gp_residual(data.xy, data.z_fan))
    error = TabulationError(
        mean_rms_mps=float(np.sqrt(np.mean(mean_error**2))),
        mean_p99_mps=float(np.quantile(mean_error, 0.99)),
        mean_max_mps=float(mean_error.max()),
        mean_max_at_survey_points_mps=float(survey.max()),
        std_rms_mps=float(np.sqrt(np.mean(std_error**2))),
        std_max_mps=float(std_error.max()),
        n_points=settings.error_points,
    )
    return mean, std, error


def _tabulate(function, lo, hi, step) -> Lattice:
    """`function` of (N, 3) points (x, y, z_fan) on the nodes of a lattice."""
    origin, step, (xs, ys, zs) = Lattice.spanning(lo, hi, step)
    grid = np.stack(np.meshgrid(xs, ys, zs, indexing="ij"), axis=-1).reshape(-1, 3)
    values = function(grid)
    return Lattice(origin, step, np.ascontiguousarray(values.reshape(len(xs), len(ys), len(zs)), dtype=np.float32))


# -- from a fit to files ----------------------------------------------------------------------


@dataclass
class LayoutTables:
    sigma: Lattice
    gp_mean: Lattice
    gp_std: Lattice


def tabulate(fit: LayoutFit, settings: TableSettings, seed: int = 0) -> tuple[LayoutTables, TabulationError]:
    """The lattices of one layout's field and the GP tabulation error."""
    gp_mean, gp_std, error = gp_lattices(fit, settings, seed)
    return LayoutTables(sigma=sigma_lattice(fit.data, settings.sigma_step_m), gp_mean=gp_mean, gp_std=gp_std), error


def describe_layout(fit: LayoutFit, tabulation: TabulationError, standardise_target: bool) -> LayoutSurrogates:
    data = fit.data
    parametric = {}
    for model, (settings, thetas) in fit.parametric.items():
        ring = fit.ring_model(model)
        parametric[model] = ParametricSurrogate(
            model=model,
            parameter_names=ring.names(),
            settings=settings,
            planes=[PlaneParameters(plane=p, z_fan_m=z, theta=theta.tolist()) for (p, z), theta in zip(data.planes, thetas)],
        )
    residual = data.w - fit.in_sample["harmonic"]
    inputs = residual_inputs(data.xy, data.z_fan, data.centres, fit.gp_inputs)
    gp = GPSurrogate(
        inputs=fit.gp_inputs,
        kernel=fit.gp_kernel,
        alpha_scale=fit.gp_alpha_scale,
        standardise_target=standardise_target,
        log_params=fit.gp.log_params.tolist(),
        hyperparameters=fit.gp.hyperparameters(),
        log_marginal_likelihood=fit.gp.log_likelihood,
        features=inputs.x.tolist(),
        owner=inputs.owner.tolist(),
        weight=inputs.weight.tolist(),
        residual=residual.tolist(),
        sigma=data.sigma.tolist(),
    )
    table = fit.metric_table()
    return LayoutSurrogates(
        layout=data.name,
        fans=[tuple(c) for c in data.centres.tolist()],
        outlet_height_m=data.outlet_height_m,
        planes=[(p, z) for p, z in data.planes],
        sigma_source=data.sigma_source,
        parametric=parametric,
        gp=gp,
        metrics={model: {plane: MetricRow(**row) for plane, row in rows.items()} for model, rows in table.items()},
        tabulation=tabulation,
    )


def write_npz(path: Path, arrays: dict[str, np.ndarray]) -> Path:
    """An .npz whose bytes depend only on the arrays (fixed zip timestamps), so artefact ids are stable."""
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for name in sorted(arrays):
            buffer = io.BytesIO()
            np.lib.format.write_array(buffer, np.asarray(arrays[name]), allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            archive.writestr(info, buffer.getvalue())
    return path


def lattice_arrays(layout: str, tables: LayoutTables) -> dict[str, np.ndarray]:
    arrays = {}
    for name in ("sigma", "gp_mean", "gp_std"):
        lattice = getattr(tables, name)
        arrays[f"{layout}.{name}.origin"] = lattice.origin
        arrays[f"{layout}.{name}.step"] = lattice.step
        arrays[f"{layout}.{name}.values"] = lattice.values
    return arrays


# -- from files to a field --------------------------------------------------------------------


def build_field(layout: LayoutSurrogates, model: str, tables: LayoutTables) -> UpdraftField:
    """The continuous field of one model: "plume", "annular", "harmonic" or "gp" (harmonic + GP residual)."""
    if model not in MODELS:
        raise ValueError(f"unknown model {model!r}; expected one of {', '.join(MODELS)}")
    base = "harmonic" if model == "gp" else model
    surrogate = layout.parametric[base]
    centres = np.asarray(layout.fans, dtype=float)
    ring = RingModel.named(base, centres, harmonic_order(surrogate.settings, base))
    thetas = np.array([plane.theta for plane in surrogate.planes])
    z_planes = np.array([plane.z_fan_m for plane in surrogate.planes])
    z_top = HALL.hi[2] - layout.outlet_height_m
    z0, dz, table = parameter_table(z_planes, full_parameters(ring, thetas, ring.order), len(centres), ring.order, z_top)
    return UpdraftField(
        centres=centres,
        order=ring.order,
        outlet_height_m=layout.outlet_height_m,
        param_z0=z0,
        param_dz=dz,
        param_table=table,
        sigma_lattice=tables.sigma,
        residual_mean=tables.gp_mean if model == "gp" else None,
        residual_std=tables.gp_std if model == "gp" else None,
    )


def read_tables(path: Path, layout: str) -> LayoutTables:
    with np.load(path) as archive:
        def lattice(name: str) -> Lattice:
            return Lattice(archive[f"{layout}.{name}.origin"], archive[f"{layout}.{name}.step"], archive[f"{layout}.{name}.values"])

        return LayoutTables(sigma=lattice("sigma"), gp_mean=lattice("gp_mean"), gp_std=lattice("gp_std"))


def load_field(folder: Path | str, layout: str, model: str = "gp") -> UpdraftField:
    """The field of one layout and model from an updraft artefact folder (surrogates.json + fields.npz)."""
    folder = Path(folder)
    surrogates = SurrogateSet.model_validate_json((folder / "surrogates.json").read_text())
    if layout not in surrogates.layouts:
        raise KeyError(f"{folder}: no layout {layout!r}; fitted layouts are {', '.join(surrogates.layouts)}")
    return build_field(surrogates.layouts[layout], model, read_tables(folder / "fields.npz", layout))


def rebuild_gp(surrogate: GPSurrogate) -> FittedGP:
    """The fitted GP from its recorded training set and hyper-parameters (no optimisation)."""
    features = np.asarray(surrogate.features, dtype=float)
    inputs = GPInputs.direct(features)
    if surrogate.owner is not None:
        inputs = GPInputs(features, np.asarray(surrogate.owner, dtype=int), np.asarray(surrogate.weight, dtype=float), len(surrogate.residual))
    return gp_with_params(
        inputs,
        np.asarray(surrogate.residual),
        np.asarray(surrogate.sigma),
        surrogate.kernel,
        surrogate.alpha_scale,
        np.asarray(surrogate.log_params),
        surrogate.standardise_target,
    )


def find_layout(folder: Path | str, fans, tolerance_m: float = 0.3) -> str | None:
    """The fitted layout whose fan centres match `fans` (any order, each within `tolerance_m`); None if none does.

    Tracked fan positions of a flight differ from the surveyed ones by a few centimetres.
    """
    surrogates = SurrogateSet.model_validate_json((Path(folder) / "surrogates.json").read_text())
    wanted = np.asarray(fans, dtype=float).reshape(-1, 2)
    for name, layout in surrogates.layouts.items():
        fitted = np.asarray(layout.fans, dtype=float).reshape(-1, 2)
        if len(fitted) != len(wanted):
            continue
        distance = np.linalg.norm(wanted[:, None, :] - fitted[None, :, :], axis=-1)
        if np.all(distance.min(axis=1) <= tolerance_m) and np.all(distance.min(axis=0) <= tolerance_m):
            return name
    return None
