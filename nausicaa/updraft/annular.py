"""The parametric surrogates of one measurement plane (thesis eqs. 4.7-4.13).

One family covers the three parametric models:

    w(x, y) = w0 + sum_f A_f(theta_f) exp(-((r_f - R_f) / delta_f)^2)
    A_f(theta) = a0_f + sum_{n=1..N} (a_nf cos n theta + b_nf sin n theta)

- the axisymmetric Gaussian plume: R_f = 0 and N = 0;
- the axisymmetric annular Gaussian: R_f free and N = 0;
- the harmonic annular Gaussian (HAG): R_f free and N >= 1.

The thesis writes a background w0_f per fan (eq. 4.7); the fans' backgrounds enter
the field only through their sum, so one background per plane is the same model
without the flat direction in the least-squares problem.

Fitting minimises sum_i rho(u_i^2) + R(Theta, gamma) with the variance-weighted
residual u_i = e_i / (f_scale[f_i] sigma_i) (eq. 4.12) and the ridge and soft-cap
penalties of eq. 4.13, under the bounds of eq. 4.11, from several starts. The
robust loss is folded into the residual vector (s_i = sign(u_i) sqrt(rho(u_i^2)),
so sum s_i^2 is the robust cost) so that the penalties can sit beside the data
residuals in one scipy.optimize.least_squares problem without being robustified.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field
from scipy.optimize import least_squares

Loss = Literal["linear", "soft_l1", "huber", "cauchy"]
ModelName = Literal["plume", "annular", "harmonic"]

DELTA_BOUNDS_M = (0.12, 1.0)  # ring thickness, eq. 4.11
RING_RADIUS_MAX_M = 1.5  # the largest ring the survey planes show is ~0.6 m; keep well clear of it
BACKGROUND_MARGIN_MPS = 1.0  # w0 within [min w - 1, max w + 1], eq. 4.11
CENTRE_TOLERANCE_M = 1e-9  # closer than this to a fan centre is at the centre (lattice nodes carry rounding)


@dataclass(frozen=True)
class RingModel:
    """The plane model for a set of fan centres; `ring` False pins R_f = 0 (the plume)."""

    centres: np.ndarray  # (F, 2)
    ring: bool
    order: int

    @classmethod
    def named(cls, name: ModelName, centres: np.ndarray, order: int = 0) -> "RingModel":
        centres = np.asarray(centres, dtype=float).reshape(-1, 2)
        if name == "plume":
            return cls(centres, ring=False, order=0)
        if name == "annular":
            return cls(centres, ring=True, order=0)
        if order < 1:
            raise ValueError("the harmonic annular Gaussian needs a Fourier order N >= 1")
        return cls(centres, ring=True, order=order)

    @property
    def n_fans(self) -> int:
        return len(self.centres)

    @property
    def block_size(self) -> int:
        """Parameters per fan: a0, [R], delta, a_1..a_N, b_1..b_N."""
        return 2 + int(self.ring) + 2 * self.order

    @property
    def n_params(self) -> int:
        return 1 + self.n_fans * self.block_size

    def names(self) -> list[str]:
        block = ["a0"] + (["r_ring"] if self.ring else []) + ["delta"]
        block += [f"a{n}" for n in range(1, self.order + 1)] + [f"b{n}" for n in range(1, self.order + 1)]
        return ["w0"] + [f"{name}_{f}" for f in range(self.n_fans) for name in block]

    # -- parameter vector <-> named blocks --------------------------------------------------

    def unpack(self, theta: np.ndarray) -> dict[str, np.ndarray]:
        """w0 (), a0 (F,), r_ring (F,), delta (F,), a (F, N), b (F, N) from theta (P,) or (..., P)."""
        theta = np.asarray(theta, dtype=float)
        blocks = theta[..., 1:].reshape(theta.shape[:-1] + (self.n_fans, self.block_size))
        column = 0

        def take(width: int) -> np.ndarray:
            nonlocal column
            part = blocks[..., column : column + width]
            column += width
            return part

        a0 = take(1)[..., 0]
        r_ring = take(1)[..., 0] if self.ring else np.zeros_like(a0)
        delta = take(1)[..., 0]
        a, b = take(self.order), take(self.order)
        return {"w0": theta[..., 0], "a0": a0, "r_ring": r_ring, "delta": delta, "a": a, "b": b}

    def pack(self, w0: float, a0, r_ring, delta, a=None, b=None) -> np.ndarray:
        a = np.zeros((self.n_fans, self.order)) if a is None else np.asarray(a, dtype=float).reshape(self.n_fans, self.order)
        b = np.zeros((self.n_fans, self.order)) if b is None else np.asarray(b, dtype=float).reshape(self.n_fans, self.order)
        columns = [np.asarray(a0, dtype=float)[:, None]]
        if self.ring:
            columns.append(np.asarray(r_ring, dtype=float)[:, None])
        columns += [np.asarray(delta, dtype=float)[:, None], a, b]
        return np.concatenate([[float(w0)], np.concatenate(columns, axis=1).ravel()])

    def bounds(self, w_min: float, w_max: float) -> tuple[np.ndarray, np.ndarray]:
        """Eq. 4.11: a0 >= 0, delta in [0.12, 1] m, w0 in [min w - 1, max w + 1]; 0 <= R <= 1.5 m."""
        lo_block = [0.0] + ([0.0] if self.ring else []) + [DELTA_BOUNDS_M[0]] + [-np.inf] * (2 * self.order)
        hi_block = [np.inf] + ([RING_RADIUS_MAX_M] if self.ring else []) + [DELTA_BOUNDS_M[1]] + [np.inf] * (2 * self.order)
        lo = np.concatenate([[w_min - BACKGROUND_MARGIN_MPS], np.tile(lo_block, self.n_fans)])
        hi = np.concatenate([[w_max + BACKGROUND_MARGIN_MPS], np.tile(hi_block, self.n_fans)])
        return lo, hi

    # -- evaluation ---------------------------------------------------------------------------

    def polar(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """r (M, F), cos theta (M, F), sin theta (M, F) of each point about each fan (eq. 4.1)."""
        offset = np.asarray(xy, dtype=float)[:, None, :] - self.centres[None, :, :]
        r = np.hypot(offset[..., 0], offset[..., 1])
        centre = r < CENTRE_TOLERANCE_M  # the azimuth is undefined at the centre: theta = 0 there
        safe = np.where(centre, 1.0, r)
        cos = np.where(centre, 1.0, offset[..., 0] / safe)
        sin = np.where(centre, 0.0, offset[..., 1] / safe)
        return np.where(centre, 0.0, r), cos, sin

    def harmonics(self, cos: np.ndarray, sin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """cos n theta, sin n theta for n = 1..N, each (M, F, N), by the angle-addition recurrence."""
        cos_n, sin_n = [cos], [sin]
        for _ in range(1, self.order):
            c, s = cos_n[-1], sin_n[-1]
            cos_n.append(c * cos - s * sin)
            sin_n.append(s * cos + c * sin)
        if self.order == 0:
            empty = np.zeros(cos.shape + (0,))
            return empty, empty
        return np.stack(cos_n, axis=-1), np.stack(sin_n, axis=-1)

    def evaluate(self, theta: np.ndarray, xy: np.ndarray) -> np.ndarray:
        return self._terms(theta, xy)[0]

    def _terms(self, theta: np.ndarray, xy: np.ndarray):
        p = self.unpack(theta)
        r, cos, sin = self.polar(xy)
        cos_n, sin_n = self.harmonics(cos, sin)
        strength = p["a0"] + np.sum(p["a"] * cos_n + p["b"] * sin_n, axis=-1)  # A_f(theta), (M, F)
        offset = (r - p["r_ring"]) / p["delta"]
        gauss = np.exp(-(offset**2))
        w = p["w0"] + np.sum(strength * gauss, axis=-1)
        return w, p, r, cos_n, sin_n, strength, offset, gauss

    def jacobian(self, theta: np.ndarray, xy: np.ndarray) -> np.ndarray:
        """dw/dtheta, (M, P), analytically."""
        _, p, _, cos_n, sin_n, strength, offset, gauss = self._terms(theta, xy)
        columns = [gauss[..., None]]  # d/da0
        if self.ring:
            columns.append((strength * gauss * 2.0 * offset / p["delta"])[..., None])  # d/dR
        columns.append((strength * gauss * 2.0 * offset**2 / p["delta"])[..., None])  # d/ddelta
        columns += [gauss[..., None] * cos_n, gauss[..., None] * sin_n]
        blocks = np.concatenate(columns, axis=-1)  # (M, F, block)
        return np.concatenate([np.ones((len(blocks), 1)), blocks.reshape(len(blocks), -1)], axis=1)


# -- the fitting problem ----------------------------------------------------------------------


class FitSettings(BaseModel):
    """Robust loss, per-fan f_scale and the regularisation gamma = (ridge, cap, kappa, eta, N) of eq. 4.13."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    loss: Loss = "soft_l1"
    f_scale: tuple[float, ...] = Field((1.0,), min_length=1)
    lambda_ridge: float = Field(0.0, ge=0.0)
    lambda_cap: float = Field(0.0, ge=0.0)
    kappa: float = Field(1.0, gt=0.0)
    eta: float = Field(0.0, ge=0.0)
    order: int = Field(0, ge=0)

    @property
    def gamma(self) -> tuple[float, float, float, float, int]:
        """(lambda_ridge, lambda_cap, kappa, eta, N) as the thesis writes it."""
        return (self.lambda_ridge, self.lambda_cap, self.kappa, self.eta, self.order)

    def fan_scales(self, n_fans: int) -> np.ndarray:
        if len(self.f_scale) == 1:
            return np.full(n_fans, self.f_scale[0])
        if len(self.f_scale) != n_fans:
            raise ValueError(f"f_scale has {len(self.f_scale)} values for {n_fans} fans; expected 1 or {n_fans}")
        return np.asarray(self.f_scale, dtype=float)


@dataclass(frozen=True)
class PlaneFit:
    theta: np.ndarray
    cost: float
    success: bool
    n_starts: int


def robust_rho(z: np.ndarray, loss: Loss) -> tuple[np.ndarray, np.ndarray]:
    """rho(z) and rho'(z) with scipy's definitions (z = u^2, unit scale)."""
    if loss == "linear":
        return z, np.ones_like(z)
    if loss == "soft_l1":
        root = np.sqrt(1.0 + z)
        return 2.0 * z / (root + 1.0), 1.0 / root  # 2(sqrt(1+z) - 1) without cancellation
    if loss == "huber":
        small = z <= 1.0
        root = np.sqrt(np.where(small, 1.0, z))
        return np.where(small, z, 2.0 * root - 1.0), np.where(small, 1.0, 1.0 / root)
    if loss == "cauchy":
        return np.log1p(z), 1.0 / (1.0 + z)
    raise ValueError(f"unknown loss {loss!r}")


def _robust_residuals(u: np.ndarray, loss: Loss) -> tuple[np.ndarray, np.ndarray]:
    """s(u) = sign(u) sqrt(rho(u^2)) and ds/du."""
    rho, drho = robust_rho(u**2, loss)
    s = np.sign(u) * np.sqrt(rho)
    ratio = np.divide(u, s, out=np.ones_like(u), where=np.abs(s) > 1e-12)
    return s, drho * ratio


class PlaneProblem:
    """Residuals and Jacobian of eq. 4.11 for one plane, for scipy.optimize.least_squares."""

    def __init__(self, model: RingModel, xy: np.ndarray, w: np.ndarray, sigma: np.ndarray, settings: FitSettings):
        self.model, self.xy, self.w = model, np.asarray(xy, float), np.asarray(w, float)
        r = model.polar(self.xy)[0]
        nearest = np.argmin(r, axis=1)
        self.scale = settings.fan_scales(model.n_fans)[nearest] * np.asarray(sigma, float)
        self.settings = settings
        # n^eta weights of the ridge and cap penalties, one per harmonic order.
        self.order_weight = np.arange(1, model.order + 1, dtype=float) ** settings.eta
        self.index = {name: value.astype(int) for name, value in model.unpack(np.arange(model.n_params, dtype=float)).items()}
        self._last = None

    def residuals(self, theta: np.ndarray) -> np.ndarray:
        s, _ = self._data_residuals(theta)
        return np.concatenate([s, self._penalties(theta)[0]])

    def jacobian(self, theta: np.ndarray) -> np.ndarray:
        _, ds = self._data_residuals(theta)
        data = (ds / self.scale)[:, None] * self.model.jacobian(theta, self.xy)
        return np.vstack([data, self._penalties(theta)[1]])

    def _data_residuals(self, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # least_squares asks for the residuals and then the Jacobian at the same point: keep the last one.
        if self._last is None or not np.array_equal(self._last[0], theta):
            u = (self.model.evaluate(theta, self.xy) - self.w) / self.scale
            self._last = (np.array(theta, copy=True), _robust_residuals(u, self.settings.loss))
        return self._last[1]

    def cost(self, theta: np.ndarray) -> float:
        return float(np.sum(self.residuals(theta) ** 2))

    def _penalties(self, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Ridge and cap terms of eq. 4.13 as residuals whose squares are the penalty, and their Jacobian.

        Rows: for every fan f and order n, sqrt(lambda_ridge n^eta) a_nf, the same for b_nf, and
        sqrt(lambda_cap n^eta) max(0, |(a_nf, b_nf)| - kappa a0_f).
        """
        model, s = self.model, self.settings
        if model.order == 0 or (s.lambda_ridge == 0.0 and s.lambda_cap == 0.0):
            return np.zeros(0), np.zeros((0, model.n_params))
        p, index = model.unpack(theta), self.index
        ridge = np.sqrt(s.lambda_ridge * self.order_weight)[None, :]  # (1, N)
        cap = np.sqrt(s.lambda_cap * self.order_weight)[None, :]
        magnitude = np.sqrt(p["a"] ** 2 + p["b"] ** 2 + 1e-12)  # (F, N)
        excess = magnitude - s.kappa * p["a0"][:, None]
        active = excess > 0.0
        n_terms = p["a"].size
        rows = np.concatenate([(ridge * p["a"]).ravel(), (ridge * p["b"]).ravel(), np.where(active, cap * excess, 0.0).ravel()])
        jac = np.zeros((3 * n_terms, model.n_params))
        term = np.arange(n_terms)
        ridge_all = np.broadcast_to(ridge, p["a"].shape).ravel()
        jac[term, index["a"].ravel()] = ridge_all
        jac[n_terms + term, index["b"].ravel()] = ridge_all
        gain = np.where(active, cap, 0.0)
        jac[2 * n_terms + term, index["a"].ravel()] = (gain * p["a"] / magnitude).ravel()
        jac[2 * n_terms + term, index["b"].ravel()] = (gain * p["b"] / magnitude).ravel()
        a0_columns = np.broadcast_to(index["a0"][:, None], p["a"].shape).ravel()
        jac[2 * n_terms + term, a0_columns] = -(gain * s.kappa).ravel()
        return rows, jac


def initial_guesses(model: RingModel, xy: np.ndarray, w: np.ndarray, n_starts: int, rng: np.random.Generator) -> list[np.ndarray]:
    """A deterministic start from the data near each fan, then random starts inside the bounds."""
    r = model.polar(xy)[0]
    background = float(np.median(w))
    peak = np.array([max(float(np.max(w[r[:, f] < 0.8], initial=background)) - background, 0.1) for f in range(model.n_fans)])
    starts = [model.pack(background, peak, np.full(model.n_fans, 0.3), np.full(model.n_fans, 0.3))]
    for _ in range(n_starts - 1):
        starts.append(
            model.pack(
                background,
                peak * rng.uniform(0.5, 1.5, model.n_fans),
                rng.uniform(0.0, 0.8, model.n_fans),
                rng.uniform(DELTA_BOUNDS_M[0], 0.7, model.n_fans),
                rng.normal(0.0, 0.1, (model.n_fans, model.order)) * peak[:, None],
                rng.normal(0.0, 0.1, (model.n_fans, model.order)) * peak[:, None],
            )
        )
    return starts


def fit_plane(
    model: RingModel,
    xy: np.ndarray,
    w: np.ndarray,
    sigma: np.ndarray,
    settings: FitSettings,
    n_starts: int = 8,
    seed: int = 0,
    max_nfev: int = 200,
    tolerance: float = 1e-6,
) -> PlaneFit:
    """Multi-start robust least squares of one plane (eq. 4.11); the lowest-cost start wins."""
    problem = PlaneProblem(model, xy, w, sigma, settings)
    lo, hi = model.bounds(float(np.min(w)), float(np.max(w)))
    best = None
    for start in initial_guesses(model, xy, w, n_starts, np.random.default_rng(seed)):
        start = np.clip(start, lo, hi)
        result = least_squares(
            problem.residuals, start, jac=problem.jacobian, bounds=(lo, hi), x_scale="jac",
            ftol=tolerance, xtol=tolerance, gtol=tolerance, max_nfev=max_nfev,
        )
        if best is None or result.cost < best.cost:
            best = result
    return PlaneFit(theta=best.x, cost=2.0 * float(best.cost), success=bool(best.success), n_starts=n_starts)
