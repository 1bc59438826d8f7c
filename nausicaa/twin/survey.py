"""The anemometer survey of the virtual arena (thesis 3.1.1, 4.1, App. C).

A fixed-orientation hot-wire probe on a height-indexed support is stepped
through the thesis grid (195 points on each of 7 planes above the fan outlet),
taking 15 readings at 1 Hz per point; separately, longer point records are
taken at the six sampling points of App. C.3, including the sweeps of outlet
height and fan speed. The probe reads the vertical velocity component plus
its noise; like the lab's instrument, it reports calm readings as zero (the
hot-wire cannot tell the direction of the flow, and the thesis grids carry no
value below a small threshold).

The result is the tidy measurements format of nausicaa.updraft.measurements,
so the `measurements` stage writes the twin's survey and the lab's data alike.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from nausicaa.twin.fans import (
    NOMINAL_OUTLET_HEIGHT_M,
    NOMINAL_SPEED_RPM,
    Fan,
    FanField,
    FanFieldParams,
    GroundEffect,
    JetShape,
    Merging,
    Turbulence,
    preset_fans,
)
from nausicaa.updraft.measurements import FanLayout, Grid, Measurements, TimeSeries

THESIS_PLANES_M = (0.20, 0.35, 0.50, 0.75, 1.10, 1.60, 2.20)
THESIS_GRID_X_M = (0.0, 1.2, 2.2, 2.6, 3.0, 3.4, 3.8, 4.2, 4.6, 5.0, 5.4, 5.8, 6.2, 7.2, 8.4)
THESIS_GRID_Y_M = tuple(round(0.4 * i, 1) for i in range(13))
# The six point-record positions of App. C.3, per layout: near-core, off-core (interaction), far-field pairs.
SAMPLING_POINTS = {
    "single": ((4.6, 2.4), (3.8, 2.4), (4.2, 3.2), (3.8, 1.6), (5.4, 2.0), (5.0, 3.6)),
    "four": ((3.4, 3.6), (5.0, 1.2), (4.6, 3.2), (4.2, 2.4), (6.2, 0.0), (0.0, 4.8)),
}


class Frozen(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Probe(Frozen):
    """The hot-wire anemometer (BENETECH GM8903) as the survey uses it."""

    noise_mps: float = Field(0.02, ge=0.0, description="reading noise, absolute part")
    relative_noise: float = Field(0.03, ge=0.0, description="reading noise, proportional part")
    floor_mps: float | None = Field(0.1, ge=0.0, description="readings below this are reported as 0; null: signed readings")

    def read(self, w_mps: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        noisy = w_mps + rng.normal(size=np.shape(w_mps)) * (self.noise_mps + self.relative_noise * np.abs(w_mps))
        if self.floor_mps is None:
            return noisy
        return np.where(noisy >= self.floor_mps, noisy, 0.0)


class SurveyProcedure(Frozen):
    """Where and how often the probe reads (section 4.1)."""

    planes_m: tuple[float, ...] = Field(THESIS_PLANES_M, min_length=1, description="heights above the fan outlet")
    grid_x_m: tuple[float, ...] = Field(THESIS_GRID_X_M, min_length=1)
    grid_y_m: tuple[float, ...] = Field(THESIS_GRID_Y_M, min_length=1)
    n_samples: int = Field(15, ge=2)
    sample_interval_s: float = Field(1.0, gt=0.0)
    move_time_s: float = Field(10.0, ge=0.0, description="time to move the probe between points")
    grid_sigma: Literal["timeseries", "sample"] = Field(
        "timeseries",
        description="timeseries: leave sigma_mps empty so eq. 4.3 assigns it from the point records, as the thesis did; "
        "sample: the standard deviation of each point's own readings",
    )
    probe: Probe = Probe()

    @property
    def n_points(self) -> int:
        return len(self.planes_m) * len(self.grid_x_m) * len(self.grid_y_m)


class SurveyCase(Frozen):
    """One fan configuration to survey: its fans, outlet height and speed, and what is measured."""

    fans: Literal["single", "four"] | tuple[tuple[float, float], ...] = "single"
    outlet_height_m: float = Field(NOMINAL_OUTLET_HEIGHT_M, gt=0.0, lt=3.0)
    speed_rpm: float = Field(NOMINAL_SPEED_RPM, gt=0.0)
    grid: bool = True
    timeseries: bool = True
    sampling_points: Literal["single", "four"] | tuple[tuple[float, float], ...] | None = Field(
        None, description="default: the App. C.3 points of the named layout"
    )

    @model_validator(mode="after")
    def _sampling_points_known(self) -> "SurveyCase":
        if self.timeseries and self.sampling_points is None and not isinstance(self.fans, str):
            raise ValueError("a case with explicit fan positions and timeseries: true needs sampling_points")
        if not (self.grid or self.timeseries):
            raise ValueError("a case must measure something: grid, timeseries or both")
        return self

    def fan_list(self) -> tuple[Fan, ...]:
        if isinstance(self.fans, str):
            return preset_fans(self.fans)
        return tuple(Fan(x_m=x, y_m=y) for x, y in self.fans)

    def points(self) -> tuple[tuple[float, float], ...]:
        chosen = self.sampling_points if self.sampling_points is not None else self.fans
        return SAMPLING_POINTS[chosen] if isinstance(chosen, str) else chosen


def thesis_cases() -> dict[str, SurveyCase]:
    """The thesis campaign: both layouts on the grid with point records, and the single-fan sweeps."""
    return {
        "single": SurveyCase(fans="single"),
        "four": SurveyCase(fans="four"),
        "single_outlet_0245": SurveyCase(fans="single", outlet_height_m=0.245, grid=False),
        "single_outlet_0425": SurveyCase(fans="single", outlet_height_m=0.425, grid=False),
        "single_speed_8800": SurveyCase(fans="single", speed_rpm=8800.0, grid=False),
    }


class FieldPhysics(Frozen):
    """The fan-field physics shared by every case (defaults: calibrated to the thesis grids)."""

    jet: JetShape = JetShape()
    merging: Merging = Merging()
    turbulence: Turbulence = Turbulence()
    ground_effect: GroundEffect = GroundEffect()

    def field_params(self, fans: tuple[Fan, ...] = (), outlet_height_m: float = NOMINAL_OUTLET_HEIGHT_M,
                     speed_rpm: float = NOMINAL_SPEED_RPM, seed: int = 0) -> FanFieldParams:
        return FanFieldParams(fans=fans, outlet_height_m=outlet_height_m, speed_rpm=speed_rpm, jet=self.jet,
                              merging=self.merging, turbulence=self.turbulence, ground_effect=self.ground_effect, seed=seed)

    def field(self, case: SurveyCase, seed: int) -> FanField:
        return FanField(self.field_params(case.fan_list(), case.outlet_height_m, case.speed_rpm, seed))


def plane_name(z_fan_m: float) -> str:
    """The thesis' sheet names: 0.35 m -> 'z035'."""
    return f"z{round(z_fan_m * 100):03d}"


def survey(cases: dict[str, SurveyCase], procedure: SurveyProcedure = SurveyProcedure(),
           physics: FieldPhysics = FieldPhysics(), seed: int = 0) -> Measurements:
    """Survey every case in the virtual arena; seeded and reproducible."""
    if procedure.grid_sigma == "timeseries":
        missing = [name for name, case in cases.items() if case.grid and not case.timeseries]
        if missing:
            raise ValueError(
                f"case {missing[0]!r} has a grid but no point records; with grid_sigma 'timeseries' "
                "eq. 4.3 needs them (set timeseries: true or grid_sigma: sample)"
            )
    grids, series, layouts = [], [], {}
    for index, (name, case) in enumerate(cases.items()):
        field = physics.field(case, seed=seed * 1000 + index)
        rng = np.random.default_rng([seed, index])
        layouts[name] = FanLayout(fans=tuple((f.x_m, f.y_m) for f in case.fan_list()), outlet_height_m=case.outlet_height_m)
        if case.grid:
            grids.append(grid_survey(field, name, procedure, rng))
        if case.timeseries:
            series.append(point_records(field, name, case.points(), procedure, rng))
    return Measurements(grid=_concatenate(grids, Grid), timeseries=_concatenate(series, TimeSeries), layouts=layouts)


def grid_survey(field: FanField, layout: str, procedure: SurveyProcedure, rng: np.random.Generator) -> Grid:
    """Mean (and, if asked, sample sigma) of the probe's readings at every grid point of every plane."""
    planes, xs, ys = np.meshgrid(procedure.planes_m, procedure.grid_x_m, procedure.grid_y_m, indexing="ij")
    planes, xs, ys = planes.ravel(), xs.ravel(), ys.ravel()
    readings = _read_points(field, xs, ys, planes, procedure, rng, start_s=0.0)
    if procedure.grid_sigma == "sample":
        sigma = np.maximum(readings.std(axis=1, ddof=1), procedure.probe.noise_mps)
    else:
        sigma = np.full(len(xs), np.nan)
    return Grid(
        layout=np.full(len(xs), layout),
        plane=np.array([plane_name(z) for z in planes]),
        z_fan_m=planes,
        x_m=xs,
        y_m=ys,
        w_mean_mps=readings.mean(axis=1),
        sigma_mps=sigma,
    )


def point_records(field: FanField, layout: str, points: tuple[tuple[float, float], ...],
                  procedure: SurveyProcedure, rng: np.random.Generator) -> TimeSeries:
    """15 readings at 1 Hz at each sampling point on each plane."""
    planes, xy = np.meshgrid(procedure.planes_m, np.arange(len(points)), indexing="ij")
    planes, xy = planes.ravel(), xy.ravel()
    xs = np.array([points[i][0] for i in xy])
    ys = np.array([points[i][1] for i in xy])
    # The point records were a separate session from the grid: start them later.
    start = (procedure.n_points + 1) * _point_duration(procedure)
    readings = _read_points(field, xs, ys, planes, procedure, rng, start_s=start)
    n = procedure.n_samples
    sample = np.tile(np.arange(n), len(xs))
    return TimeSeries(
        layout=np.full(len(xs) * n, layout),
        plane=np.repeat([plane_name(z) for z in planes], n),
        z_fan_m=np.repeat(planes, n),
        x_m=np.repeat(xs, n),
        y_m=np.repeat(ys, n),
        sample=sample,
        t_s=sample * procedure.sample_interval_s,
        w_mps=readings.ravel(),
    )


def _read_points(field: FanField, xs, ys, planes, procedure: SurveyProcedure, rng, start_s: float) -> np.ndarray:
    """(P, n_samples) probe readings; the probe visits the points one after another."""
    n = procedure.n_samples
    points = np.column_stack([xs, ys, planes + field.params.outlet_height_m])
    starts = start_s + np.arange(len(xs)) * _point_duration(procedure)
    times = starts[:, None] + np.arange(n) * procedure.sample_interval_s
    at = np.broadcast_to(points[:, None, :], (len(xs), n, 3))
    w = field.velocity(at, times)[..., 2]
    return procedure.probe.read(w, rng)


def _point_duration(procedure: SurveyProcedure) -> float:
    return procedure.n_samples * procedure.sample_interval_s + procedure.move_time_s


def _concatenate(tables: list, kind):
    if not tables:
        return TimeSeries.empty() if kind is TimeSeries else Grid(**{
            name: np.array([], dtype=str if name in ("layout", "plane") else float) for name in kind.columns
        })
    return kind(**{name: np.concatenate([getattr(t, name) for t in tables]) for name in kind.columns})
