"""Re-trimming a fixed airframe: solve lift = weight and Cm = 0 for (alpha, elevator command).

Used for the uncertainty scenarios (Algorithm E.2, line 12) and the finite-difference
sensitivities (Algorithm E.3): the geometry and the perturbation are parameters, the trim
unknowns are found by Newton's method on the same CasADi model the optimiser uses. Lateral
trim is exact by symmetry once the aileron and rudder commands cancel their neutral bias.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import casadi
import numpy

from nausicaa.design.model import SizingModel


@dataclass
class TrimResult:
    z: numpy.ndarray
    converged: bool
    residual: float
    outputs: dict[str, float]


@dataclass
class TrimSolver:
    """Newton's method on the trim equations of a lean model (no stability derivatives, so 3x cheaper);
    the outputs at the trimmed point come from ``model``."""

    model: SizingModel
    tolerance: float = 1e-10
    max_iterations: int = 30

    @cached_property
    def _rootfinder(self) -> casadi.Function:
        lean = SizingModel(self.model.params, derivatives=())
        x = casadi.MX.sym("x", 2)  # alpha_deg, elevator_deg
        p = casadi.MX.sym("p", 7 + 10)  # aileron, rudder, geometry (5), perturbation (10)
        z = casadi.vertcat(x[0], p[0], x[1], p[1], p[2:7])
        y = lean.function(z, p[7:])
        residual = casadi.vertcat(y[lean.index("lift_residual")], y[lean.index("Cm")])
        equations = casadi.Function("trim_equations", [x, p], [residual])
        options = {"abstol": self.tolerance, "max_iter": self.max_iterations, "error_on_fail": False}
        return casadi.rootfinder("trim", "newton", equations, options)

    def solve(self, geometry: numpy.ndarray, perturbation: numpy.ndarray, guess: tuple[float, float] = (4.0, 0.0)) -> TrimResult:
        """Trim the airframe with geometry [b_y, c, l_t, b_H, h_V] under the perturbation vector."""
        bias = float(perturbation[4])
        lateral = [-bias, -bias]  # commands that put ailerons and rudder at zero actual deflection
        p = numpy.concatenate([lateral, numpy.asarray(geometry, float), numpy.asarray(perturbation, float)])
        x = numpy.asarray(self._rootfinder(numpy.asarray(guess, float), p)).ravel()
        z = numpy.concatenate([[x[0], lateral[0], x[1], lateral[1]], geometry])
        finite = bool(numpy.all(numpy.isfinite(z)))
        outputs = self.model(z, perturbation) if finite else {}
        residual = max(abs(outputs["lift_residual"]), abs(outputs["Cm"])) if finite else numpy.inf
        return TrimResult(z, finite and residual < 1e-7, residual, outputs)
