"""Closing the loop: from a calibrated plant and measured throws to the named effects it lacks.

:func:`discover` runs the whole procedure on plain records and a plant:

1. equation errors of the training throws and every candidate's regressor
   (:mod:`~nausicaa.discovery.residuals`, :mod:`~nausicaa.discovery.candidates`);
2. attribution — selection, coefficients, bootstrap intervals, q-values, ranking
   (:mod:`~nausicaa.discovery.attribution`);
3. the held-out test: every candidate is added at its coefficient and the held-out
   throws are replayed (``nausicaa.sysid.replay``) — the fall of the held-out replay error,
   as a fraction of the calibrated plant's, is its held-out improvement;
4. adoption in rank order: a candidate is *found* when it is significant after FDR
   control, its effect type accepts its coefficient, and adding it to the plant with the
   effects found before it lowers the held-out replay error by at least
   ``min_heldout_improvement`` of the calibrated plant's error, throw by throw and not by
   chance: the one-sided Wilcoxon signed-rank test of the per-throw errors must reject "no
   gain" at ``heldout_alpha``. (Without it, at the replay's noise floor — where the launch
   state's own errors decide — a physically negligible term can shift the median by 5 %.)
5. the found coefficients are refined jointly by Gauss–Newton (the regressors relinearised
   at the current estimate, which matters for the actuator-side effects: a delay or an
   offset acts through the nonlinear surface response) and their intervals bootstrapped
   again at the refined point;
6. before / after: equation-error RMS per axis and the Table F.8 replay metrics on the
   held-out throws.

The **held-out replay error** is the median over the held-out throws of each throw's replay
objective (eq. 6.18 without its prior: the mean over samples of the weighted squared error of
x, y, z, φ, θ, ψ). The mean over throws — sysid's held-out score, Table F.8 — is reported
too, but it does not decide: a throw that crosses a stall bifurcation (the twin's elevator
pulses do) replays into the other branch from a launch-state error of 0.1 rad/s, and its
error, tens of times the others', then decides the mean whatever the model.

The records must be still-air throws: the model's prediction needs the air the glider
flew through, and this procedure assumes none.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from pydantic import BaseModel, ConfigDict, Field
from scipy.stats import wilcoxon

from nausicaa.dynamics.plant import PlantParams
from nausicaa.flight.records import ThrowRecord
from nausicaa.sysid.metrics import ReplayWeights, replay_scores, table_f8, weighted_errors
from nausicaa.sysid.replay import Replay, replay
from nausicaa.discovery.attribution import (
    Attribution,
    AttributionSettings,
    Design,
    attribute,
    axis_noise,
    design,
    least_squares,
    statistics,
)
from nausicaa.discovery.candidates import Library, default_library, regressors, with_coefficients
from nausicaa.discovery.residuals import (
    Differentiation,
    EquationError,
    MeasuredMotion,
    equation_errors,
    equation_rms,
    measure_motions,
)


class DiscoverySettings(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    differentiation: Differentiation = Differentiation()
    attribution: AttributionSettings = AttributionSettings()
    library: Library = Field(default_factory=default_library)
    min_heldout_improvement: float = Field(0.05, gt=0.0, lt=1.0, description="fall of the held-out replay error "
                                           "(median over throws), as a fraction of the calibrated plant's, an effect "
                                           "must bring to be found")
    heldout_alpha: float = Field(0.05, gt=0.0, lt=1.0, description="level of the one-sided Wilcoxon signed-rank "
                                 "test that an effect lowers the per-throw held-out replay errors")
    max_found: int = Field(5, ge=1, description="at most this many effects are adopted")
    refine_iterations: int = Field(4, ge=0, description="Gauss-Newton relinearisations of the found coefficients")
    weights: ReplayWeights = ReplayWeights()


@dataclass
class CandidateResult:
    """One row of the candidate table."""

    name: str
    unit: str
    excited: bool
    selected: bool
    coefficient: float
    low: float
    high: float
    p_value: float
    q_value: float
    sign_flip: float
    variance_explained: float
    rank: int
    heldout_improvement: float  # alone, at its coefficient, as a fraction of the plant's error; NaN when not tested
    heldout_p: float  # Wilcoxon p of that gain
    marginal_improvement: float = float("nan")  # on top of the effects found before it, when tested
    marginal_p: float = float("nan")
    found: bool = False
    note: str = ""


@dataclass
class Evaluation:
    """A plant on the held-out throws: equation error and replay."""

    errors: list[EquationError]
    replays: list[Replay]
    equation_rms: dict[str, float]
    throw_errors: np.ndarray  # (throws,) each throw's replay objective
    replay_error: float  # their median: what discovery decides on
    replay_score: float  # mean over throws (sysid's held-out score)
    table_f8: dict[str, float]


@dataclass
class Discovery:
    plant: PlantParams  # the plant discovery started from
    found_plant: PlantParams  # with the found effects at their refined coefficients
    found: dict[str, float]  # name -> refined coefficient
    found_specs: list[dict]  # the plant effects entries
    candidates: list[CandidateResult]
    attribution: Attribution
    noise: np.ndarray  # (6,) the noise level each axis was normalised by (N, N m)
    train_errors: list[EquationError]  # the training throws' equation error, before
    train_after: list[EquationError]  # and with the found effects
    before: Evaluation
    after: Evaluation
    skipped: dict[str, str] = field(default_factory=dict)  # record id -> why it was left out

    def candidate(self, name: str) -> CandidateResult:
        return next(c for c in self.candidates if c.name == name)

    @property
    def ranked(self) -> list[CandidateResult]:
        return sorted(self.candidates, key=lambda c: c.rank)


def discover(plant: PlantParams, train: Sequence[ThrowRecord], heldout: Sequence[ThrowRecord],
             settings: DiscoverySettings = DiscoverySettings(), progress=None) -> Discovery:
    """Steps 1–6 of the module docstring; ``progress(message)`` is told what is being done."""
    say = progress or (lambda message: None)
    library = settings.library
    diff = settings.differentiation
    train_motions, skipped = measure_motions(train, diff)
    heldout_motions, skipped_heldout = measure_motions(heldout, diff)
    skipped.update(skipped_heldout)
    if len(train_motions) < 2:
        raise ValueError(f"discovery needs at least two usable training throws; found {len(train_motions)}")
    if not heldout_motions:
        raise ValueError("discovery needs at least one usable held-out throw to test what it finds")
    say(f"equation errors and {len(library)} regressors on {len(train_motions)} training throws")
    errors = equation_errors(plant, train_motions, diff)
    scale = axis_noise(errors, settings.attribution.noise_floor)
    attribution = attribute(design(errors, regressors(plant, train_motions, library, diff), scale), library.names,
                            settings.attribution)
    before = evaluate(plant, heldout_motions, heldout, settings)
    say(f"held-out replay of every candidate on {len(heldout)} throws")
    alone = heldout_gains(plant, library, attribution, heldout, settings.weights, before)
    rows = candidate_rows(library, attribution, alone)
    found = adopt_in_rank_order(plant, library, rows, heldout, settings, before)
    say(f"found {', '.join(found) or 'nothing'}")
    refined, low, high = refine(plant, library, found, train_motions, scale, settings)
    for name in found:
        row = next(r for r in rows if r.name == name)
        row.coefficient, row.low, row.high = refined[name], low[name], high[name]
    specs = [library[name].spec(value) for name, value in refined.items()]
    found_plant = plant.with_effects(*specs) if specs else plant
    after = evaluate(found_plant, heldout_motions, heldout, settings)
    train_after = equation_errors(found_plant, train_motions, diff) if specs else errors
    return Discovery(plant=plant, found_plant=found_plant, found=refined, found_specs=specs, candidates=rows,
                     attribution=attribution, noise=scale, train_errors=errors, train_after=train_after,
                     before=before, after=after, skipped=skipped)


def evaluate(plant: PlantParams, motions: Sequence[MeasuredMotion], records: Sequence[ThrowRecord],
             settings: DiscoverySettings) -> Evaluation:
    """Equation error and replay of the plant on the (held-out) throws."""
    errors = equation_errors(plant, motions, settings.differentiation)
    replays = replay(records, plant)
    per_throw = throw_errors(replays, settings.weights)
    return Evaluation(errors=errors, replays=replays, equation_rms=equation_rms(errors), throw_errors=per_throw,
                      replay_error=float(np.median(per_throw)) if len(per_throw) else float("nan"),
                      replay_score=replay_scores(replays, settings.weights)["score"],
                      table_f8=table_f8(replays, settings.weights))


def throw_errors(replays: Sequence[Replay], weights: ReplayWeights) -> np.ndarray:
    """Each throw's replay objective: the mean over samples of the weighted squared error (eq. 6.18)."""
    return np.array([np.mean(weighted_errors(r, weights) ** 2, axis=0).sum() for r in replays])


@dataclass(frozen=True)
class Gain:
    """What a plant change does to the held-out replay."""

    improvement: float  # fall of the median per-throw error, as a fraction of the calibrated plant's
    p_value: float  # one-sided Wilcoxon signed-rank test of the per-throw errors

    def passes(self, threshold: float, alpha: float) -> bool:
        return self.improvement >= threshold and self.p_value <= alpha


def gain(current: np.ndarray, trial: np.ndarray, before: float) -> Gain:
    improvement = (np.median(current) - np.median(trial)) / before if before > 0 else 0.0
    moved = np.abs(current - trial) > 1e-12 * max(float(np.max(current)), 1e-300)
    if moved.sum() < 2:
        return Gain(float(improvement), 1.0)
    p = wilcoxon(current[moved], trial[moved], alternative="greater").pvalue
    return Gain(float(improvement), float(p))


def heldout_gains(plant: PlantParams, library: Library, attribution: Attribution, heldout: Sequence[ThrowRecord],
                  weights: ReplayWeights, before: Evaluation) -> dict[str, Gain]:
    """The held-out gain of each candidate alone at its coefficient (one batch of replays)."""
    tested = [(c, attribution.coefficient[k]) for k, c in enumerate(library.candidates)
              if attribution.excited[k] and c.admissible(attribution.coefficient[k])]
    if not tested or not heldout:
        return {}
    errors = heldout_errors([with_coefficients(plant, [c], [v]) for c, v in tested], heldout, weights)
    return {c.name: gain(before.throw_errors, e, before.replay_error) for (c, _), e in zip(tested, errors)}


def heldout_errors(plants: Sequence[PlantParams], records: Sequence[ThrowRecord], weights: ReplayWeights
                   ) -> list[np.ndarray]:
    """Per plant, the per-throw replay errors on the records, in as few batches of rollouts as possible.

    Plants with a numpy ``loads`` effect fly in a batch of their own: one such plant takes the
    whole batch off the simulator's compiled still-air path.
    """
    out: list[np.ndarray] = [np.array([])] * len(plants)
    slow = [any(e.term.has_loads() for e in p.bound_effects()) for p in plants]
    for group in ([i for i, s in enumerate(slow) if not s], [i for i, s in enumerate(slow) if s]):
        if not group:
            continue
        n = len(records)
        flown = replay(list(records) * len(group), [plants[i] for i in group for _ in range(n)])
        for k, i in enumerate(group):
            out[i] = throw_errors(flown[k * n:(k + 1) * n], weights)
    return out


def candidate_rows(library: Library, attribution: Attribution, alone: dict[str, Gain]) -> list[CandidateResult]:
    rank = {index: position + 1 for position, index in enumerate(attribution.rank())}
    rows = []
    for k, candidate in enumerate(library.candidates):
        a = attribution
        note = "" if a.excited[k] else "not excited by the training throws"
        if a.excited[k] and candidate.name not in alone:
            note = f"coefficient {a.coefficient[k]:.4g} is not admissible for {candidate.effect['name']}"
        rows.append(CandidateResult(
            name=candidate.name, unit=candidate.unit, excited=bool(a.excited[k]), selected=bool(a.support[k]),
            coefficient=float(a.coefficient[k]), low=float(a.low[k]), high=float(a.high[k]),
            p_value=float(a.p_value[k]), q_value=float(a.q_value[k]), sign_flip=float(a.sign_flip[k]),
            variance_explained=float(a.variance_explained[k]), rank=rank[k],
            heldout_improvement=alone[candidate.name].improvement if candidate.name in alone else float("nan"),
            heldout_p=alone[candidate.name].p_value if candidate.name in alone else float("nan"), note=note,
        ))
    return rows


def adopt_in_rank_order(plant: PlantParams, library: Library, rows: Sequence[CandidateResult],
                        heldout: Sequence[ThrowRecord], settings: DiscoverySettings, before: Evaluation
                        ) -> dict[str, float]:
    """Name -> coefficient of the found effects (step 4 of the module docstring).

    The significant candidates are tried in rank order, each on top of the effects found so
    far; after every find the scan starts again from the top, because an effect can be hidden
    in the held-out replay by a larger one not yet added.
    """
    waiting = [r for r in sorted(rows, key=lambda r: r.rank)
               if r.excited and r.q_value <= settings.attribution.fdr and library[r.name].admissible(r.coefficient)]
    found: dict[str, float] = {}
    current, errors = plant, before.throw_errors
    while waiting and len(found) < settings.max_found:
        for row in waiting:
            trial = with_coefficients(current, [library[row.name]], [row.coefficient])
            trial_errors = heldout_errors([trial], heldout, settings.weights)[0]
            result = gain(errors, trial_errors, before.replay_error)
            row.marginal_improvement, row.marginal_p = result.improvement, result.p_value
            if result.passes(settings.min_heldout_improvement, settings.heldout_alpha):
                row.found, row.note = True, ""
                found[row.name] = row.coefficient
                current, errors = trial, trial_errors
                waiting.remove(row)
                break
            row.note = "significant, but no held-out gain on top of the effects found before it"
        else:
            break
    return found


def refine(plant: PlantParams, library: Library, found: dict[str, float], motions: Sequence[MeasuredMotion],
           scale: np.ndarray, settings: DiscoverySettings) -> tuple[dict[str, float], dict[str, float], dict[str, float]]:
    """Gauss–Newton on the found coefficients, then their bootstrap interval at the refined point."""
    if not found:
        return {}, {}, {}
    names = list(found)
    sub = Library(candidates=tuple(library[n] for n in names))
    beta = np.array([found[n] for n in names])
    diff = settings.differentiation
    for _ in range(settings.refine_iterations):
        data = _linearised(plant, sub, beta, motions, scale, diff)
        step = _least_squares_all(data)
        candidate = beta + step
        if not all(c.admissible(v) for c, v in zip(sub.candidates, candidate)):
            break
        converged = np.all(np.abs(step) < 1e-3 * np.array([c.step for c in sub.candidates]))
        beta = candidate
        if converged:
            break
    data = _linearised(plant, sub, beta, motions, scale, diff)
    low, high = _bootstrap_interval(data, settings.attribution)
    return ({n: float(v) for n, v in zip(names, beta)}, {n: float(v) for n, v in zip(names, beta + low)},
            {n: float(v) for n, v in zip(names, beta + high)})


def _linearised(plant: PlantParams, sub: Library, beta: np.ndarray, motions: Sequence[MeasuredMotion],
                scale: np.ndarray, diff: Differentiation) -> Design:
    """The design of the found candidates at coefficients beta: that plant's residual, the regressors there."""
    errors = equation_errors(with_coefficients(plant, sub.candidates, beta), motions, diff)
    return design(errors, regressors(plant, motions, sub, diff, present=dict(zip(sub.names, beta))), scale)


def _least_squares_all(data: Design) -> np.ndarray:
    X, y = np.vstack(data.X), np.concatenate(data.y)
    return np.linalg.lstsq(X, y, rcond=None)[0]


def _bootstrap_interval(data: Design, settings: AttributionSettings) -> tuple[np.ndarray, np.ndarray]:
    """Percentile interval of the Gauss–Newton step over throw resamples (centred on the refined point)."""
    unit = np.linalg.norm(np.vstack(data.X), axis=0)
    unit = np.where(unit > 0, unit, 1.0)
    stats = statistics(data, np.arange(data.n_candidates), unit)
    rng = np.random.default_rng(settings.seed)
    n = stats.gram.shape[0]
    weights = rng.multinomial(n, np.full(n, 1.0 / n), size=settings.bootstrap_draws).astype(float)
    steps = least_squares(np.tensordot(weights, stats.gram, 1), weights @ stats.cross, np.arange(data.n_candidates))
    full = least_squares(*stats.total()[:2], np.arange(data.n_candidates))
    tail = 0.5 * (1.0 - settings.interval)
    low, high = np.quantile(steps - full, [tail, 1.0 - tail], axis=0)
    return low / unit, high / unit
