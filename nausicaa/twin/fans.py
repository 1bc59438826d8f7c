"""The truth fan field W(p, t): swirling annular jets that merge, with turbulence that varies in space.

Each fan is an axial drum fan blowing upward from an outlet plane at
``outlet_height_m`` above the floor. Its mean jet, at height zeta above the
outlet and radius r from its axis, is a ring: a split Gaussian in r (the inner
side, towards the hub, is thicker than the outer shear layer) whose radius,
thicknesses and peak change with zeta (section 4.2: the peak is off the axis,
spreads and weakens with height). The ring strength varies with azimuth through
first and second harmonics whose phase twists with height, as the swirl
carries the asymmetry round. Beyond the mean vertical velocity that the
surrogates model, the truth carries swirl and radial outflow, a merging term
that lifts the air between neighbouring fans, the ground effect of the outlet
height, the fan-speed law, and turbulence whose intensity is largest in the
jets' shear layers and grows where neighbouring fans disturb each other's
inflow (thesis 4.2, App. C).

Heights: arena z is above the floor; zeta = z - outlet_height_m is the
"z_fan" of the thesis grids.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from nausicaa.arena.geometry import FOUR_FAN_LAYOUT, SINGLE_FAN_LAYOUT, random_fan_layout
from nausicaa.twin.turbulence import ModeSpectrum, RandomModes, broadcast_times

NOMINAL_OUTLET_HEIGHT_M = 0.33  # the baseline outlet height of the thesis surveys (App. C.1)
NOMINAL_SPEED_RPM = 9600.0  # the adopted (higher) fan speed of section 4.2
OUTLET_TAPER_M = 0.03
MAX_HARMONICS = 0.9  # the harmonics together never exceed this fraction of the ring strength  # below the outlet plane the jet has not formed: it fades over this depth


class Frozen(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class JetShape(Frozen):
    """The mean jet of one fan at nominal outlet height and speed, as a function of height zeta."""

    peak_mps: float = Field(6.26, gt=0.0, description="ring peak extrapolated to the outlet plane")
    decay_height_m: float = Field(0.94, gt=0.0, description="length of the jet's potential core")
    decay_exponent: float = Field(1.06, ge=1.0, le=8.0, description="peak(zeta) = peak / (1 + (zeta / decay)^n)^(1/n)")
    ring_radius_m: float = Field(0.456, gt=0.0, description="ring radius at the outlet plane")
    ring_spread: float = Field(0.125, ge=0.0, description="d(ring radius)/d(zeta)")
    inner_thickness_m: float = Field(0.381, gt=0.0, description="split-Gaussian width towards the axis")
    outer_thickness_m: float = Field(0.05, gt=0.0, description="split-Gaussian width away from the axis")
    thickness_growth: float = Field(0.1075, ge=0.0, description="d(thickness)/d(zeta), both sides")
    harmonic_1: float = Field(0.047, ge=0.0, le=0.6, description="first azimuthal harmonic, relative to the ring strength")
    harmonic_2: float = Field(0.119, ge=0.0, le=0.4, description="second azimuthal harmonic, relative")
    harmonic_growth: float = Field(0.426, ge=0.0, le=0.5, description="d(harmonic_1 and harmonic_2, relative)/d(zeta)")
    harmonic_twist_deg_per_m: float = Field(-5.8, description="how far the asymmetry turns per metre of height")
    swirl_ratio: float = Field(0.3, ge=0.0, le=1.0, description="tangential / vertical velocity in the jet at the outlet")
    swirl_decay_height_m: float = Field(1.2, gt=0.0)

    @model_validator(mode="after")
    def _ring_stays_positive(self) -> "JetShape":
        if self.harmonic_1 + self.harmonic_2 >= 1.0:
            raise ValueError(
                f"harmonic_1 + harmonic_2 must be below 1 so the ring strength stays positive; "
                f"found {self.harmonic_1} + {self.harmonic_2}"
            )
        return self


class Merging(Frozen):
    """Lift raised between neighbouring fans: proportional to the overlap of their wide skirts."""

    lift_mps: float = Field(0.45, ge=0.0, description="background lift where two skirts overlap fully, at the outlet")
    decay_height_m: float = Field(3.0, gt=0.0, description="the merged lift falls as 1 / (1 + zeta / decay)")
    skirt_width_m: float = Field(1.6, gt=0.0, description="Gaussian width of a fan's skirt at the outlet")
    skirt_growth: float = Field(0.1, ge=0.0, description="d(skirt width)/d(zeta)")


class Turbulence(Frozen):
    """Standard deviation of the velocity fluctuations and how they are correlated."""

    ambient_sigma_mps: float = Field(0.09, ge=0.0, description="room draughts, vertical component")
    jet_ratio: float = Field(0.065, ge=0.0, description="sigma / local jet strength in a lone fan's shear layer, at the outlet")
    jet_ratio_growth: float = Field(0.6, ge=0.0, description="d(jet_ratio, relative)/d(zeta): the jet grows more turbulent as it develops")
    merging_ratio: float = Field(0.25, ge=0.0, description="sigma / merged lift between fans")
    shear_layer_widening: float = Field(2.2, ge=1.0, description="turbulent ring thickness / mean ring thickness")
    neighbour_gain: float = Field(1.0, ge=0.0, description="extra jet_ratio per unit neighbour overlap (disturbed inflow)")
    neighbour_width_m: float = Field(2.0, gt=0.0, description="Gaussian reach of a neighbour's disturbance")
    lateral_ratio: float = Field(0.7, ge=0.0, description="horizontal / vertical fluctuation level")
    spectrum: ModeSpectrum = ModeSpectrum()


class GroundEffect(Frozen):
    """A fan close to the floor starves its intake: peak and decay height scale with 1 - exp(-h / h_intake)."""

    intake_height_m: float = Field(0.2, gt=0.0)


class Fan(Frozen):
    """One fan: centre, strength, the orientation of its asymmetry and its own turbulence level."""

    x_m: float
    y_m: float
    strength: float = Field(1.0, gt=0.0, description="multiplies the jet (per-fan spread, Table F.15)")
    harmonic_1_phase_deg: float = 0.0
    harmonic_2_phase_deg: float = 0.0
    turbulence_scale: float = Field(1.0, gt=0.0)
    rotation: int = Field(1, description="+1 counter-clockwise seen from above, -1 clockwise")

    @model_validator(mode="after")
    def _rotation_is_a_sign(self) -> "Fan":
        if self.rotation not in (-1, 1):
            raise ValueError(f"rotation must be +1 or -1; found {self.rotation}")
        return self


class FanFieldParams(Frozen):
    """Everything that defines the truth fan field; `seed` fixes its turbulence."""

    fans: tuple[Fan, ...] = ()
    outlet_height_m: float = Field(NOMINAL_OUTLET_HEIGHT_M, gt=0.0, lt=3.0)
    speed_rpm: float = Field(NOMINAL_SPEED_RPM, gt=0.0)
    jet: JetShape = JetShape()
    merging: Merging = Merging()
    turbulence: Turbulence = Turbulence()
    ground_effect: GroundEffect = GroundEffect()
    seed: int = 0


# Per-fan strengths and asymmetry phases of the two thesis layouts, calibrated to
# the measured grids (nausicaa.twin.calibrate); the order is that of Table F.15.
SINGLE_FAN = (Fan(x_m=4.2, y_m=2.4, strength=1.014, harmonic_1_phase_deg=-148.6, harmonic_2_phase_deg=37.4),)
FOUR_FANS = (
    Fan(x_m=3.0, y_m=3.6, strength=0.925, harmonic_1_phase_deg=33.8, harmonic_2_phase_deg=-11.4),
    Fan(x_m=5.4, y_m=3.6, strength=0.734, harmonic_1_phase_deg=102.7, harmonic_2_phase_deg=-38.9, turbulence_scale=1.2),
    Fan(x_m=3.0, y_m=1.2, strength=0.784, harmonic_1_phase_deg=29.1, harmonic_2_phase_deg=-60.6),
    Fan(x_m=5.4, y_m=1.2, strength=0.735, harmonic_1_phase_deg=76.7, harmonic_2_phase_deg=92.0, turbulence_scale=1.2),
)
assert tuple((f.x_m, f.y_m) for f in SINGLE_FAN) == SINGLE_FAN_LAYOUT
assert tuple((f.x_m, f.y_m) for f in FOUR_FANS) == FOUR_FAN_LAYOUT


def preset_fans(layout: str) -> tuple[Fan, ...]:
    """The calibrated fans of a thesis layout: 'single', 'four' or 'none' (still air)."""
    presets = {"single": SINGLE_FAN, "four": FOUR_FANS, "none": ()}
    if layout not in presets:
        raise KeyError(f"unknown fan layout {layout!r}; expected one of {', '.join(presets)}")
    return presets[layout]


def random_fans(n_fans: int, rng: np.random.Generator, strength_range: tuple[float, float] = (0.85, 1.15)) -> tuple[Fan, ...]:
    """Fans uniform over the arena floor (Table F.15) with random strength and asymmetry phases."""
    centres = random_fan_layout(n_fans, rng)
    return tuple(
        Fan(
            x_m=float(x),
            y_m=float(y),
            strength=float(rng.uniform(*strength_range)),
            harmonic_1_phase_deg=float(rng.uniform(-180.0, 180.0)),
            harmonic_2_phase_deg=float(rng.uniform(-90.0, 90.0)),
        )
        for x, y in centres
    )


class FanField:
    """W(p, t) in the arena frame (z up, m/s), vectorised over any leading shape.

    ``velocity(points, t)`` with points (N, S, 3) and t (N,) is the wind-field
    protocol of the dynamics package; ``mean_velocity`` and ``sigma`` give the
    time-averaged field and the fluctuation level without sampling turbulence.
    """

    def __init__(self, params: FanFieldParams):
        self.params = params
        fans = params.fans
        self._centres = np.array([(f.x_m, f.y_m) for f in fans], dtype=float).reshape(-1, 2)
        self._strength = np.array([f.strength for f in fans], dtype=float)
        self._phase_1 = np.radians([f.harmonic_1_phase_deg for f in fans])
        self._phase_2 = np.radians([f.harmonic_2_phase_deg for f in fans])
        self._rotation = np.array([f.rotation for f in fans], dtype=float)
        self._jet_ratio = params.turbulence.jet_ratio * np.array([f.turbulence_scale for f in fans]) * (
            1.0 + params.turbulence.neighbour_gain * self._neighbour_overlap()
        )
        self._modes = RandomModes(params.turbulence.spectrum, seed=params.seed, components=3)
        ground = self._ground_factor(params.outlet_height_m, params.ground_effect.intake_height_m)
        self._peak = params.jet.peak_mps * ground * params.speed_rpm / NOMINAL_SPEED_RPM
        self._decay = params.jet.decay_height_m * ground

    @property
    def n_fans(self) -> int:
        return len(self._strength)

    # -- public protocol ------------------------------------------------------------------

    def velocity(self, points: np.ndarray, t: np.ndarray | float) -> np.ndarray:
        """Mean plus turbulence at points (..., 3) and times broadcastable to points.shape[:-1]."""
        points = np.asarray(points, dtype=float)
        mean, sigma = self._mean_and_sigma(points)
        broadcast_times(t, points.shape[:-1])  # fail early on a shape mismatch
        return mean + sigma * self._modes(points, t)

    def mean_velocity(self, points: np.ndarray) -> np.ndarray:
        return self._mean_and_sigma(np.asarray(points, dtype=float))[0]

    def sigma(self, points: np.ndarray) -> np.ndarray:
        """Fluctuation standard deviation per component, (..., 3)."""
        return self._mean_and_sigma(np.asarray(points, dtype=float))[1]

    # -- the model --------------------------------------------------------------------------

    def _mean_and_sigma(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        turbulence = self.params.turbulence
        mean = np.zeros(points.shape)
        sigma_z = np.full(points.shape[:-1], turbulence.ambient_sigma_mps)
        if self.n_fans:
            jets = self._jets(points)
            mean[..., 0] = jets["u"]
            mean[..., 1] = jets["v"]
            merged = self._merged_lift(points, jets)
            mean[..., 2] = jets["w"] + merged
            sigma_z = np.sqrt(sigma_z**2 + jets["variance"] + (turbulence.merging_ratio * merged) ** 2)
        sigma = np.stack([turbulence.lateral_ratio * sigma_z, turbulence.lateral_ratio * sigma_z, sigma_z], axis=-1)
        return mean, sigma

    def _jets(self, points: np.ndarray) -> dict[str, np.ndarray]:
        """Per-point sums over fans of the jets' velocity components and turbulence variance."""
        jet = self.params.jet
        dx = points[..., None, 0] - self._centres[:, 0]  # (..., F)
        dy = points[..., None, 1] - self._centres[:, 1]
        r = np.hypot(dx, dy)
        zeta = points[..., None, 2] - self.params.outlet_height_m
        above = np.maximum(zeta, 0.0)
        taper = 0.5 * (1.0 + np.tanh(zeta / OUTLET_TAPER_M))

        radius = jet.ring_radius_m + jet.ring_spread * above
        growth = jet.thickness_growth * above
        thickness = np.where(r < radius, jet.inner_thickness_m + growth, jet.outer_thickness_m + growth)
        n = jet.decay_exponent
        peak = self._peak / (1.0 + (above / self._decay) ** n) ** (1.0 / n)

        azimuth = np.arctan2(dy, dx) - np.radians(jet.harmonic_twist_deg_per_m) * above
        # The asymmetry grows with height in proportion, never turning the ring strength negative.
        grow = np.minimum(1.0 + jet.harmonic_growth * above, MAX_HARMONICS / (jet.harmonic_1 + jet.harmonic_2 + 1e-12))
        harmonics = 1.0 + grow * (
            jet.harmonic_1 * np.cos(azimuth - self._phase_1) + jet.harmonic_2 * np.cos(2.0 * (azimuth - self._phase_2))
        )
        strength = self._strength * peak * harmonics * taper  # ring strength at this azimuth and height
        w = strength * np.exp(-(((r - radius) / thickness) ** 2))

        # Swirl turns with the fan; the radial outflow follows the spreading ring (self-similar streamlines).
        swirl = self._rotation * jet.swirl_ratio * np.exp(-above / jet.swirl_decay_height_m) * w
        radial = w * jet.ring_spread * r / radius
        cos_a, sin_a = np.where(r > 0, dx / np.maximum(r, 1e-12), 1.0), np.where(r > 0, dy / np.maximum(r, 1e-12), 0.0)
        u = radial * cos_a - swirl * sin_a
        v = radial * sin_a + swirl * cos_a

        turbulence = self.params.turbulence
        shear_layer = np.exp(-(((r - radius) / (turbulence.shear_layer_widening * thickness)) ** 2))
        ratio = self._jet_ratio * (1.0 + turbulence.jet_ratio_growth * above)
        variance = (ratio * strength * shear_layer) ** 2
        return {
            "u": u.sum(axis=-1),
            "v": v.sum(axis=-1),
            "w": w.sum(axis=-1),
            "variance": variance.sum(axis=-1),
            "r": r,
            "above": above,
            "taper": taper,
        }

    def _merged_lift(self, points: np.ndarray, jets: dict[str, np.ndarray]) -> np.ndarray:
        """Sum over fan pairs of the product of their skirts: zero for a lone fan, lift between neighbours."""
        merging = self.params.merging
        if self.n_fans < 2 or merging.lift_mps == 0.0:
            return np.zeros(points.shape[:-1])
        above = jets["above"][..., 0]
        width = merging.skirt_width_m + merging.skirt_growth * above
        skirts = self._strength * np.exp(-0.5 * (jets["r"] / width[..., None]) ** 2)
        pairs = 0.5 * (skirts.sum(axis=-1) ** 2 - (skirts**2).sum(axis=-1))
        scale = merging.lift_mps * self._peak / self.params.jet.peak_mps / (1.0 + above / merging.decay_height_m)
        return scale * pairs * jets["taper"][..., 0]

    def _neighbour_overlap(self) -> np.ndarray:
        """For each fan, how much of its neighbours' disturbance reaches its axis."""
        if self.n_fans < 2:
            return np.zeros(self.n_fans)
        distance = np.linalg.norm(self._centres[:, None, :] - self._centres[None, :, :], axis=-1)
        reach = np.exp(-0.5 * (distance / self.params.turbulence.neighbour_width_m) ** 2)
        return reach.sum(axis=1) - 1.0

    @staticmethod
    def _ground_factor(outlet_height_m: float, intake_height_m: float) -> float:
        def intake(h: float) -> float:
            return 1.0 - math.exp(-h / intake_height_m)

        return intake(outlet_height_m) / intake(NOMINAL_OUTLET_HEIGHT_M)


class StillAir:
    """W = 0 everywhere: the wind-field protocol for still-air throws."""

    def velocity(self, points: np.ndarray, t: np.ndarray | float) -> np.ndarray:
        return np.zeros(np.shape(points))

    def mean_velocity(self, points: np.ndarray) -> np.ndarray:
        return np.zeros(np.shape(points))
