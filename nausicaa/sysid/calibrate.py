"""Algorithms F.1 and F.2: staged residual calibration with held-out acceptance and a conservative Pareto choice.

F.1 (neutral still-air launches): fit staged longitudinal candidates on the training
records and keep those that preserve or improve the held-out longitudinal replay; add
lateral and coupling terms to the accepted proposal as joint candidates; among the
joint candidates that do not degrade the longitudinal replay, drop the dominated ones
and take the conservative local Pareto choice — of those within `pareto_tolerance`
of the lowest held-out lateral error, the one that moves the parameters least.

F.2 (pulse launches): with theta_aero* fixed, fit each surface's effectiveness scale on
its training pulses and keep it only if that surface's held-out replay is not degraded.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from nausicaa.dynamics.plant import PlantParams
from nausicaa.flight.records import ThrowRecord
from nausicaa.sysid.metrics import ReplayWeights, replay_scores, table_f8
from nausicaa.sysid.objective import ReplayObjective
from nausicaa.sysid.parameters import CalibrationParameter, apply, by_name, read_values, thesis_parameters
from nausicaa.sysid.records import ReplayStartEnvelope, lateral_confidence, pulse_axis, pulse_magnitude, screen
from nausicaa.sysid.replay import LONGITUDINAL, replay
from nausicaa.sysid.split import stratified_split, with_fallback

SURFACE_PARAMETER = {"aileron": "gamma_a_attached", "elevator": "gamma_e_attached", "rudder": "gamma_r_attached"}


class CalibrationSettings(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    heldout_fraction: float = Field(0.4, gt=0.0, lt=1.0)
    seed: int = 606  # Table F.7
    longitudinal_stages: list[list[str]] = [
        ["Cm_att"],
        ["Cm_att", "fuselage_drag_area"],
        ["Cm_att", "Cm_tr", "fuselage_drag_area"],
    ]
    lateral_candidates: list[list[str]] = [
        ["Cl_beta_attached", "Cn_beta_attached"],
        ["Cl_p_hat_attached", "Cn_r_hat_attached"],
        ["Cl_bias_attached", "Cn_bias_attached"],
        ["Cl_beta_attached", "Cn_beta_attached", "Cl_p_hat_attached", "Cn_r_hat_attached"],
        ["CY_beta_attached", "Cl_beta_attached", "Cn_beta_attached", "Cl_bias_attached", "Cn_bias_attached"],
    ]
    acceptance_tolerance: float = Field(0.02, ge=0.0, description="relative held-out degradation still 'preserved'")
    pareto_tolerance: float = Field(0.05, ge=0.0, description="lateral error within this fraction of the best counts")
    max_evaluations: int = Field(30, ge=2)
    weights: ReplayWeights = ReplayWeights()
    envelope: ReplayStartEnvelope = ReplayStartEnvelope()


@dataclass
class Candidate:
    stage: str
    names: list[str]
    theta: np.ndarray
    train_score: float
    heldout: dict[str, float]
    accepted: bool = False
    chosen: bool = False
    note: str = ""

    def row(self) -> dict:
        return {
            "stage": self.stage,
            "parameters": " ".join(self.names) or "(prior)",
            "values": " ".join(f"{v:.6g}" for v in self.theta),
            "train_score": self.train_score,
            "heldout_score": self.heldout["score"],
            "heldout_longitudinal": self.heldout["longitudinal"],
            "heldout_lateral": self.heldout["lateral"],
            "accepted": self.accepted,
            "chosen": self.chosen,
            "note": self.note,
        }


@dataclass
class Calibration:
    plant: PlantParams
    prior_plant: PlantParams
    estimates: dict[str, tuple[float, float]]  # name -> (prior, estimate)
    candidates: list[Candidate]
    train: list[ThrowRecord]
    heldout: list[ThrowRecord]
    pulse_train: list[ThrowRecord]
    pulse_heldout: list[ThrowRecord]
    rejected: list = field(default_factory=list)


class Calibrator:
    def __init__(self, base: PlantParams, settings: CalibrationSettings,
                 parameters: Sequence[CalibrationParameter] | None = None,
                 on_fit: Callable[[Candidate], None] | None = None):
        self.base = base
        self.settings = settings
        self.parameters = list(parameters or thesis_parameters())
        self.on_fit = on_fit or (lambda candidate: None)  # told after each candidate fit (progress)

    @property
    def planned_fits(self) -> int:
        """Candidate fits of a whole calibration: the staged longitudinal, the joint lateral, one per surface."""
        return len(self.settings.longitudinal_stages) + len(self.settings.lateral_candidates) + len(SURFACE_PARAMETER)

    # -- helpers --------------------------------------------------------------------------------

    def objective(self, records, names, base=None, channels=tuple(range(6))) -> ReplayObjective:
        return ReplayObjective(records, base or self.base, by_name(self.parameters, names), self.settings.weights,
                               lateral_weights=lateral_confidence(records) if records else None, channels=channels)

    def scores(self, plant: PlantParams, records: Sequence[ThrowRecord]) -> dict[str, float]:
        return replay_scores(replay(records, plant), self.settings.weights)

    def fit_candidate(self, stage: str, names: list[str], train, heldout, base=None,
                      channels=tuple(range(6))) -> Candidate:
        objective = self.objective(train, names, base, channels)
        theta, converged = objective.fit(self.settings.max_evaluations)
        plant = apply(objective.base, objective.parameters, theta)
        candidate = Candidate(stage, names, theta, self.scores(plant, train)["score"], self.scores(plant, heldout))
        candidate.note = "" if converged else "least squares stopped at its evaluation cap"
        self.on_fit(candidate)
        return candidate

    def preserves(self, value: float, reference: float) -> bool:
        return preserves(value, reference, self.settings.acceptance_tolerance)

    # -- Algorithm F.1 ------------------------------------------------------------------------------

    def neutral(self, train, heldout) -> tuple[PlantParams, list[Candidate]]:
        prior = Candidate("prior", [], np.array([]), self.scores(self.base, train)["score"], self.scores(self.base, heldout))
        prior.accepted = True
        longitudinal = self.longitudinal_stage(train, heldout, prior)
        best_long = min([c for c in [prior, *longitudinal] if c.accepted], key=lambda c: c.heldout["longitudinal"])
        long_plant = apply(self.base, by_name(self.parameters, best_long.names), best_long.theta)
        joint = self.lateral_stage(train, heldout, best_long)
        chosen = conservative_pareto_choice([best_long, *joint], best_long.heldout["longitudinal"],
                                            self.settings, self.parameters, self.base)
        chosen.chosen = True
        plant = apply(self.base, by_name(self.parameters, chosen.names), chosen.theta) if chosen.names else long_plant
        return plant, [prior, *longitudinal, *joint]

    def longitudinal_stage(self, train, heldout, prior: Candidate) -> list[Candidate]:
        candidates = []
        for names in self.settings.longitudinal_stages:
            # Longitudinal terms are fitted to the longitudinal channels only, so that lateral
            # errors they cannot explain do not bend them (the lateral stage comes next).
            candidate = self.fit_candidate("longitudinal", names, train, heldout, channels=LONGITUDINAL)
            candidate.accepted = self.preserves(candidate.heldout["longitudinal"], prior.heldout["longitudinal"])
            if not candidate.accepted:
                candidate.note = (candidate.note + "; " if candidate.note else "") + "held-out longitudinal degraded"
            candidates.append(candidate)
        return candidates

    def lateral_stage(self, train, heldout, longitudinal: Candidate) -> list[Candidate]:
        # Joint candidates refit the accepted longitudinal terms together with the lateral ones,
        # starting from the same prior: the prior is the thesis model, not the previous stage.
        candidates = []
        for lateral in self.settings.lateral_candidates:
            names = [*longitudinal.names, *[n for n in lateral if n not in longitudinal.names]]
            candidates.append(self.fit_candidate("joint", names, train, heldout))
        return candidates

    # -- Algorithm F.2 ------------------------------------------------------------------------------

    def surfaces(self, plant: PlantParams, train, heldout) -> tuple[PlantParams, list[Candidate]]:
        candidates = []
        for axis, name in SURFACE_PARAMETER.items():
            axis_train = [r for r in train if pulse_axis(r) == axis]
            axis_heldout = [r for r in heldout if pulse_axis(r) == axis]
            if not axis_train:
                continue
            reference = self.scores(plant, axis_heldout)["score"] if axis_heldout else np.inf
            candidate = self.fit_candidate(f"surface:{axis}", [name], axis_train, axis_heldout, base=plant)
            if not axis_heldout:
                candidate.note = "no held-out pulse on this surface: not accepted"
            candidate.accepted = bool(axis_heldout) and self.preserves(candidate.heldout["score"], reference)
            if candidate.accepted:
                candidate.chosen = True
                plant = apply(plant, by_name(self.parameters, [name]), candidate.theta)
            elif axis_heldout:
                candidate.note = "held-out replay degraded"
            candidates.append(candidate)
        return plant, candidates

    # -- the whole procedure -----------------------------------------------------------------------------

    def calibrate(self, records: Sequence[ThrowRecord]) -> Calibration:
        kept, rejected = screen(records, self.settings.envelope)
        neutral = [r for r in kept if pulse_axis(r) is None]
        pulses = [r for r in kept if pulse_axis(r) is not None]
        if len(neutral) < 2:
            raise ValueError(f"calibration needs at least 2 usable neutral launches; found {len(neutral)} "
                             f"({len(rejected)} rejected)")
        train, heldout = self.split(neutral, [r.session for r in neutral])
        plant, candidates = self.neutral(train, heldout)
        groups = with_fallback([f"{pulse_axis(r)}:{pulse_magnitude(r):+.1f}" for r in pulses],
                               [pulse_axis(r) or "" for r in pulses])
        pulse_train, pulse_heldout = self.split(pulses, groups) if pulses else ([], [])
        plant, surface_candidates = self.surfaces(plant, pulse_train, pulse_heldout)
        prior_values, values = read_values(self.base, self.parameters), read_values(plant, self.parameters)
        estimates = {p.name: (float(a), float(b)) for p, a, b in zip(self.parameters, prior_values, values)}
        return Calibration(plant, self.base, estimates, candidates + surface_candidates, train, heldout,
                           pulse_train, pulse_heldout, rejected)

    def split(self, records, groups):
        train_index, heldout_index = stratified_split(groups, self.settings.heldout_fraction, self.settings.seed)
        return [records[i] for i in train_index], [records[i] for i in heldout_index]


def conservative_pareto_choice(candidates: Sequence[Candidate], longitudinal_reference: float,
                               settings: CalibrationSettings, parameters, base: PlantParams) -> Candidate:
    """The conservative local Pareto candidate (Algorithm F.1 line 13); see the module docstring."""
    tolerance = settings.acceptance_tolerance
    admissible = [c for c in candidates if preserves(c.heldout["longitudinal"], longitudinal_reference, tolerance)]
    for candidate in candidates:
        candidate.accepted = candidate in admissible and not candidate.stage == "prior"
        if candidate not in admissible:
            candidate.note = (candidate.note + "; " if candidate.note else "") + "degrades held-out longitudinal"
    front = [c for c in admissible if not any(dominates(o, c, settings.pareto_tolerance) for o in admissible)]
    best_lateral = min(c.heldout["lateral"] for c in front)
    near = [c for c in front if c.heldout["lateral"] <= best_lateral * (1.0 + settings.pareto_tolerance) + 1e-12]
    return min(near, key=lambda c: (movement(c, parameters, base), len(c.names)))


def preserves(value: float, reference: float, tolerance: float) -> bool:
    """Held-out error `value` preserves or improves on `reference` (within a relative tolerance)."""
    return value <= reference * (1.0 + tolerance) + 1e-12


def dominates(a: Candidate, b: Candidate, tolerance: float = 0.0) -> bool:
    """a is no worse on either held-out score and better by more than `tolerance` (relative) on one.

    With a tolerance this is epsilon-dominance: a candidate a hair worse than another
    stays on the front, so the conservative choice can still prefer it.
    """
    pa, pb = (a.heldout["longitudinal"], a.heldout["lateral"]), (b.heldout["longitudinal"], b.heldout["lateral"])
    return all(x <= y for x, y in zip(pa, pb)) and any(x < y * (1.0 - tolerance) for x, y in zip(pa, pb))


def movement(candidate: Candidate, parameters, base: PlantParams) -> float:
    """How far a candidate moves from the prior, in prior standard deviations."""
    if not candidate.names:
        return 0.0
    chosen = by_name(parameters, candidate.names)
    prior = read_values(base, chosen)
    sd = np.array([p.prior_sd for p in chosen])
    return float(np.linalg.norm((candidate.theta - prior) / sd))


def heldout_report(calibration: Calibration, weights: ReplayWeights) -> tuple[dict, dict]:
    """Table F.8 on the neutral held-out records, before (prior plant) and after calibration."""
    before = table_f8(replay(calibration.heldout, calibration.prior_plant), weights)
    after = table_f8(replay(calibration.heldout, calibration.plant), weights)
    return before, after
