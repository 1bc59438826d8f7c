"""Shared, expensive fixtures of the sizing tests: one traced model, one trim solver, one solve.

Tracing the AeroSandbox model into CasADi takes ~15 s and one IPOPT solve ~25 s, so they are
built once per session and shared.
"""

from __future__ import annotations

import pytest

from nausicaa.core.params import load_params
from nausicaa.design.params import SizingParams

from design_support import ROOT


@pytest.fixture(scope="session")
def params() -> SizingParams:
    return load_params(SizingParams, ROOT / "params" / "sizing.yaml", "thesis")


@pytest.fixture(scope="session")
def model(params):
    from nausicaa.design.model import SizingModel

    return SizingModel(params)


@pytest.fixture(scope="session")
def trim(model):
    from nausicaa.design.trim import TrimSolver

    return TrimSolver(model)


@pytest.fixture(scope="session")
def problem(model):
    from nausicaa.design.sizing import SizingProblem

    return SizingProblem(model)


@pytest.fixture(scope="session")
def solved(problem, params):
    """The nominal problem solved from the first seeded multistart guess."""
    from nausicaa.design.multistart import initial_guesses

    return problem.solve(initial_guesses(params)[0], start=0)
