"""Reference values from the thesis, for the "ours beside the thesis" report and the tests.

Table E.22 (ballasted configuration) and Tables F.5–F.6 (the generated strip table).
These are comparison figures only; nothing in the stage computes from them.
"""

from __future__ import annotations

TABLE_E22 = {
    "mass_kg": 0.14856,
    "cg_x_from_le_m": 0.106,
    "cg_z_from_rod_m": -0.00804,
    "Ixx": 2.703e-3,
    "Iyy": 2.988e-3,
    "Izz": 5.606e-3,
    "Ixz": 2.315e-5,
}

# Table F.1 / F.2 give the same quantities to more digits.
TABLE_F1_F2 = {
    "mass_kg": 0.14856,
    "cg_x_from_le_m": 0.10550,
    "cg_z_from_rod_m": -0.008037,
    "Ixx": 2.7027e-3,
    "Iyy": 2.9876e-3,
    "Izz": 5.6062e-3,
    "Ixz": 2.3151e-5,
}

_WING_Y = (0.0317, 0.0952, 0.159, 0.222, 0.286, 0.349)
_WING_Z = (-0.00604, -0.0112, -0.0163, -0.0215, -0.0266, -0.0318)
_HT_Y = (0.0228, 0.0683, 0.114, 0.159)

# Table F.5: strip centre positions, body axes from the CG (m).
TABLE_F5_POSITIONS = (
    [(0.0643, y, z) for y, z in zip(_WING_Y, _WING_Z)]
    + [(0.0643, -y, z) for y, z in zip(_WING_Y, _WING_Z)]
    + [(-0.321, y, 0.0140) for y in _HT_Y]
    + [(-0.321, -y, 0.0140) for y in _HT_Y]
    + [(-0.328, 0.0, z) for z in (-0.0118, -0.0416, -0.0713, -0.101)]
)

# Table F.6: span direction, normal, control effectiveness vector (aileron, elevator, rudder), flap scale.
_WING_STARBOARD = ((0.0, 0.997, -0.081), (0.0, -0.081, -0.997))
_WING_PORT = ((0.0, -0.997, -0.081), (0.0, 0.081, -0.997))
TABLE_F6 = (
    [(*_WING_STARBOARD, m, lam) for m, lam in [((0, 0, 0), 0.0)] * 2 + [((1, 0, 0), 0.661)] * 3 + [((0, 0, 0), 0.0)]]
    + [(*_WING_PORT, m, lam) for m, lam in [((0, 0, 0), 0.0)] * 2 + [((-1, 0, 0), 0.661)] * 3 + [((0, 0, 0), 0.0)]]
    + [((0.0, 1.0, 0.0), (0.0, 0.0, -1.0), (0, -1, 0), 0.661)] * 4
    + [((0.0, -1.0, 0.0), (0.0, 0.0, -1.0), (0, -1, 0), 0.661)] * 4
    + [((0.0, 0.0, -1.0), (0.0, -1.0, 0.0), (0, 0, 1), 0.707)] * 4
)

TABLE_F5_SURFACES = ["wing"] * 12 + ["horizontal tail"] * 8 + ["vertical tail"] * 4
TABLE_F3_STRIP_AREA_M2 = {"wing": 0.0105, "horizontal tail": 0.00414, "vertical tail": 0.00176}
