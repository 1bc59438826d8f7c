"""Glider sizing with AeroSandbox (thesis chapter 5, appendix E.1–E.3).

Library entry points (no pipeline needed):

- ``SizingParams``: every number of Tables E.1–E.10 and E.17;
- ``SizingModel``: the sizing model (geometry, mass, AeroBuildup, trim, stability, structure, objective) as a CasADi function;
- ``SizingProblem``: the nominal problem (5.5), solvable from any start with IPOPT;
- ``TrimSolver``: re-trim a fixed airframe under a perturbation;
- ``run_sizing``: the whole workflow — multistart, robust selection, sensitivities.
"""

from nausicaa.design.model import DESIGN_VARIABLES, NOMINAL, PERTURBATIONS, SizingModel, evaluate
from nausicaa.design.params import SizingParams
from nausicaa.design.sizing import SizingProblem, Solution
from nausicaa.design.trim import TrimSolver
from nausicaa.design.workflow import SizingOutcome, run_sizing

__all__ = [
    "DESIGN_VARIABLES",
    "NOMINAL",
    "PERTURBATIONS",
    "SizingModel",
    "SizingOutcome",
    "SizingParams",
    "SizingProblem",
    "Solution",
    "TrimSolver",
    "evaluate",
    "run_sizing",
]
