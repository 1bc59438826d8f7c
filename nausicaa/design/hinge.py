"""Hinge moments of the plain flaps (ailerons, elevator, rudder) from thin-aerofoil theory.

For a flat plate with a plain trailing-edge flap of chord fraction E, Glauert's thin-aerofoil
loading integrated over the flap about its hinge gives C_h = C_h_alpha alpha + C_h_delta delta,
referenced to q S_flap c_flap. Thin-aerofoil theory ignores the viscous relief of a real hinge
gap, so it overestimates the moment: a conservative servo-torque check.
"""

from __future__ import annotations

from functools import lru_cache

import numpy
from scipy.integrate import quad


@lru_cache(maxsize=16)
def flap_hinge_derivatives(chord_fraction: float) -> tuple[float, float]:
    """(C_h_alpha, C_h_delta) per radian, as magnitudes (both loads push the flap trailing edge up)."""
    E = chord_fraction
    theta_h = numpy.arccos(2 * E - 1)  # hinge at x/c = 1 - E, x = (1 - cos theta) / 2
    arm = lambda t: (numpy.cos(theta_h) - numpy.cos(t)) / 2 * numpy.sin(t) / 2  # (x - x_h) dx/dtheta  # noqa: E731

    def load_alpha(t: float) -> float:
        return 4 * (1 + numpy.cos(t)) / numpy.sin(t)

    def load_delta(t: float) -> float:
        series = numpy.log(abs(numpy.sin((t + theta_h) / 2) / numpy.sin((t - theta_h) / 2))) / numpy.pi
        return 4 * ((numpy.pi - theta_h) / numpy.pi * (1 + numpy.cos(t)) / numpy.sin(t) + series)

    c_h_alpha = quad(lambda t: load_alpha(t) * arm(t), theta_h, numpy.pi)[0] / E**2
    c_h_delta = quad(lambda t: load_delta(t) * arm(t), theta_h, numpy.pi, points=[theta_h], limit=200)[0] / E**2
    return float(c_h_alpha), float(c_h_delta)
