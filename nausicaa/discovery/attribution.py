"""Attributing the equation error to candidate effects: sparse regression, bootstrap over throws, FDR control.

The data are the training throws' residual samples, every axis divided by its noise level
so that a newton and a newton-metre count by how well they are measured, and the
candidates' regressors scaled alike (:func:`design`). Then:

1. **Selection** — the lasso on standardised regressors, its penalty chosen by
   cross-validation across throws (``GroupKFold``: a throw is never split between fit and
   validation, since its samples are far from independent), with the one-standard-error
   rule (the sparsest model whose CV error is within one standard error of the best), and
   an unpenalised refit on the selected support (the relaxed lasso).
2. **Coefficients** — every candidate is estimated by least squares on the support plus
   itself: a selected candidate with the support, an unselected one as "what it would take
   on top of the support".
3. **Uncertainty** — a bootstrap over throws (whole throws resampled with replacement)
   repeats step 2; a coefficient's interval is the bootstrap percentile interval and its
   p-value the two-sided Student tail (throws - 1 degrees of freedom) of estimate / bootstrap
   standard deviation (a percentile count would floor p at 1/draws, too coarse for FDR
   control over fifty candidates).
4. **False discoveries** — Benjamini–Hochberg q-values over the candidates the data excite.
5. **Ranking** — by the share of the residual variance each explains uniquely: the rise in
   residual sum of squares when a selected candidate is dropped from the support, or the
   fall when an unselected one is added to it.

Everything after the selection works on per-throw sufficient statistics (Gram matrix,
cross products), so a bootstrap draw costs a few small linear solves.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from pydantic import BaseModel, ConfigDict, Field
from scipy.stats import t as student_t
from sklearn.linear_model import Lasso, LassoCV
from sklearn.model_selection import GroupKFold

from nausicaa.discovery.residuals import EquationError


RIDGE = 1e-9


class AttributionSettings(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    cv_folds: int = Field(5, ge=2, description="cross-validation folds across throws")
    n_alphas: int = Field(40, ge=5, description="lasso penalties tried")
    one_standard_error: bool = Field(True, description="take the sparsest penalty within one CV standard error")
    bootstrap_draws: int = Field(500, ge=200, description="bootstrap resamples of the training throws")
    interval: float = Field(0.95, gt=0.5, lt=1.0, description="coverage of the reported coefficient intervals")
    fdr: float = Field(0.05, gt=0.0, lt=1.0, description="Benjamini-Hochberg false-discovery rate")
    noise_floor: tuple[float, float] = Field((1e-3, 1e-5), description="smallest noise level (N, N m) an axis is "
                                             "normalised by: ideal instruments would otherwise divide by zero")
    min_excitation: float = Field(1e-9, ge=0.0, description="a regressor whose norm is below this fraction of the "
                                  "largest is not excited by the data and is not tested")
    seed: int = 0


@dataclass(frozen=True)
class Design:
    """Normalised residuals and regressors of the training throws, one block per throw."""

    y: list[np.ndarray]  # per throw (n_s,)
    X: list[np.ndarray]  # per throw (n_s, C)
    scale: np.ndarray  # (6,) the noise level each axis was divided by

    @property
    def n_candidates(self) -> int:
        return self.X[0].shape[1]


def axis_noise(errors: Sequence[EquationError], floor: tuple[float, float]) -> np.ndarray:
    """(6,) one noise level per axis: the median over throws, at least the floor."""
    median = np.median(np.stack([e.noise for e in errors]), axis=0)
    return np.maximum(median, np.repeat(np.asarray(floor, dtype=float), 3))


def design(errors: Sequence[EquationError], regressors: Sequence[np.ndarray], scale: np.ndarray) -> Design:
    """Stack each throw's valid samples, every axis divided by its noise level."""
    y, X = [], []
    for error, regressor in zip(errors, regressors):
        valid = error.valid
        y.append((error.residual[valid] / scale).ravel())
        X.append((regressor[valid] / scale[None, :, None]).reshape(-1, regressor.shape[-1]))
    return Design(y=y, X=X, scale=scale)


@dataclass(frozen=True)
class Statistics:
    """Per-throw Gram matrices, cross products and squared norms (standardised regressors)."""

    gram: np.ndarray  # (S, C, C)
    cross: np.ndarray  # (S, C)
    energy: np.ndarray  # (S,)

    def total(self, weights: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, float]:
        w = np.ones(self.gram.shape[0]) if weights is None else weights
        return np.tensordot(w, self.gram, 1), w @ self.cross, float(w @ self.energy)


@dataclass(frozen=True)
class Attribution:
    """Per candidate (in library order): estimate, interval, significance, variance explained."""

    names: list[str]
    excited: np.ndarray  # (C,) bool
    support: np.ndarray  # (C,) bool: chosen by the cross-validated lasso
    coefficient: np.ndarray  # (C,) in the candidate's own unit (NaN when not excited)
    low: np.ndarray
    high: np.ndarray
    p_value: np.ndarray
    q_value: np.ndarray
    sign_flip: np.ndarray  # share of bootstrap draws with the opposite sign
    variance_explained: np.ndarray  # share of the residual variance explained uniquely
    alpha: float  # the lasso penalty chosen (standardised problem)
    total_variance: float

    def rank(self) -> list[int]:
        """Candidate indices, most explanatory first (unexcited ones last)."""
        key = np.where(self.excited, self.variance_explained, -np.inf)
        return [int(i) for i in np.argsort(-key, kind="stable")]

    def significant(self, fdr: float) -> np.ndarray:
        return self.excited & (self.q_value <= fdr)


def attribute(data: Design, names: Sequence[str], settings: AttributionSettings = AttributionSettings()) -> Attribution:
    """Steps 1–5 of the module docstring."""
    c = data.n_candidates
    X = np.vstack(data.X)
    y = np.concatenate(data.y)
    norms = np.linalg.norm(X, axis=0)
    excited = norms > settings.min_excitation * max(norms.max(), 1e-300)
    columns = np.flatnonzero(excited)
    if columns.size == 0:
        raise ValueError("no candidate is excited by the training throws")
    unit = norms[columns]
    groups = np.concatenate([np.full(len(block), k) for k, block in enumerate(data.y)])
    support_local, alpha = select_support(X[:, columns] / unit, y, groups, settings)
    stats = statistics(data, columns, unit)
    estimate, variance, total = _estimates(stats, support_local)
    draws = _bootstrap(stats, support_local, settings)
    throws = len(data.y)
    # The bootstrap variance of a statistic of n units is low by (n - 1) / n, and with tens of
    # throws the estimate / standard error ratio is Student- rather than normal-distributed.
    sd = draws.std(axis=0, ddof=1) * np.sqrt(throws / (throws - 1))
    z = np.divide(np.abs(estimate), sd, out=np.full_like(estimate, np.inf), where=sd > 0)
    p = np.where(np.isfinite(estimate), 2.0 * student_t.sf(z, throws - 1), 1.0)
    tail = 0.5 * (1.0 - settings.interval)
    low, high = np.quantile(draws, [tail, 1.0 - tail], axis=0)
    flip = np.mean(np.sign(draws) != np.sign(estimate), axis=0)

    def full(values: np.ndarray, fill: float) -> np.ndarray:
        out = np.full(c, fill, dtype=float)
        out[columns] = values
        return out

    support = np.zeros(c, dtype=bool)
    support[columns[support_local]] = True
    return Attribution(
        names=list(names), excited=excited, support=support,
        coefficient=full(estimate / unit, np.nan), low=full(low / unit, np.nan), high=full(high / unit, np.nan),
        p_value=full(p, 1.0), q_value=full(benjamini_hochberg(p), 1.0), sign_flip=full(flip, np.nan),
        variance_explained=full(variance, 0.0), alpha=alpha, total_variance=total,
    )


def select_support(X: np.ndarray, y: np.ndarray, groups: np.ndarray, settings: AttributionSettings
                   ) -> tuple[np.ndarray, float]:
    """Indices chosen by the lasso with the penalty cross-validated across throws (one-SE rule optional)."""
    folds = min(settings.cv_folds, len(np.unique(groups)))
    if folds < 2:
        raise ValueError("cross-validation across throws needs at least two training throws")
    splits = list(GroupKFold(n_splits=folds).split(X, y, groups))
    model = LassoCV(alphas=settings.n_alphas, cv=splits, fit_intercept=False, max_iter=20_000, tol=1e-6,
                    precompute=True)
    model.fit(X, y)
    mean = model.mse_path_.mean(axis=1)
    alpha = float(model.alpha_)
    if settings.one_standard_error:
        se = model.mse_path_.std(axis=1, ddof=1) / np.sqrt(folds)
        best = int(np.argmin(mean))
        within = np.flatnonzero(mean <= mean[best] + se[best])
        alpha = float(model.alphas_[within].max())  # alphas_ run from large to small
    coef = Lasso(alpha=alpha, fit_intercept=False, max_iter=20_000, tol=1e-6, precompute=True).fit(X, y).coef_
    return np.flatnonzero(coef != 0.0), alpha


def statistics(data: Design, columns: np.ndarray, unit: np.ndarray) -> Statistics:
    blocks = [x[:, columns] / unit for x in data.X]
    return Statistics(
        gram=np.stack([b.T @ b for b in blocks]),
        cross=np.stack([b.T @ y for b, y in zip(blocks, data.y)]),
        energy=np.array([y @ y for y in data.y]),
    )


def least_squares(gram: np.ndarray, cross: np.ndarray, subset: np.ndarray) -> np.ndarray:
    """Least squares on a subset of the (standardised) regressors from the sufficient statistics.

    Batched over leading axes of gram (..., C, C) and cross (..., C). The regressors are
    standardised (unit norm over all training throws), so a ridge of 1e-9 is negligible for
    any coefficient the data determine; it keeps exactly collinear candidates, or a bootstrap
    draw holding no throw that excites a candidate, solvable (the coefficient is then 0).
    """
    if subset.size == 0:
        return np.zeros(cross.shape[:-1] + (0,))
    g = gram[..., subset[:, None], subset[None, :]]
    return np.linalg.solve(g + RIDGE * np.eye(subset.size), cross[..., subset][..., None])[..., 0]


def _with(support: np.ndarray, j: int) -> tuple[np.ndarray, int]:
    """The support plus candidate j, and where j sits in it."""
    if j in support:
        return support, int(np.flatnonzero(support == j)[0])
    subset = np.append(support, j)
    return subset, subset.size - 1


def _estimates(stats: Statistics, support: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Each candidate's coefficient on support + itself, and the residual variance it explains uniquely."""
    gram, cross, energy = stats.total()
    c = gram.shape[0]

    def rss(subset: np.ndarray) -> float:
        beta = least_squares(gram, cross, subset)
        return energy - float(cross[subset] @ beta) if subset.size else energy

    base = rss(support)
    estimate, variance = np.zeros(c), np.zeros(c)
    for j in range(c):
        subset, at = _with(support, j)
        estimate[j] = least_squares(gram, cross, subset)[at]
        if j in support:
            variance[j] = (rss(support[support != j]) - base) / energy
        else:
            variance[j] = (base - rss(subset)) / energy
    return estimate, variance, energy


def _bootstrap(stats: Statistics, support: np.ndarray, settings: AttributionSettings) -> np.ndarray:
    """(draws, C) coefficients of every candidate on support + itself, throws resampled with replacement."""
    rng = np.random.default_rng(settings.seed)
    n = stats.gram.shape[0]
    weights = rng.multinomial(n, np.full(n, 1.0 / n), size=settings.bootstrap_draws).astype(float)
    gram = np.tensordot(weights, stats.gram, 1)
    cross = weights @ stats.cross
    c = gram.shape[-1]
    draws = np.zeros((settings.bootstrap_draws, c))
    for j in range(c):
        subset, at = _with(support, j)
        draws[:, j] = least_squares(gram, cross, subset)[:, at]
    return draws


def benjamini_hochberg(p: np.ndarray) -> np.ndarray:
    """Benjamini–Hochberg adjusted p-values (q-values)."""
    p = np.asarray(p, dtype=float)
    m = p.size
    order = np.argsort(p)
    ranked = p[order] * m / np.arange(1, m + 1)
    q = np.minimum.accumulate(ranked[::-1])[::-1]
    out = np.empty(m)
    out[order] = np.minimum(q, 1.0)
    return out
