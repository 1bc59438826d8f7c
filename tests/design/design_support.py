"""Constants of the sizing tests (a uniquely named module: every test folder has its own conftest)."""

from __future__ import annotations

from pathlib import Path

import numpy

ROOT = Path(__file__).resolve().parents[2]

# Table 5.1 / E.11–E.12: the thesis' selected design as a decision vector.
THESIS_Z = numpy.array([3.808, 0.0, -0.114, 0.0, 0.750, 0.1646, 0.4000, 0.3656, 0.1188])
THESIS_GEOMETRY = THESIS_Z[4:]

# Table 5.1: the selected geometry.
TABLE_5_1 = {"span_projected_m": 0.750, "chord_m": 0.1646, "tail_arm_m": 0.400, "htail_span_m": 0.3656, "vtail_height_m": 0.1188}
