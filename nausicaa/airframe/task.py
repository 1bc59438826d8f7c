"""Stage ``airframe``: as-built mass, CG, inertia and the 24-strip table (thesis App. E.5, F.1.1)."""

from __future__ import annotations

import html
from typing import Any, ClassVar

import numpy as np
from pydantic import field_validator

from nausicaa.airframe.layout import strip_layout_figure
from nausicaa.airframe.mass import Component, MassProperties, mass_properties
from nausicaa.airframe.surfaces import LiftingSurface, strip_table
from nausicaa.airframe.thesis_tables import TABLE_E22, TABLE_F5_POSITIONS, TABLE_F6
from nausicaa.core import Output, Task
from nausicaa.core.params import StageParams
from nausicaa.dynamics.plant import StripTable


class AirframeParams(StageParams):
    components: tuple[Component, ...]
    surfaces: tuple[LiftingSurface, ...]

    @field_validator("components", "surfaces")
    @classmethod
    def _not_empty(cls, value: tuple, info) -> tuple:
        if not value:
            raise ValueError(f"{info.field_name} must list at least one entry")
        return value


class Airframe(Task):
    Params = AirframeParams
    inputs: ClassVar[dict] = {}
    outputs = (
        Output("mass_properties.json", schema=MassProperties, description="mass, CG (build frame), inertia about the CG"),
        Output("strips.json", schema=StripTable, description="the aerodynamic strip table, body axes about the CG"),
        Output("strips.png", figure=True, description="strip layout, top and side views"),
    )
    code = ("nausicaa.dynamics",)

    def run(self, params: AirframeParams, inputs: dict, ctx) -> dict[str, Any]:
        mass = mass_properties(params.components)
        strips = strip_table(params.surfaces, mass.cg_build_m)
        ctx.write_json("mass_properties.json", mass)
        ctx.write_json("strips.json", strips)
        parts = np.array([part.position_body_m for part in mass.parts])
        ctx.save_figure("strips.png", strip_layout_figure(strips, parts))
        ctx.log(f"{len(params.components)} component entries ({len(mass.parts)} parts), "
                f"{len(strips.strips)} strips on {', '.join(f'{n} ({c})' for n, c in strips.surfaces().items())}")
        return {
            "mass_kg": mass.mass_kg,
            "cg_x_from_le_m": mass.cg_x_from_le_m,
            "Ixx": mass.inertia.Ixx,
            "Iyy": mass.inertia.Iyy,
            "Izz": mass.inertia.Izz,
            "Ixz": mass.inertia.Ixz,
        }

    @classmethod
    def report_html(cls, artefact) -> str:
        mass = artefact.json("mass_properties.json", MassProperties)
        strips = artefact.json("strips.json", StripTable)
        return _mass_table(mass) + _strip_summary(strips)


def _mass_table(mass: MassProperties) -> str:
    ours = {
        "mass_kg": mass.mass_kg,
        "cg_x_from_le_m": mass.cg_x_from_le_m,
        "cg_z_from_rod_m": mass.cg_z_from_rod_m,
        "Ixx": mass.inertia.Ixx,
        "Iyy": mass.inertia.Iyy,
        "Izz": mass.inertia.Izz,
        "Ixz": mass.inertia.Ixz,
    }
    lumped = {"Ixx": mass.lumped_inertia.Ixx, "Iyy": mass.lumped_inertia.Iyy, "Izz": mass.lumped_inertia.Izz,
              "Ixz": mass.lumped_inertia.Ixz}
    rows = []
    for key, thesis in TABLE_E22.items():
        point = f"{lumped[key]:.4g}" if key in lumped else ""
        rows.append(f"<tr><td>{key}</td><td>{ours[key]:.5g}</td><td>{thesis:.5g}</td>"
                    f"<td>{100 * (ours[key] / thesis - 1):+.2f} %</td><td>{point}</td></tr>")
    return ("<h3>Mass properties beside Table E.22 (ballasted)</h3><table><tr><th>quantity</th><th>ours</th>"
            "<th>thesis</th><th>difference</th><th>point masses only</th></tr>" + "".join(rows) + "</table>")


def _strip_summary(strips: StripTable) -> str:
    if len(strips.strips) != len(TABLE_F5_POSITIONS):
        return f"<p>{len(strips.strips)} strips; Tables F.5–F.6 list {len(TABLE_F5_POSITIONS)}, no comparison.</p>"
    position = np.array([s.position_m for s in strips.strips]) - np.array(TABLE_F5_POSITIONS)
    directions = np.array([[*s.span_direction, *s.normal] for s in strips.strips]) - np.array(
        [[*span, *normal] for span, normal, _, _ in TABLE_F6]
    )
    controls_match = all(tuple(s.control) == tuple(float(c) for c in m) for s, (_, _, m, _) in zip(strips.strips, TABLE_F6))
    flap = max(abs(s.flap_scale - lam) for s, (_, _, _, lam) in zip(strips.strips, TABLE_F6))
    cells = [
        ("largest position difference", f"{1000 * np.abs(position).max():.2f} mm"),
        ("largest span/normal component difference", f"{np.abs(directions).max():.4f}"),
        ("control vectors identical", "yes" if controls_match else "no"),
        ("largest flap-scale difference", f"{flap:.4f}"),
    ]
    body = "".join(f"<tr><td>{html.escape(k)}</td><td>{html.escape(v)}</td></tr>" for k, v in cells)
    return "<h3>Strip table beside Tables F.5–F.6</h3><table>" + body + "</table>"
