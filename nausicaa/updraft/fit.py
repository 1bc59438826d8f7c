"""Fitting the four surrogates of one fan layout: the recorded search, the GP, the metrics.

The steps, for each layout in the measurements:

1. sigma_i for every survey point (given, or eq. 4.3 from the time series);
2. for each parametric model (plume, annular, harmonic), every candidate setting
   of the search space (robust loss x per-fan-group f_scale x gamma) is fitted on
   every plane from a few starts; the setting with the lowest total
   SAE/SAE_best + WRMSE/WRMSE_best is selected (the thesis selects on "total SAE
   and WRMSE", section 4.3.2) and refitted from more starts;
3. the residual GP's input set (eq. 4.15's polar inputs, or those with the fan's
   centre, blended across the boundaries between fans), kernel and alpha_scale are chosen by grouped cross-validation,
   holding out three planes per fold, on validation WRMSE (near ties, within one
   paired standard error, go to the better fit of the training planes: select_gp);
   the chosen GP is then fitted to every plane's harmonic residual;
4. in-sample and leave-one-plane-out predictions of all four models: for a
   held-out plane the parametric models are interpolated over height from the
   other planes' fits, and the GP is refitted without that plane.

Independent fits are jobs handed to a ``mapper`` (serial, or a process pool);
every job is a pure function of its arguments, so results do not depend on it.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator

from nausicaa.core.parallel import Mapper, serial_map
from nausicaa.updraft import metrics
from nausicaa.updraft.annular import FitSettings, Loss, ModelName, RingModel, fit_plane
from nausicaa.updraft.field import clamp_parameters, full_parameters
from nausicaa.updraft.fluctuation import FluctuationSettings, assign_sigma, build_profiles
from nausicaa.updraft.gp import (
    INPUT_SETS, KERNELS, FittedGP, GPInputs, InputSet, KernelName, fit_gp, gp_with_params, input_sets, residual_inputs,
)
from nausicaa.updraft.height import HeightInterpolant
from nausicaa.updraft.measurements import Measurements

PARAMETRIC: tuple[ModelName, ...] = ("plume", "annular", "harmonic")
MODELS = (*PARAMETRIC, "gp")

# -- configuration ----------------------------------------------------------------------------


class ParametricSearch(BaseModel):
    """The search space of the parametric fits (thesis section 4.3.2)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    losses: tuple[Loss, ...] = Field(("soft_l1", "huber", "cauchy"), min_length=1)
    f_scales: tuple[float, ...] = Field((1.0, 1.5), min_length=1, description="candidate f_scale of each fan group")
    fan_groups: dict[str, tuple[tuple[int, ...], ...]] = Field(
        default_factory=dict, description="layout -> groups of fan indices sharing one f_scale; absent: one group"
    )
    gammas: tuple[tuple[float, float, float, float, int], ...] = Field(
        ((0.05, 0.20, 0.70, 1.5, 2), (0.03, 0.10, 0.80, 1.5, 2)),
        min_length=1,
        description="gamma = (lambda_ridge, lambda_cap, kappa, eta, N) of the harmonic model",
    )
    search_starts: int = Field(2, ge=1, le=100, description="starts per candidate while searching")
    n_starts: int = Field(8, ge=1, le=100, description="starts of the selected candidate's final fit")

    @field_validator("f_scales")
    @classmethod
    def _positive_scales(cls, value):
        if any(v <= 0 for v in value):
            raise ValueError(f"every f_scale must be positive; found {list(value)}")
        return value

    @field_validator("gammas")
    @classmethod
    def _valid_gammas(cls, value):
        for gamma in value:
            ridge, cap, kappa, eta, order = gamma
            if ridge < 0 or cap < 0 or kappa <= 0 or eta < 0 or order < 1:
                raise ValueError(f"gamma {list(gamma)}: expected ridge >= 0, cap >= 0, kappa > 0, eta >= 0, N >= 1")
        return value

    def groups(self, layout: str, n_fans: int) -> tuple[tuple[int, ...], ...]:
        groups = self.fan_groups.get(layout, (tuple(range(n_fans)),))
        members = sorted(i for group in groups for i in group)
        if members != list(range(n_fans)):
            raise ValueError(f"fan_groups.{layout}: groups {groups} must cover fans 0..{n_fans - 1} exactly once")
        return groups

    def candidates(self, model: ModelName, layout: str, n_fans: int) -> list[FitSettings]:
        """Every setting this search tries for a model on a layout."""
        groups = self.groups(layout, n_fans)
        scale_sets = []
        for values in itertools.product(self.f_scales, repeat=len(groups)):
            per_fan = [0.0] * n_fans
            for group, value in zip(groups, values):
                for fan in group:
                    per_fan[fan] = value
            scale_sets.append(tuple(per_fan))
        gammas = self.gammas if model == "harmonic" else [(0.0, 0.0, 1.0, 0.0, 0)]
        return [
            FitSettings(loss=loss, f_scale=scales, lambda_ridge=g[0], lambda_cap=g[1], kappa=g[2], eta=g[3], order=int(g[4]))
            for loss in self.losses
            for scales in scale_sets
            for g in gammas
        ]


class GPSearch(BaseModel):
    """Kernel choice by grouped cross-validation, and the marginal-likelihood fit (section 4.3.3)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    inputs: tuple[InputSet, ...] = Field(
        INPUT_SETS, min_length=1, description="GP input sets: eq. 4.15 polar, or polar with the fan's centre, blended between fans"
    )
    kernels: tuple[KernelName, ...] = Field(KERNELS, min_length=1)
    alpha_scales: tuple[float, ...] = Field((1.0, 1.2), min_length=1)
    holdout_planes: int = Field(3, ge=1)
    cv_folds: int = Field(3, ge=1, description="held-out plane groups drawn (seeded) from all combinations")
    n_starts: int = Field(3, ge=1, description="starts of the final marginal-likelihood fit")
    cv_n_starts: int = Field(1, ge=1)
    max_iter: int = Field(150, ge=5)
    lpo_max_iter: int = Field(40, ge=1, description="refit iterations per leave-one-plane-out fold, warm-started")
    standardise_target: bool = Field(True, description="alpha_i in units of the standardised residual (as the thesis)")

    @field_validator("alpha_scales")
    @classmethod
    def _positive(cls, value):
        if any(v <= 0 for v in value):
            raise ValueError(f"every alpha_scale must be positive; found {list(value)}")
        return value


class FitConfig(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    search: ParametricSearch = ParametricSearch()
    gp: GPSearch = GPSearch()
    fluctuation: FluctuationSettings = FluctuationSettings()
    seed: int = 0


# -- one layout's data ------------------------------------------------------------------------


@dataclass(frozen=True)
class LayoutData:
    """The arrays of one layout that every fit needs."""

    name: str
    centres: np.ndarray
    outlet_height_m: float
    planes: tuple[tuple[str, float], ...]
    plane: np.ndarray
    z_fan: np.ndarray
    xy: np.ndarray
    w: np.ndarray
    sigma: np.ndarray
    sigma_source: str

    @classmethod
    def of(cls, measurements: Measurements, layout: str, settings: FluctuationSettings) -> "LayoutData":
        grid = measurements.grid.where(measurements.grid.layout == layout)
        given = bool(np.all(grid.has_sigma))
        sigma = grid.sigma_mps if given else assign_sigma(measurements, layout, build_profiles(measurements, layout, settings), settings)
        source = "grid sigma_mps (given per point)" if given else "eq. 4.3 from the point time series"
        return cls(
            name=layout,
            centres=measurements.layouts[layout].centres,
            outlet_height_m=measurements.layouts[layout].outlet_height_m,
            planes=tuple(measurements.planes(layout)),
            plane=grid.plane,
            z_fan=grid.z_fan_m,
            xy=grid.xy,
            w=grid.w_mean_mps,
            sigma=np.asarray(sigma, dtype=float),
            sigma_source=source,
        )

    def rows(self, plane: str) -> np.ndarray:
        return self.plane == plane

    @property
    def plane_heights(self) -> np.ndarray:
        return np.array([z for _, z in self.planes])


# -- parametric fits --------------------------------------------------------------------------


def harmonic_order(settings: FitSettings, model: ModelName) -> int:
    return settings.order if model == "harmonic" else 0


def fit_planes(data: LayoutData, model_name: ModelName, settings: FitSettings, n_starts: int, seed: int) -> np.ndarray:
    """Per-plane parameter vectors (K, P), planes in data.planes order."""
    model = RingModel.named(model_name, data.centres, harmonic_order(settings, model_name))
    thetas = []
    for k, (plane, _) in enumerate(data.planes):
        rows = data.rows(plane)
        fit = fit_plane(model, data.xy[rows], data.w[rows], data.sigma[rows], settings, n_starts=n_starts, seed=seed + k)
        thetas.append(fit.theta)
    return np.asarray(thetas)


def predict_in_sample(data: LayoutData, model: RingModel, thetas: np.ndarray) -> np.ndarray:
    prediction = np.empty(len(data.w))
    for (plane, _), theta in zip(data.planes, thetas):
        rows = data.rows(plane)
        prediction[rows] = model.evaluate(theta, data.xy[rows])
    return prediction


def predict_left_out(data: LayoutData, model: RingModel, thetas: np.ndarray) -> np.ndarray:
    """Each plane predicted from the height interpolant of the other planes' parameters."""
    order = model.order
    full = full_parameters(model, thetas, order)
    evaluator = RingModel(data.centres, ring=True, order=order)
    z = data.plane_heights
    prediction = np.empty(len(data.w))
    for k, (plane, height) in enumerate(data.planes):
        keep = np.arange(len(z)) != k
        theta = clamp_parameters(HeightInterpolant(z[keep], full[keep])(np.array([height])), model.n_fans, order)[0]
        rows = data.rows(plane)
        prediction[rows] = evaluator.evaluate(theta, data.xy[rows])
    return prediction


def _fit_job(job: tuple[LayoutData, ModelName, FitSettings, int, int]) -> np.ndarray:
    return fit_planes(*job)


def selection_scores(totals: list[tuple[float, float]]) -> np.ndarray:
    """SAE / best SAE + WRMSE / best WRMSE: both criteria, each relative to the best candidate."""
    values = np.asarray(totals, dtype=float)
    return values[:, 0] / values[:, 0].min() + values[:, 1] / values[:, 1].min()


# -- GP ---------------------------------------------------------------------------------------


def cv_folds(n_planes: int, holdout: int, n_folds: int, seed: int) -> list[tuple[int, ...]]:
    """Groups of `holdout` planes to hold out: first the interior planes spread evenly (held-out planes
    are then interpolated, as the field interpolates between planes), then seeded draws of the others."""
    holdout = min(holdout, n_planes - 1)
    groups = list(itertools.combinations(range(n_planes), holdout))
    spread = tuple(sorted(set(np.round(np.linspace(1, n_planes - 2, holdout)).astype(int).tolist())))
    first = spread if len(spread) == holdout else groups[0]
    others = [group for group in groups if group != first]
    rng = np.random.default_rng(seed)
    picked = rng.choice(len(others), size=min(n_folds - 1, len(others)), replace=False) if n_folds > 1 and others else []
    return [first] + [others[i] for i in sorted(picked)]


@dataclass(frozen=True)
class GPJob:
    features: GPInputs
    residual: np.ndarray
    sigma: np.ndarray
    train: np.ndarray  # bool mask
    kernel: KernelName
    alpha_scale: float
    n_starts: int
    seed: int
    standardise_target: bool
    max_iter: int
    initial: np.ndarray | None = None


def _gp_job(job: GPJob) -> tuple[np.ndarray, np.ndarray, float]:
    """Fit on the training mask; return (log params, mean residual prediction at every point, log likelihood)."""
    gp = fit_gp(
        job.features.points(job.train),
        job.residual[job.train],
        job.sigma[job.train],
        job.kernel,
        job.alpha_scale,
        n_starts=job.n_starts,
        seed=job.seed,
        standardise_target=job.standardise_target,
        initial=job.initial,
        max_iter=job.max_iter,
    )
    return gp.log_params, gp.predict(job.features), gp.log_likelihood


# -- results ----------------------------------------------------------------------------------


class SearchRow(BaseModel):
    """One candidate of the recorded search."""

    layout: str
    model: str
    loss: str = ""
    f_scale: tuple[float, ...] = ()
    gamma: tuple[float, ...] = ()
    inputs: str = ""
    kernel: str = ""
    alpha_scale: float | None = None
    sae: float
    wrmse: float
    train_wrmse: float | None = None  # GP rows: WRMSE on the cross-validation fits' training planes
    tied: bool | None = None  # GP rows: within one standard error of the best held-out WRMSE
    score: float
    selected: bool = False


@dataclass
class LayoutFit:
    """Everything fitted for one layout (arrays; the task serialises it)."""

    data: LayoutData
    parametric: dict[str, tuple[FitSettings, np.ndarray]]  # model -> (selected settings, thetas (K, P))
    gp_inputs: InputSet
    gp_kernel: KernelName
    gp_alpha_scale: float
    gp: FittedGP
    in_sample: dict[str, np.ndarray]  # model -> prediction at every point
    left_out: dict[str, np.ndarray]
    search: list[SearchRow]

    def gp_residual(self, xy: np.ndarray, z_fan: np.ndarray, return_std: bool = False):
        """The GP's residual mean (and standard deviation) at points (x, y) and heights above the outlet."""
        return self.gp.predict(residual_inputs(xy, z_fan, self.data.centres, self.gp_inputs), return_std=return_std)

    def ring_model(self, name: str) -> RingModel:
        settings, _ = self.parametric[name]
        return RingModel.named(name, self.data.centres, harmonic_order(settings, name))

    def metric_table(self) -> dict[str, dict[str, dict[str, float]]]:
        """model -> plane (and "total") -> sae, wrmse, sae_lpo, wrmse_lpo."""
        table = {}
        for model in MODELS:
            inside = metrics.per_plane(self.in_sample[model] - self.data.w, self.data.sigma, self.data.plane)
            outside = metrics.per_plane(self.left_out[model] - self.data.w, self.data.sigma, self.data.plane)
            table[model] = {
                plane: {**inside[plane], "sae_lpo": outside[plane]["sae"], "wrmse_lpo": outside[plane]["wrmse"]}
                for plane in inside
            }
        return table


# -- the whole layout -------------------------------------------------------------------------


def fit_layouts(measurements: Measurements, config: FitConfig, mapper: Mapper = serial_map) -> dict[str, LayoutFit]:
    """Fit every layout of the survey; independent fits across layouts share one mapper call per step."""
    datas = {name: LayoutData.of(measurements, name, config.fluctuation) for name in measurements.layout_names()}
    parametric, search_rows = _parametric_search(datas, config, mapper)
    gp_choice, gp_rows = _select_kernels(datas, parametric, config, mapper)
    fits = {}
    final = _final_gps(datas, parametric, gp_choice, config, mapper)
    left_out_gp = _left_out_gps(datas, parametric, gp_choice, final, config, mapper)
    for name, data in datas.items():
        inputs, kernel, alpha_scale = gp_choice[name]
        in_sample, left_out = {}, {}
        for model in PARAMETRIC:
            settings, thetas = parametric[name][model]
            ring = RingModel.named(model, data.centres, harmonic_order(settings, model))
            in_sample[model] = predict_in_sample(data, ring, thetas)
            left_out[model] = predict_left_out(data, ring, thetas)
        in_sample["gp"] = in_sample["harmonic"] + final[name].predict(residual_inputs(data.xy, data.z_fan, data.centres, inputs))
        left_out["gp"] = left_out["harmonic"] + left_out_gp[name]
        fits[name] = LayoutFit(
            data=data,
            parametric=parametric[name],
            gp_inputs=inputs,
            gp_kernel=kernel,
            gp_alpha_scale=alpha_scale,
            gp=final[name],
            in_sample=in_sample,
            left_out=left_out,
            search=search_rows[name] + gp_rows[name],
        )
    return fits


def _parametric_search(datas: dict[str, LayoutData], config: FitConfig, mapper: Mapper):
    search = config.search
    jobs, keys = [], []
    for name, data in datas.items():
        for model in PARAMETRIC:
            for settings in search.candidates(model, name, len(data.centres)):
                jobs.append((data, model, settings, search.search_starts, config.seed))
                keys.append((name, model, settings))
    results = mapper(_fit_job, jobs, "parametric search")
    chosen: dict[str, dict[str, tuple[FitSettings, np.ndarray]]] = {name: {} for name in datas}
    rows: dict[str, list[SearchRow]] = {name: [] for name in datas}
    for name, data in datas.items():
        for model in PARAMETRIC:
            entries = [(settings, thetas) for (n, m, settings), thetas in zip(keys, results) if n == name and m == model]
            totals = []
            for settings, thetas in entries:
                ring = RingModel.named(model, data.centres, harmonic_order(settings, model))
                error = predict_in_sample(data, ring, thetas) - data.w
                totals.append((metrics.sae(error), metrics.wrmse(error, data.sigma)))
            scores = selection_scores(totals)
            best = int(np.argmin(scores))
            chosen[name][model] = entries[best]
            for i, ((settings, _), (sae, wrmse), score) in enumerate(zip(entries, totals, scores)):
                gamma = settings.gamma if model == "harmonic" else ()
                rows[name].append(
                    SearchRow(layout=name, model=model, loss=settings.loss, f_scale=settings.f_scale, gamma=gamma,
                              sae=sae, wrmse=wrmse, score=float(score), selected=(i == best))
                )
    refits = [(datas[name], model, settings, search.n_starts, config.seed)
              for name in datas for model, (settings, _) in chosen[name].items()]
    for (data, model, settings, _, _), thetas in zip(refits, mapper(_fit_job, refits, "parametric final fits")):
        chosen[data.name][model] = (settings, thetas)
    return chosen, rows


def _residuals(data: LayoutData, parametric) -> np.ndarray:
    settings, thetas = parametric[data.name]["harmonic"]
    ring = RingModel.named("harmonic", data.centres, settings.order)
    return data.w - predict_in_sample(data, ring, thetas)


def _gp_candidates(gp: GPSearch, n_fans: int) -> list[tuple[InputSet, KernelName, float]]:
    return list(itertools.product(input_sets(gp.inputs, n_fans), gp.kernels, gp.alpha_scales))


def _select_kernels(datas, parametric, config: FitConfig, mapper: Mapper):
    """(inputs, kernel, alpha_scale) per layout by grouped cross-validation (see select_gp)."""
    candidates = {name: _gp_candidates(config.gp, len(data.centres)) for name, data in datas.items()}
    jobs, keys = _cv_jobs(datas, parametric, candidates, config)
    results = mapper(_gp_job, jobs, "GP kernel cross-validation")
    choice, rows = {}, {}
    for name, data in datas.items():
        if len(candidates[name]) == 1:  # nothing to choose: no cross-validation (recorded as NaN)
            choice[name] = candidates[name][0]
            rows[name] = [_gp_row(name, choice[name], CVScore(np.nan, np.nan, np.nan, np.nan), True, True)]
            continue
        residual = _residuals(data, parametric)
        folds: dict[tuple, list[tuple[int, np.ndarray, np.ndarray]]] = {}
        for (n, candidate, fold, train), (_, prediction, _) in zip(keys, results):
            if n == name:
                folds.setdefault(candidate, []).append((fold, train, prediction - residual))
        scores = {candidate: cv_score(entries, data.sigma, data.plane) for candidate, entries in folds.items()}
        choice[name], tied = select_gp(scores)
        rows[name] = [_gp_row(name, key, score, key == choice[name], key in tied) for key, score in scores.items()]
    return choice, rows


def _cv_jobs(datas, parametric, candidates, config: FitConfig) -> tuple[list[GPJob], list[tuple]]:
    """One GP fit per layout with a choice to make x fold x candidate; keys (layout, candidate, fold, train mask)."""
    gp = config.gp
    jobs, keys = [], []
    for name, data in datas.items():
        if len(candidates[name]) == 1:
            continue
        residual = _residuals(data, parametric)
        plane_index = np.array([[p for p, _ in data.planes].index(label) for label in data.plane])
        for fold, held in enumerate(cv_folds(len(data.planes), gp.holdout_planes, gp.cv_folds, config.seed)):
            train = ~np.isin(plane_index, held)
            for inputs, kernel, alpha_scale in candidates[name]:
                features = residual_inputs(data.xy, data.z_fan, data.centres, inputs)
                jobs.append(GPJob(features, residual, data.sigma, train, kernel, alpha_scale, gp.cv_n_starts,
                                  config.seed + fold, gp.standardise_target, gp.max_iter))
                keys.append((name, (inputs, kernel, alpha_scale), fold, train))
    return jobs, keys


@dataclass(frozen=True)
class CVScore:
    """A GP candidate's grouped cross-validation: held-out and training errors, and per-block terms."""

    sae: float
    wrmse: float  # held-out, pooled over folds
    train_wrmse: float  # on the training planes of the same fits, pooled over folds
    block_sse: np.ndarray  # weighted squared error per (fold, held-out plane) block / total weight


def cv_score(entries: list[tuple[int, np.ndarray, np.ndarray]], sigma: np.ndarray, plane: np.ndarray) -> CVScore:
    held_errors, held_sigmas, train_errors, train_sigmas, blocks = [], [], [], [], []
    for _, train, error in sorted(entries, key=lambda entry: entry[0]):
        held = ~train
        held_errors.append(error[held])
        held_sigmas.append(sigma[held])
        train_errors.append(error[train])
        train_sigmas.append(sigma[train])
        for label in np.unique(plane[held]):
            rows = held & (plane == label)
            blocks.append(np.sum((error[rows] / sigma[rows]) ** 2))
    held_error, held_sigma = np.concatenate(held_errors), np.concatenate(held_sigmas)
    return CVScore(
        sae=metrics.sae(held_error),
        wrmse=metrics.wrmse(held_error, held_sigma),
        train_wrmse=metrics.wrmse(np.concatenate(train_errors), np.concatenate(train_sigmas)),
        block_sse=np.asarray(blocks) / np.sum(held_sigma**-2.0),
    )


def select_gp(scores: dict[tuple, CVScore]) -> tuple[tuple, set[tuple]]:
    """The lowest held-out WRMSE, with a paired one-standard-error rule for near ties.

    Held-out planes often cannot tell GP candidates apart (validation WRMSE within 1%). A
    candidate ties with the best when its excess held-out WRMSE^2, paired block by block
    (fold x held-out plane), is within one standard error of that paired difference; among
    the tied candidates the one that fits its training planes best is taken, since the
    surrogate's first job is to reproduce the measured planes and cross-validation cannot
    tell it generalises worse. Returns (choice, tied set).
    """
    best = min(scores, key=lambda key: scores[key].wrmse)
    tied = {best}
    for key, score in scores.items():
        difference = (score.block_sse - scores[best].block_sse) * len(score.block_sse)
        if len(difference) > 1 and difference.mean() <= difference.std(ddof=1) / np.sqrt(len(difference)):
            tied.add(key)
    return min(tied, key=lambda key: scores[key].train_wrmse), tied


def _gp_row(layout: str, candidate: tuple[InputSet, KernelName, float], score: CVScore, selected: bool, tied: bool) -> SearchRow:
    inputs, kernel, alpha_scale = candidate
    return SearchRow(layout=layout, model="gp", inputs=inputs, kernel=kernel, alpha_scale=alpha_scale, sae=score.sae,
                     wrmse=score.wrmse, train_wrmse=score.train_wrmse, tied=tied, score=score.wrmse, selected=selected)


def _final_gps(datas, parametric, choice, config: FitConfig, mapper: Mapper) -> dict[str, FittedGP]:
    gp = config.gp
    jobs = []
    for name, data in datas.items():
        inputs, kernel, alpha_scale = choice[name]
        features = residual_inputs(data.xy, data.z_fan, data.centres, inputs)
        jobs.append(GPJob(features, _residuals(data, parametric), data.sigma, np.ones(len(data.w), bool), kernel,
                          alpha_scale, gp.n_starts, config.seed, gp.standardise_target, gp.max_iter))
    results = mapper(_gp_job, jobs, "GP fit")
    fitted = {}
    for (name, data), job, (log_params, _, _) in zip(datas.items(), jobs, results):
        fitted[name] = gp_with_params(job.features, job.residual, job.sigma, job.kernel, job.alpha_scale, log_params, job.standardise_target)
    return fitted


def _left_out_gps(datas, parametric, choice, final, config: FitConfig, mapper: Mapper) -> dict[str, np.ndarray]:
    gp = config.gp
    jobs, keys = [], []
    for name, data in datas.items():
        inputs, kernel, alpha_scale = choice[name]
        features = residual_inputs(data.xy, data.z_fan, data.centres, inputs)
        residual = _residuals(data, parametric)
        for plane, _ in data.planes:
            train = ~data.rows(plane)
            jobs.append(GPJob(features, residual, data.sigma, train, kernel, alpha_scale, 1, config.seed,
                              gp.standardise_target, gp.lpo_max_iter, initial=final[name].log_params))
            keys.append((name, plane))
    results = mapper(_gp_job, jobs, "GP leave-one-plane-out")
    predictions = {name: np.zeros(len(data.w)) for name, data in datas.items()}
    for (name, plane), (_, prediction, _) in zip(keys, results):
        rows = datas[name].rows(plane)
        predictions[name][rows] = prediction[rows]
    return predictions
