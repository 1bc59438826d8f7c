"""Closing the loop (issue 8): find the residual, trace it to an effect the plant lacks, add it, report before and after.

The pieces, each usable on plain records and plants without the pipeline:

:mod:`~nausicaa.discovery.residuals`
    Equation error per throw: body forces and moments the plant does not explain, from the
    Vicon poses (Savitzky–Golay on the frame clock) against the plant's prediction at the
    measured state with the surface state its own actuator model realises from the commands.
:mod:`~nausicaa.discovery.candidates`
    The library of named candidate effects (dynamics-registry effect entries with a free
    coefficient) and their regressors: one finite-difference linearisation for all of them.
:mod:`~nausicaa.discovery.attribution`
    Cross-validated lasso across throws, relaxed refit, bootstrap over throws, Benjamini–Hochberg.
:mod:`~nausicaa.discovery.discover`
    :func:`discover`: attribution, the held-out replay test, adoption in rank order, Gauss–Newton
    refinement, errors before and after.
:mod:`~nausicaa.discovery.adopt`
    A found effect as a params patch for ``params/sysid.yaml`` (:func:`adopt_into`), and the refit
    with sysid's Calibrator.
:mod:`~nausicaa.discovery.task`
    Stage ``discover``.
"""

from nausicaa.discovery.adopt import adopt_into, adoption_patch, refit
from nausicaa.discovery.candidates import Candidate, Library, default_library
from nausicaa.discovery.discover import Discovery, DiscoverySettings, discover
from nausicaa.discovery.residuals import Differentiation, equation_errors, measure_motions

__all__ = [
    "Candidate",
    "Differentiation",
    "Discovery",
    "DiscoverySettings",
    "Library",
    "adopt_into",
    "adoption_patch",
    "default_library",
    "discover",
    "equation_errors",
    "measure_motions",
    "refit",
]
