"""nausicaa: viability-guided sim-to-real pipeline for a small indoor glider."""

__version__ = "0.1.0"
