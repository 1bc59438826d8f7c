"""Shared, expensive fixtures of the sizing tests: one traced model, one trim solver, one solve,
the thesis-scale chord profile and the robust selection among its designs.

Tracing the AeroSandbox model into CasADi takes ~15 s, one IPOPT solve ~25 s, the profile ~1 min
and the 100-scenario audits of its candidates ~1.5 min, so they are built once per session.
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


@pytest.fixture(scope="session")
def chord_profile(model, solved, params):
    """The thesis-scale profile of J along the chord about the nominal optimum, through the thesis' chord."""
    from nausicaa.design.profile import objective_profile
    from nausicaa.design.thesis import thesis_geometry

    return objective_profile(model, solved, params, reference=thesis_geometry("chord_m"), first_index=1)


@pytest.fixture(scope="session")
def selection(trim, solved, chord_profile, params):
    """Algorithm E.2 at thesis scale (100 scenarios) over the optimum and the profile's near-optimal designs."""
    from nausicaa.design.workflow import robust_selection

    return robust_selection(trim, [solved], chord_profile, params)


@pytest.fixture(scope="session")
def selected(selection):
    """The selected candidate's solution."""
    return selection.solution(selection.selected)


@pytest.fixture(scope="session")
def selected_sensitivities(selected, params, trim):
    """Algorithm E.3 at the selected design, as Table 5.2 is."""
    from nausicaa.design.sensitivity import sensitivities

    return sensitivities(selected.z, params, trim)
