"""The residual annular Gaussian process (thesis eqs. 4.14-4.21).

The GP models w_res = w_measured - w_HAG over standardised polar inputs about the
nearest fan, phi = [r, cos theta, sin theta, z_fan] (eq. 4.15), with an ARD kernel
plus white noise (eq. 4.18) and a per-sample noise alpha_i = max(alpha_scale
sigma_i^2, 1e-8) (eq. 4.16). Kernel hyper-parameters maximise the log marginal
likelihood (eq. 4.19) from several starts. For multi-fan layouts a second input set,
"polar_fan", adds the fan's centre and blends neighbouring fans smoothly across the
boundaries between them (see residual_inputs and GPInputs); the stage chooses between
the two by the same grouped cross-validation that chooses the kernel.

Units of the noise. As scikit-learn's GaussianProcessRegressor does with
``normalize_y=True``, the target is standardised before the fit and alpha_i is
added to the covariance of the *standardised* target. The thesis' figures
(Table 4.1, single fan SAE 6.14) are reproduced only this way: read as a
variance in (m/s)^2, alpha_i = 1.2 sigma_i^2 smooths the residual so much that
the GP barely improves on the HAG (single-fan SAE ~67). ``standardise_target``
selects the convention; the stage records which one it used.

This module is a small, dependency-free GP (numpy and scipy only) rather than
scikit-learn's, because the stage fits dozens of GPs on ~1400 points (kernel
selection, leave-planes-out) and scikit-learn's analytic gradient builds an
(n, n, n_params) tensor per step, which made one fit ~1 min on this machine.
The log marginal likelihood agrees with scikit-learn's to rounding (tested).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import numba
from scipy import sparse
from scipy.linalg import lapack, solve_triangular
from scipy.optimize import minimize

from nausicaa.updraft.annular import CENTRE_TOLERANCE_M

KernelName = Literal["matern32", "matern52", "rbf", "rq"]
KERNELS: tuple[KernelName, ...] = ("matern32", "matern52", "rbf", "rq")
InputSet = Literal["polar", "polar_fan"]
INPUT_SETS: tuple[InputSet, ...] = ("polar", "polar_fan")
NOISE_FLOOR = 1e-8  # the floor of alpha_i, eq. 4.16

# Bounds of the hyper-parameters (natural units; optimised in log space).
SIGNAL_VARIANCE_BOUNDS = (1e-4, 1e3)
LENGTH_SCALE_BOUNDS = (1e-2, 1e2)
WHITE_NOISE_BOUNDS = (1e-12, 1e1)
RQ_SHAPE_BOUNDS = (1e-2, 1e2)


# -- features ---------------------------------------------------------------------------------


def polar_features(xy: np.ndarray, z_fan: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """[r, cos theta, sin theta, z_fan] about each point's nearest fan (eqs. 4.1, 4.2, 4.15), (M, 4)."""
    centres = np.asarray(centres, dtype=float)
    nearest = np.argmin(_distances(xy, centres), axis=1)
    return _polar_about(np.asarray(xy, dtype=float), np.asarray(z_fan, dtype=float), centres[nearest])


def _distances(xy: np.ndarray, centres: np.ndarray) -> np.ndarray:
    offset = np.asarray(xy, dtype=float)[:, None, :] - np.asarray(centres, dtype=float)[None, :, :]
    return np.hypot(offset[..., 0], offset[..., 1])


def _polar_about(xy: np.ndarray, z_fan: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """[r, cos theta, sin theta, z_fan] of each point about its own centre (rows of `centre`)."""
    dx, dy = xy[:, 0] - centre[:, 0], xy[:, 1] - centre[:, 1]
    r = np.hypot(dx, dy)
    # At the fan centre the azimuth is undefined: take theta = 0 there, and within rounding of it.
    at_centre = r < CENTRE_TOLERANCE_M
    safe = np.where(at_centre, 1.0, r)
    return np.column_stack([np.where(at_centre, 0.0, r), np.where(at_centre, 1.0, dx / safe), np.where(at_centre, 0.0, dy / safe), z_fan])


@dataclass(frozen=True)
class GPInputs:
    """The inputs of n_points points as weighted virtual inputs.

    The GP's value at point m is the sum, over the virtual inputs v with owner[v] = m, of
    weight[v] g(x[v]): a linear map of one GP, so again a GP, with covariance S K0 S^T
    (S[owner[v], v] = weight[v]). Eq. 4.15's inputs are the direct case (one virtual input
    of weight 1 per point). Virtual inputs are sorted by owner.
    """

    x: np.ndarray  # (V, D) raw inputs
    owner: np.ndarray  # (V,) point index
    weight: np.ndarray  # (V,)
    n_points: int

    @classmethod
    def direct(cls, x: np.ndarray) -> "GPInputs":
        x = np.asarray(x, dtype=float)
        return cls(x, np.arange(len(x)), np.ones(len(x)), len(x))

    @property
    def is_direct(self) -> bool:
        return len(self.x) == self.n_points

    def spread(self) -> sparse.csr_matrix:
        """S, (n_points, V)."""
        return sparse.csr_matrix((self.weight, (self.owner, np.arange(len(self.x)))), shape=(self.n_points, len(self.x)))

    def points(self, mask: np.ndarray) -> "GPInputs":
        """The inputs of the points where mask is True, renumbered."""
        renumber = np.cumsum(mask) - 1
        keep = mask[self.owner]
        return GPInputs(self.x[keep], renumber[self.owner[keep]], self.weight[keep], int(mask.sum()))

    def chunks(self, size: int):
        """(first point, GPInputs of the next `size` points) over all points."""
        for first in range(0, self.n_points, size):
            last = min(first + size, self.n_points)
            lo, hi = np.searchsorted(self.owner, [first, last])
            yield first, GPInputs(self.x[lo:hi], self.owner[lo:hi] - first, self.weight[lo:hi], last - first)


def as_inputs(value) -> GPInputs:
    return value if isinstance(value, GPInputs) else GPInputs.direct(value)


def residual_inputs(xy: np.ndarray, z_fan: np.ndarray, centres: np.ndarray, inputs: InputSet) -> GPInputs:
    """The GP's inputs: "polar" (eq. 4.15) or "polar_fan".

    Eq. 4.15 maps every fan of a multi-fan layout onto the same (r, theta, z): residuals
    of different fans at the same polar position look like one noisy function, and the
    marginal likelihood explains most of them as white noise. "polar_fan" appends the
    fan's centre (x_f, y_f), so that the ARD kernel can tell fans apart and decide by its
    length scales how much they share. A hard nearest-fan assignment would then make the
    residual jump along the boundaries between fans (by up to 0.5 m/s on the thesis'
    four-fan grid), so near a boundary a point blends its fans' values with a smooth
    partition of unity (fan_blend). For a single fan both sets are eq. 4.15's.
    """
    xy, z_fan, centres = np.asarray(xy, dtype=float), np.asarray(z_fan, dtype=float), np.asarray(centres, dtype=float)
    if inputs == "polar" or len(centres) == 1:
        return GPInputs.direct(polar_features(xy, z_fan, centres))
    weights = fan_blend(xy, centres)
    owner, fan = np.nonzero(weights)  # row-major: sorted by owner
    polar = _polar_about(xy[owner], z_fan[owner], centres[fan])
    return GPInputs(np.column_stack([polar, centres[fan]]), owner, weights[owner, fan], len(xy))


BLEND_BAND_M = 0.4  # fans blend where their distances differ by less than this (survey spacing: 0.4 m)


def fan_blend(xy: np.ndarray, centres: np.ndarray, band_m: float = BLEND_BAND_M) -> np.ndarray:
    """Weights (M, F) summing to 1: the nearest fan alone, except within band_m of a tie in distance.

    phi_f = max(0, 1 - (r_f - r_nearest) / band)^2, normalised; continuous, with a continuous
    gradient, in (x, y).
    """
    distance = _distances(xy, centres)
    phi = np.clip(1.0 - (distance - distance.min(axis=1, keepdims=True)) / band_m, 0.0, 1.0) ** 2
    return phi / phi.sum(axis=1, keepdims=True)


def input_sets(candidates: tuple[InputSet, ...], n_fans: int) -> tuple[InputSet, ...]:
    """The distinct input sets among `candidates` for a layout of n_fans (one fan: "polar_fan" is "polar")."""
    if n_fans > 1:
        return candidates
    return ("polar",) if candidates else ()


@dataclass(frozen=True)
class Standardiser:
    """phi_tilde = (phi - mu) / s, with mu and s from the training inputs (eq. 4.15)."""

    mean: np.ndarray
    scale: np.ndarray

    @classmethod
    def fitted(cls, features: np.ndarray) -> "Standardiser":
        scale = features.std(axis=0)
        return cls(features.mean(axis=0), np.where(scale > 0.0, scale, 1.0))

    def __call__(self, features: np.ndarray) -> np.ndarray:
        return (features - self.mean) / self.scale


# -- kernels ----------------------------------------------------------------------------------

_KIND = {"rbf": 0, "matern32": 1, "matern52": 2, "rq": 3}


@dataclass(frozen=True)
class Kernel:
    """sigma_c^2 k_nu(q) + sigma_w^2 delta with ARD lengths; hyper-parameters as a log vector.

    Layout of the log vector: [log sigma_c^2, log l_1 .. log l_D, (log a for rq), log sigma_w^2].
    """

    name: KernelName
    dim: int = 4

    @property
    def n_params(self) -> int:
        return 2 + self.dim + int(self.name == "rq")

    def bounds(self) -> list[tuple[float, float]]:
        pairs = [SIGNAL_VARIANCE_BOUNDS] + [LENGTH_SCALE_BOUNDS] * self.dim
        if self.name == "rq":
            pairs.append(RQ_SHAPE_BOUNDS)
        pairs.append(WHITE_NOISE_BOUNDS)
        return [(float(np.log(lo)), float(np.log(hi))) for lo, hi in pairs]

    def unpack(self, log_params: np.ndarray) -> dict[str, np.ndarray | float]:
        values = np.exp(np.asarray(log_params, dtype=float))
        out = {"signal_variance": values[0], "length_scales": values[1 : 1 + self.dim], "white_noise": values[-1]}
        if self.name == "rq":
            out["shape"] = values[1 + self.dim]
        return out

    def _arguments(self, log_params: np.ndarray) -> tuple[np.ndarray, float, int, float]:
        p = self.unpack(log_params)
        return 1.0 / np.asarray(p["length_scales"]), float(p["signal_variance"]), _KIND[self.name], float(p.get("shape", 1.0))

    def cross(self, a: np.ndarray, b: np.ndarray, log_params: np.ndarray) -> np.ndarray:
        """sigma_c^2 k_nu between two sets of standardised inputs (no white noise), (len a, len b)."""
        out = np.empty((len(a), len(b)))
        _cross(np.ascontiguousarray(a, dtype=float), np.ascontiguousarray(b, dtype=float), *self._arguments(log_params), out)
        return out

    def paired(self, a: np.ndarray, b: np.ndarray, log_params: np.ndarray) -> np.ndarray:
        """sigma_c^2 k_nu(a_i, b_i) row by row, (len a,)."""
        out = np.empty(len(a))
        _paired(np.ascontiguousarray(a, dtype=float), np.ascontiguousarray(b, dtype=float), *self._arguments(log_params), out)
        return out

    def gradient(self, x: np.ndarray, log_params: np.ndarray, alpha: np.ndarray, inverse_lower: np.ndarray) -> np.ndarray:
        """0.5 tr((alpha alpha^T - K^-1) dK/dlog theta) for every parameter but the white noise."""
        out = np.zeros(self.n_params - 1)
        _gradient(np.ascontiguousarray(x, dtype=float), *self._arguments(log_params), alpha, inverse_lower, out)
        return out


@numba.njit(cache=True)
def _correlation(q2, kind, shape):  # pragma: no cover - compiled
    if kind == 0:
        return np.exp(-0.5 * q2)
    if kind == 1:
        q = np.sqrt(3.0 * q2)
        return (1.0 + q) * np.exp(-q)
    if kind == 2:
        q = np.sqrt(5.0 * q2)
        return (1.0 + q + q * q / 3.0) * np.exp(-q)
    return (1.0 + q2 / (2.0 * shape)) ** (-shape)


@numba.njit(cache=True)
def _length_factor(q2, kind, shape):  # pragma: no cover - compiled
    """g(q) with d k_nu / d log l_d = g(q) * (dx_d / l_d)^2."""
    if kind == 0:
        return np.exp(-0.5 * q2)
    if kind == 1:
        return 3.0 * np.exp(-np.sqrt(3.0 * q2))
    if kind == 2:
        q = np.sqrt(5.0 * q2)
        return (5.0 / 3.0) * (1.0 + q) * np.exp(-q)
    return (1.0 + q2 / (2.0 * shape)) ** (-shape - 1.0)


@numba.njit(cache=True)
def _cross(a, b, inv_length, variance, kind, shape, out):  # pragma: no cover - compiled
    dim = a.shape[1]
    for i in range(a.shape[0]):
        for j in range(b.shape[0]):
            q2 = 0.0
            for d in range(dim):
                t = (a[i, d] - b[j, d]) * inv_length[d]
                q2 += t * t
            out[i, j] = variance * _correlation(q2, kind, shape)


@numba.njit(cache=True)
def _paired(a, b, inv_length, variance, kind, shape, out):  # pragma: no cover - compiled
    for i in range(a.shape[0]):
        q2 = 0.0
        for d in range(a.shape[1]):
            t = (a[i, d] - b[i, d]) * inv_length[d]
            q2 += t * t
        out[i] = variance * _correlation(q2, kind, shape)


@numba.njit(cache=True)
def _gradient(x, inv_length, variance, kind, shape, alpha, inverse, out):  # pragma: no cover - compiled
    # inverse holds K^-1 in its lower triangle (i >= j); each off-diagonal pair counts twice.
    n, dim = x.shape
    scaled = np.empty(dim)
    for j in range(n):
        for i in range(j, n):
            w = alpha[i] * alpha[j] - inverse[i, j]
            if i != j:
                w *= 2.0
            q2 = 0.0
            for d in range(dim):
                t = (x[i, d] - x[j, d]) * inv_length[d]
                scaled[d] = t * t
                q2 += scaled[d]
            out[0] += w * variance * _correlation(q2, kind, shape)
            if i == j:
                continue
            g = w * variance * _length_factor(q2, kind, shape)
            for d in range(dim):
                out[1 + d] += g * scaled[d]
            if kind == 3:
                base = 1.0 + q2 / (2.0 * shape)
                out[1 + dim] += w * variance * base ** (-shape) * shape * (-np.log(base) + (q2 / (2.0 * shape)) / base)
    for k in range(out.size):
        out[k] *= 0.5


# -- fitting ----------------------------------------------------------------------------------


def _factor(K: np.ndarray) -> np.ndarray | None:
    """Lower Cholesky factor (Fortran order, upper triangle zeroed), or None when K is not positive definite."""
    factor, info = lapack.dpotrf(np.asfortranarray(K), lower=1, clean=1, overwrite_a=1)
    return factor if info == 0 else None


def _covariance(kernel: Kernel, log_params: np.ndarray, inputs: GPInputs, noise: np.ndarray) -> np.ndarray:
    """K_y = S K0 S^T + diag(alpha_i + sigma_w^2) over the points (eq. 4.17)."""
    K = kernel.cross(inputs.x, inputs.x, log_params)
    if not inputs.is_direct:
        spread = inputs.spread()
        K = np.asarray((spread @ (spread @ K).T).T)
    K[np.diag_indices_from(K)] += noise + float(np.exp(log_params[-1]))
    return K


def log_marginal_likelihood(
    kernel: Kernel, log_params: np.ndarray, inputs: GPInputs, y: np.ndarray, noise: np.ndarray
) -> tuple[float, np.ndarray]:
    """Eq. 4.19 and its gradient in log-parameter space (inputs standardised)."""
    inputs = as_inputs(inputs)
    white = float(np.exp(log_params[-1]))
    L = _factor(_covariance(kernel, log_params, inputs, noise))
    if L is None:
        return -np.inf, np.zeros_like(log_params)
    alpha, _ = lapack.dpotrs(L, y, lower=1)
    lml = -0.5 * float(y @ alpha) - float(np.sum(np.log(np.diag(L)))) - 0.5 * len(y) * np.log(2.0 * np.pi)
    inverse, info = lapack.dpotri(L, lower=1)
    if info != 0:
        return -np.inf, np.zeros_like(log_params)
    white_gradient = 0.5 * white * float(np.sum(alpha**2) - np.sum(np.diag(inverse)))
    if not inputs.is_direct:
        # tr((a a^T - K^-1) S dK0 S^T) = tr((S^T a a^T S - S^T K^-1 S) dK0): the same sum over virtual inputs.
        spread = inputs.spread()
        full = np.tril(inverse) + np.tril(inverse, -1).T
        alpha = spread.T @ alpha
        inverse = np.asfortranarray(spread.T @ (spread.T @ full).T)
    gradient = kernel.gradient(inputs.x, log_params, alpha, inverse)
    return lml, np.append(gradient, white_gradient)


@dataclass(frozen=True)
class FittedGP:
    """A trained residual GP: kernel, hyper-parameters, training set and its Cholesky factor."""

    kernel: Kernel
    log_params: np.ndarray
    standardiser: Standardiser
    inputs: GPInputs  # standardised training inputs
    noise: np.ndarray  # alpha_i, in the units of the (possibly standardised) target
    y_mean: float
    y_scale: float
    log_likelihood: float
    cholesky: np.ndarray = field(repr=False)
    weights: np.ndarray = field(repr=False)

    def predict(self, inputs, return_std: bool = False, chunk: int = 8192):
        """Residual mean (and standard deviation) at raw inputs (GPInputs, or an (M, D) array of direct ones), eq. 4.20."""
        query = as_inputs(inputs)
        query = GPInputs(self.standardiser(query.x), query.owner, query.weight, query.n_points)
        train_spread = self.inputs.spread()
        virtual_weights = train_spread.T @ self.weights
        p = self.kernel.unpack(self.log_params)
        means, stds = [], []
        for _, part in query.chunks(chunk):
            k0 = self.kernel.cross(part.x, self.inputs.x, self.log_params)
            means.append(np.bincount(part.owner, part.weight * (k0 @ virtual_weights), minlength=part.n_points))
            if return_std:
                k_star = part.spread() @ np.asarray((train_spread @ k0.T).T)  # (points, training points)
                v = solve_triangular(self.cholesky, k_star.T, lower=True, check_finite=False)
                prior = self._prior_variance(part) + float(p["white_noise"])  # k(phi*, phi*) includes the white term
                stds.append(np.sqrt(np.maximum(prior - np.sum(v**2, axis=0), 0.0)))
        mean = self.y_mean + self.y_scale * np.concatenate(means) if means else np.zeros(0)
        if not return_std:
            return mean
        return mean, self.y_scale * (np.concatenate(stds) if stds else np.zeros(0))

    def _prior_variance(self, query: GPInputs) -> np.ndarray:
        """sum over pairs (u, v) of one point's virtual inputs of w_u w_v k0(x_u, x_v)."""
        variance = float(self.kernel.unpack(self.log_params)["signal_variance"])
        prior = np.bincount(query.owner, query.weight**2 * variance, minlength=query.n_points)
        for offset in range(1, len(query.x)):
            u = np.flatnonzero(query.owner[offset:] == query.owner[:-offset])
            if len(u) == 0:
                break  # virtual inputs are sorted by owner: no pair is further apart
            k0 = self.kernel.paired(query.x[u], query.x[u + offset], self.log_params)
            prior += np.bincount(query.owner[u], 2.0 * query.weight[u] * query.weight[u + offset] * k0, minlength=query.n_points)
        return prior

    def hyperparameters(self) -> dict[str, float | list[float]]:
        """The thesis' theta = (sigma_c, l_r, l_cos, l_sin, l_z, sigma_w), then l_xf, l_yf, plus the rq shape."""
        p = self.kernel.unpack(self.log_params)
        out = {
            "sigma_c": float(np.sqrt(p["signal_variance"])),
            "length_scales": [float(v) for v in p["length_scales"]],
            "sigma_w": float(np.sqrt(p["white_noise"])),
        }
        if "shape" in p:
            out["rq_shape"] = float(p["shape"])
        return out


def noise_variances(sigma: np.ndarray, alpha_scale: float) -> np.ndarray:
    """alpha_i = max(alpha_scale sigma_i^2, 1e-8), eq. 4.16."""
    return np.maximum(alpha_scale * np.asarray(sigma, dtype=float) ** 2, NOISE_FLOOR)


def fit_gp(
    features,
    residual: np.ndarray,
    sigma: np.ndarray,
    kernel: KernelName,
    alpha_scale: float,
    n_starts: int = 3,
    seed: int = 0,
    standardise_target: bool = True,
    initial: np.ndarray | None = None,
    max_iter: int = 200,
) -> FittedGP:
    """Maximise the log marginal likelihood from `n_starts` starts (the first at `initial` if given).

    `features`: GPInputs, or an (M, D) array of direct inputs.
    """
    standardiser, inputs, y, y_mean, y_scale = _prepared(features, residual, standardise_target)
    noise = noise_variances(sigma, alpha_scale)
    spec = Kernel(kernel, dim=inputs.x.shape[1])
    bounds = spec.bounds()

    def objective(log_params):
        value, gradient = log_marginal_likelihood(spec, log_params, inputs, y, noise)
        if not np.isfinite(value):
            return 1e25, np.zeros_like(log_params)
        return -value, -gradient

    best_params, best_value = None, np.inf
    for start in _starts(spec, n_starts, np.random.default_rng(seed), initial):
        result = minimize(objective, start, jac=True, method="L-BFGS-B", bounds=bounds, options={"maxiter": max_iter, "ftol": 1e-7})
        if result.fun < best_value:
            best_params, best_value = result.x, float(result.fun)
    return _condition(spec, best_params, standardiser, inputs, y, noise, y_mean, y_scale)


def gp_with_params(
    features,
    residual: np.ndarray,
    sigma: np.ndarray,
    kernel: KernelName,
    alpha_scale: float,
    log_params: np.ndarray,
    standardise_target: bool = True,
) -> FittedGP:
    """A GP conditioned on data with given hyper-parameters (no optimisation)."""
    standardiser, inputs, y, y_mean, y_scale = _prepared(features, residual, standardise_target)
    spec = Kernel(kernel, dim=inputs.x.shape[1])
    return _condition(spec, np.asarray(log_params, float), standardiser, inputs, y, noise_variances(sigma, alpha_scale), y_mean, y_scale)


def _prepared(features, residual, standardise_target: bool):
    """(standardiser, standardised inputs, standardised target, its mean and scale)."""
    raw = as_inputs(features)
    standardiser = Standardiser.fitted(raw.x)
    inputs = GPInputs(standardiser(raw.x), raw.owner, raw.weight, raw.n_points)
    residual = np.asarray(residual, dtype=float)
    y_mean, y_scale = (float(residual.mean()), float(residual.std()) or 1.0) if standardise_target else (0.0, 1.0)
    return standardiser, inputs, (residual - y_mean) / y_scale, y_mean, y_scale


def _starts(spec: Kernel, n_starts: int, rng: np.random.Generator, initial: np.ndarray | None) -> list[np.ndarray]:
    """The given start (or unit lengths and variance), then log-uniform random starts."""
    first = initial
    if first is None:
        first = np.log(np.concatenate([[1.0], np.ones(spec.dim), [1.0] if spec.name == "rq" else [], [1e-3]]))
    starts = [np.asarray(first, dtype=float)]
    for _ in range(n_starts - 1):
        draw = [rng.uniform(np.log(0.1), np.log(10.0))]
        draw += list(rng.uniform(np.log(0.1), np.log(10.0), spec.dim))
        if spec.name == "rq":
            draw.append(rng.uniform(np.log(0.1), np.log(10.0)))
        draw.append(rng.uniform(np.log(1e-6), np.log(1.0)))
        starts.append(np.asarray(draw))
    lo, hi = np.array(spec.bounds()).T
    return [np.clip(start, lo, hi) for start in starts]


def _condition(spec, log_params, standardiser, inputs: GPInputs, y, noise, y_mean, y_scale) -> FittedGP:
    L = _factor(_covariance(spec, log_params, inputs, noise))
    if L is None:
        raise ValueError("GP covariance is not positive definite at the given hyper-parameters")
    weights, _ = lapack.dpotrs(L, y, lower=1)
    lml = -0.5 * float(y @ weights) - float(np.sum(np.log(np.diag(L)))) - 0.5 * len(y) * np.log(2.0 * np.pi)
    return FittedGP(spec, np.asarray(log_params), standardiser, inputs, noise, y_mean, y_scale, lml, L, weights)
