"""Height interpolation (end of 4.3.2): PCHIP through the planes, upper-plane blend, held below."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from nausicaa.updraft.height import HeightInterpolant

Z = np.array([0.2, 0.35, 0.5, 0.75, 1.1, 1.6, 2.2])
VALUES = np.column_stack([np.exp(-Z), 0.3 + 0.2 * Z, np.sin(3 * Z)])


def test_passes_through_every_plane():
    np.testing.assert_allclose(HeightInterpolant(Z, VALUES)(Z), VALUES, atol=1e-12)


def test_below_the_lowest_plane_holds_the_lowest_planes_values():
    np.testing.assert_allclose(HeightInterpolant(Z, VALUES)(np.array([0.0, 0.1])), VALUES[[0, 0]])


def test_between_lower_planes_it_is_the_pchip_through_all_planes():
    z = np.linspace(0.2, 1.1, 31)
    np.testing.assert_allclose(HeightInterpolant(Z, VALUES)(z), PchipInterpolator(Z, VALUES)(z))


def test_above_the_top_plane_it_is_the_pchip_through_the_top_three_planes():
    z = np.array([2.3, 2.6, 3.0])
    np.testing.assert_allclose(HeightInterpolant(Z, VALUES)(z), PchipInterpolator(Z[-3:], VALUES[-3:])(z))


def test_blend_between_the_two_top_planes_is_continuous():
    f = HeightInterpolant(Z, VALUES)
    z = np.linspace(1.5, 2.3, 801)
    assert np.max(np.abs(np.diff(f(z), axis=0))) < 0.01


def test_repeated_plane_heights_are_refused():
    with pytest.raises(ValueError, match="distinct"):
        HeightInterpolant(np.array([0.2, 0.2, 0.5]), np.zeros((3, 1)))
