"""Updraft characterisation and surrogates (thesis chapter 4, appendix D).

- ``measurements``: the survey format (grid.csv, timeseries.csv, layouts.json) and its reader;
- ``fluctuation``: sigma_i per survey point (eq. 4.3);
- ``annular``: the plume, annular and harmonic annular Gaussian plane models (eqs. 4.7-4.13);
- ``gp``: the residual annular Gaussian process (eqs. 4.14-4.21);
- ``metrics``: SAE and WRMSE (eqs. 4.5-4.6);
- ``height``: per-plane values as a function of height (end of 4.3.2);
- ``fit``: the recorded search and all four surrogates of every layout;
- ``field`` and ``surrogates``: the continuous field the simulator samples, and its files;
- ``task``: the pipeline stage ``updraft``.

A simulator gets a field with ``load_field(artefact_folder, layout, model)``.
"""

from nausicaa.updraft.measurements import Measurements, read_measurements, read_thesis_updraft, write_measurements


def __getattr__(name: str):
    # The field pulls in numba and the fitting code; readers of the measurements format do not need them.
    if name == "load_field":
        from nausicaa.updraft.surrogates import load_field

        return load_field
    if name == "UpdraftField":
        from nausicaa.updraft.field import UpdraftField

        return UpdraftField
    raise AttributeError(f"module 'nausicaa.updraft' has no attribute {name!r}")


__all__ = ["Measurements", "UpdraftField", "load_field", "read_measurements", "read_thesis_updraft", "write_measurements"]
