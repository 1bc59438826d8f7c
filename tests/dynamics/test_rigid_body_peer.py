"""Peer check: our rigid-body equations (F.1–F.5) against AeroSandbox's 6-DoF body-Euler dynamics."""

from __future__ import annotations

import aerosandbox as asb
import numpy as np

from nausicaa.dynamics import batch
from nausicaa.dynamics.packing import pack_plant

NAMES = ("x_e", "y_e", "z_e", "phi", "theta", "psi", "u_b", "v_b", "w_b", "p", "q", "r")


def aerosandbox_rates(state, force, moment, plant):
    i = plant.inertia
    dynamics = asb.DynamicsRigidBody3DBodyEuler(
        mass_props=asb.MassProperties(mass=plant.mass_kg, Ixx=i.Ixx, Iyy=i.Iyy, Izz=i.Izz, Ixz=i.Ixz),
        x_e=state[0], y_e=state[1], z_e=-state[2],  # AeroSandbox's Earth axes point z down
        phi=state[3], theta=state[4], psi=state[5],
        u_b=state[6], v_b=state[7], w_b=state[8], p=state[9], q=state[10], r=state[11],
    )
    dynamics.add_force(*force, axes="body")
    dynamics.add_moment(*moment, axes="body")
    dynamics.add_gravity_force(g=plant.gravity_mps2)
    rates = dynamics.state_derivatives()
    out = np.array([float(rates[name]) for name in NAMES])
    out[2] = -out[2]
    return out


def test_rigid_body_derivatives_agree_with_aerosandbox_to_1e_9_for_random_states(plant):
    vacuum = pack_plant(plant.in_vacuum())  # no air: the kernel's loads are exactly the ones we pass
    rng = np.random.default_rng(20240611)
    worst = 0.0
    for _ in range(200):
        state = np.zeros(15)
        state[0:3] = rng.uniform(-5, 5, 3)
        state[3], state[5] = rng.uniform(-np.pi, np.pi, 2)
        state[4] = rng.uniform(-1.3, 1.3)
        state[6:9] = rng.uniform(-10, 10, 3)
        state[9:12] = rng.uniform(-6, 6, 3)
        force, moment = rng.uniform(-5, 5, 3), rng.uniform(-0.05, 0.05, 3)
        ours = batch.evaluate(state[None], np.zeros((1, 3)), np.zeros((1, 25, 3)), vacuum.scalars[None],
                              vacuum.strips[None], vacuum.terms[None], np.concatenate([force, moment])[None])[0, :12]
        theirs = aerosandbox_rates(state, force, moment, plant)
        scale = np.abs(theirs).max()
        np.testing.assert_allclose(ours, theirs, rtol=1e-9, atol=1e-9 * scale)
        worst = max(worst, np.abs(ours - theirs).max() / scale)
    print(f"largest difference relative to the largest rate: {worst:.2e}")
