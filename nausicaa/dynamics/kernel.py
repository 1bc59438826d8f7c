"""The glider model, written once in scalar form: eqs. 6.5–6.16 and F.1–F.22.

This module is the single source of the equations of motion. Its functions are
plain Python on scalars and arrays, decorated with numba's ``register_jitable``
so that:

- the batched kernels in :mod:`nausicaa.dynamics.batch` compile them into the hot
  loop (numba, ``math`` functions), and
- :mod:`nausicaa.dynamics.linearise` re-binds the same code to CasADi's
  ``sin``/``cos``/``atan2``/... and traces it symbolically for exact Jacobians.

For the CasADi trace to work the code below branches only on data (array shapes,
plant constants), never on the state, and uses only the names re-bound there:
``sin, cos, atan2, sqrt, exp, fmin, fmax, needed`` and ``abs``. The one
exception is ``if needed(condition):``, which skips work whose result is multiplied
by zero (post-stall terms in attached flow): compiled, it tests the condition; traced,
``needed`` is always true, so the symbolic model is the complete expression.

Inputs of :func:`derivative` for one rollout:

``x``      (15,) state [x, y, z, phi, theta, psi, u, v, w, p, q, r, delta_a, delta_e, delta_r]
``dcmd``   (3,)  surface targets the actuators are moving to (rad), after the command delay
``wind``   (S + 1, 3) arena-frame wind (z up) at each strip centre, last row at the CG
``scal``   (N_SCALARS,) plant constants, indexed by the ``P_*`` names below
``strips`` (S, N_STRIP_COLUMNS) strip table, indexed by the ``S_*`` names below
``terms``  (K, 4) residual terms (target, feature, regime, value), see residuals.py
``extra``  (6,) additional body force and moment [X, Y, Z, L, M, N] from effect hooks
"""

from __future__ import annotations

from math import atan2, cos, exp, sin, sqrt

from numba.extending import register_jitable

# -- plant constants (one row per rollout) ------------------------------------------------------
P_MASS, P_IXX, P_IYY, P_IZZ, P_IXZ, P_G, P_RHO = 0, 1, 2, 3, 4, 5, 6
P_SREF, P_BREF, P_CREF, P_FUSE_CDA, P_KD = 7, 8, 9, 10, 11
P_STALL_LO, P_STALL_HI, P_BLEND_LO, P_BLEND_HI = 12, 13, 14, 15
P_RBF0, P_RBF1, P_RBF2, P_RBF_WIDTH = 16, 17, 18, 19
P_GAMMA_ATT, P_GAMMA_TR, P_GAMMA_POST = 20, 23, 26  # three entries each: aileron, elevator, rudder
P_AERO_SCALE = 29
P_TAU = 30  # three entries
N_SCALARS = 33

# -- strip table columns ----------------------------------------------------------------------
S_RX, S_RY, S_RZ, S_AREA = 0, 1, 2, 3
S_SX, S_SY, S_SZ = 4, 5, 6  # span direction
S_NX, S_NY, S_NZ = 7, 8, 9  # normal
S_TX, S_TY, S_TZ = 10, 11, 12  # chord direction (forward)
S_EX, S_EY, S_EZ = 13, 14, 15  # lift axis e = t x n: lift direction = e x V_perp
S_SLOPE, S_KIND, S_ALPHA0, S_CD0 = 16, 17, 18, 19  # a_i, 1/(pi e AR), alpha_0, C_D0
S_MA, S_ME, S_MR = 20, 21, 22  # lambda_i * m_i, aileron asymmetry included
N_STRIP_COLUMNS = 23

V_EPS = 0.05  # m/s: keeps the rate normalisation finite at zero airspeed


@register_jitable
def fmin(a, b):
    return a if a < b else b


@register_jitable
def fmax(a, b):
    return a if a > b else b


@register_jitable
def needed(condition):
    return condition


@register_jitable
def smoothstep(value, lo, hi):
    t = fmin(fmax((value - lo) / (hi - lo), 0.0), 1.0)
    return t * t * (3.0 - 2.0 * t)


@register_jitable
def attitude_trig(x):
    """(sin, cos) of roll, pitch and yaw: computed once per evaluation, shared by the aerodynamics and the rigid body."""
    return sin(x[3]), cos(x[3]), sin(x[4]), cos(x[4]), sin(x[5]), cos(x[5])


@register_jitable
def body_to_arena_dcm(sf, cf, st, ct, sp, cp):
    """C_wb of eq. B.10 (body FRD to the z-down arena axes), row by row."""
    return (
        ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,
        ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,
        -st, sf * ct, cf * ct,
    )


@register_jitable
def wind_to_body(c11, c12, c13, c21, c22, c23, c31, c32, c33, wx, wy, wz):
    """C_wb^T D_z W: an arena-frame (z up) vector in body axes."""
    wd = -wz
    return (c11 * wx + c21 * wy + c31 * wd, c12 * wx + c22 * wy + c32 * wd, c13 * wx + c23 * wy + c33 * wd)


@register_jitable
def rigid_body(x, trig, fx, fy, fz, mx, my, mz, mass, ixx, iyy, izz, ixz, g):
    """Eqs. F.1–F.5: rates of the 12 rigid-body states under aerodynamic force and moment (body axes)."""
    u, v, w = x[6], x[7], x[8]
    p, q, r = x[9], x[10], x[11]
    sf, cf, st, ct, sp, cp = trig
    tt = st / ct
    xd = u * ct * cp + v * (sf * st * cp - cf * sp) + w * (cf * st * cp + sf * sp)
    yd = u * ct * sp + v * (sf * st * sp + cf * cp) + w * (cf * st * sp - sf * cp)
    zd = u * st - v * sf * ct - w * cf * ct
    phid = p + q * sf * tt + r * cf * tt
    thetad = q * cf - r * sf
    psid = (q * sf + r * cf) / ct
    ud = (fx - mass * g * st) / mass + r * v - q * w
    vd = (fy + mass * g * sf * ct) / mass + p * w - r * u
    wd = (fz + mass * g * cf * ct) / mass + q * u - p * v
    rl = mx - ixz * p * q + (iyy - izz) * q * r
    rm = my + (izz - ixx) * p * r + ixz * (p * p - r * r)
    rn = mz + (ixx - iyy) * p * q + ixz * q * r
    det = ixx * izz - ixz * ixz
    pd = (izz * rl - ixz * rn) / det
    qd = rm / iyy
    rd = (-ixz * rl + ixx * rn) / det
    return xd, yd, zd, phid, thetad, psid, ud, vd, wd, pd, qd, rd


@register_jitable
def regime_weights(alpha, scal):
    """(W_att, W_tr, W_post) from the CG angle of attack (see residuals.py)."""
    sigma = smoothstep(abs(alpha), scal[P_BLEND_LO], scal[P_BLEND_HI])
    return (1.0 - sigma) * (1.0 - sigma), 2.0 * sigma * (1.0 - sigma), sigma * sigma


@register_jitable
def feature_value(code, alpha, beta, p_hat, q_hat, r_hat, da, de, dr):
    if code == 0:
        return 1.0
    if code == 1:
        return alpha
    if code == 2:
        return beta
    if code == 3:
        return p_hat
    if code == 4:
        return q_hat
    if code == 5:
        return r_hat
    if code == 6:
        return da
    if code == 7:
        return de
    return dr


@register_jitable
def regime_value(code, w_att, w_tr, w_post, rbf0, rbf1, rbf2):
    if code == 0:
        return 1.0
    if code == 1:
        return w_att
    if code == 2:
        return w_tr
    if code == 3:
        return w_post
    if code == 4:
        return rbf0
    if code == 5:
        return rbf1
    return rbf2


@register_jitable
def strip_loads(x, c11, c12, c13, c21, c22, c23, c31, c32, c33, wind, scal, strips, gamma_a, gamma_e, gamma_r):
    """Eqs. F.7–F.15 summed over the strips: body force and moment about the CG."""
    u, v, w = x[6], x[7], x[8]
    p, q, r = x[9], x[10], x[11]
    da, de, dr = x[12], x[13], x[14]
    rho = scal[P_RHO]
    kd = scal[P_KD]
    lo, hi = scal[P_STALL_LO], scal[P_STALL_HI]
    scale = scal[P_AERO_SCALE]
    fx, fy, fz, mx, my, mz = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    for i in range(strips.shape[0]):
        area = strips[i, S_AREA]
        if area == 0.0:
            continue
        rx, ry, rz = strips[i, S_RX], strips[i, S_RY], strips[i, S_RZ]
        wbx, wby, wbz = wind_to_body(c11, c12, c13, c21, c22, c23, c31, c32, c33, wind[i, 0], wind[i, 1], wind[i, 2])
        vx = u + q * rz - r * ry - wbx
        vy = v + r * rx - p * rz - wby
        vz = w + p * ry - q * rx - wbz
        sx, sy, sz = strips[i, S_SX], strips[i, S_SY], strips[i, S_SZ]
        vs = vx * sx + vy * sy + vz * sz
        px, py, pz = vx - vs * sx, vy - vs * sy, vz - vs * sz
        speed = sqrt(px * px + py * py + pz * pz)
        normal_component = px * strips[i, S_NX] + py * strips[i, S_NY] + pz * strips[i, S_NZ]
        chord_component = px * strips[i, S_TX] + py * strips[i, S_TY] + pz * strips[i, S_TZ]
        alpha = atan2(-normal_component, chord_component)
        incidence = gamma_a * strips[i, S_MA] * da + gamma_e * strips[i, S_ME] * de + gamma_r * strips[i, S_MR] * dr
        alpha_eff = alpha - strips[i, S_ALPHA0] + incidence
        sigma = smoothstep(abs(alpha_eff), lo, hi)
        cl = strips[i, S_SLOPE] * alpha_eff
        cd = strips[i, S_CD0] + strips[i, S_KIND] * cl * cl
        if needed(sigma > 0.0):
            cl_post = sin(2.0 * alpha_eff)
            cd_post = strips[i, S_CD0] + kd * 0.5 * (1.0 - cos(2.0 * alpha_eff))
            cl = (1.0 - sigma) * cl + sigma * cl_post
            cd = (1.0 - sigma) * cd + sigma * cd_post
        cl = scale * cl
        cd = scale * cd
        # q_i S_i (C_L l + C_D d) with l = e x V_perp / |V_perp| and d = -V_perp / |V_perp|.
        k = 0.5 * rho * area * speed
        ex, ey, ez = strips[i, S_EX], strips[i, S_EY], strips[i, S_EZ]
        sfx = k * (cl * (ey * pz - ez * py) - cd * px)
        sfy = k * (cl * (ez * px - ex * pz) - cd * py)
        sfz = k * (cl * (ex * py - ey * px) - cd * pz)
        fx += sfx
        fy += sfy
        fz += sfz
        mx += ry * sfz - rz * sfy
        my += rz * sfx - rx * sfz
        mz += rx * sfy - ry * sfx
    return fx, fy, fz, mx, my, mz


@register_jitable
def aero_loads(x, trig, wind, scal, strips, terms):
    """Total aerodynamic force and moment in body axes: strips + fuselage drag + residuals (eqs. 6.15–6.16)."""
    c11, c12, c13, c21, c22, c23, c31, c32, c33 = body_to_arena_dcm(*trig)
    cg = wind.shape[0] - 1
    wbx, wby, wbz = wind_to_body(c11, c12, c13, c21, c22, c23, c31, c32, c33, wind[cg, 0], wind[cg, 1], wind[cg, 2])
    ua, va, wa = x[6] - wbx, x[7] - wby, x[8] - wbz
    v2 = ua * ua + va * va + wa * wa
    speed = sqrt(v2 + V_EPS * V_EPS)
    alpha = atan2(wa, ua)
    beta = atan2(va, sqrt(ua * ua + wa * wa))
    w_att, w_tr, w_post = regime_weights(alpha, scal)
    gamma_a = w_att * scal[P_GAMMA_ATT] + w_tr * scal[P_GAMMA_TR] + w_post * scal[P_GAMMA_POST]
    gamma_e = w_att * scal[P_GAMMA_ATT + 1] + w_tr * scal[P_GAMMA_TR + 1] + w_post * scal[P_GAMMA_POST + 1]
    gamma_r = w_att * scal[P_GAMMA_ATT + 2] + w_tr * scal[P_GAMMA_TR + 2] + w_post * scal[P_GAMMA_POST + 2]
    fx, fy, fz, mx, my, mz = strip_loads(x, c11, c12, c13, c21, c22, c23, c31, c32, c33, wind, scal, strips,
                                         gamma_a, gamma_e, gamma_r)
    rho = scal[P_RHO]
    # Fuselage drag along the CG airflow.
    kf = 0.5 * rho * scal[P_FUSE_CDA] * sqrt(v2)
    fx -= kf * ua
    fy -= kf * va
    fz -= kf * wa
    # Residual coefficients (eqs. F.17–F.22).
    s_ref, b_ref, c_ref = scal[P_SREF], scal[P_BREF], scal[P_CREF]
    p_hat = x[9] * b_ref / (2.0 * speed)
    q_hat = x[10] * c_ref / (2.0 * speed)
    r_hat = x[11] * b_ref / (2.0 * speed)
    rbf0, rbf1, rbf2 = 0.0, 0.0, 0.0
    if needed(w_post > 0.0):
        width = scal[P_RBF_WIDTH]
        rbf0 = w_post * exp(-0.5 * ((alpha - scal[P_RBF0]) / width) ** 2)
        rbf1 = w_post * exp(-0.5 * ((alpha - scal[P_RBF1]) / width) ** 2)
        rbf2 = w_post * exp(-0.5 * ((alpha - scal[P_RBF2]) / width) ** 2)
    c_lift, c_drag, c_side, c_roll, c_pitch, c_yaw = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    for k in range(terms.shape[0]):
        target = int(terms[k, 0])
        value = terms[k, 3] * feature_value(int(terms[k, 1]), alpha, beta, p_hat, q_hat, r_hat, x[12], x[13], x[14])
        value = value * regime_value(int(terms[k, 2]), w_att, w_tr, w_post, rbf0, rbf1, rbf2)
        if target == 0:
            c_lift += value
        elif target == 1:
            c_drag += value
        elif target == 2:
            c_side += value
        elif target == 3:
            c_roll += value
        elif target == 4:
            c_pitch += value
        else:
            c_yaw += value
    qs = 0.5 * rho * v2 * s_ref
    # Lift and drag directions of the CG airflow in the body x-z plane (eq. F.20).
    vxz = sqrt(ua * ua + wa * wa + V_EPS * V_EPS)
    fx += qs * (c_lift * wa - c_drag * ua) / vxz
    fz += qs * (-c_lift * ua - c_drag * wa) / vxz
    fy += qs * c_side
    mx += qs * b_ref * c_roll
    my += qs * c_ref * c_pitch
    mz += qs * b_ref * c_yaw
    return fx, fy, fz, mx, my, mz


@register_jitable
def derivative(x, dcmd, wind, scal, strips, terms, extra):
    """dx/dt of the 15-state model for one rollout."""
    trig = attitude_trig(x)
    fx, fy, fz, mx, my, mz = aero_loads(x, trig, wind, scal, strips, terms)
    rates = rigid_body(x, trig, fx + extra[0], fy + extra[1], fz + extra[2], mx + extra[3], my + extra[4],
                       mz + extra[5], scal[P_MASS], scal[P_IXX], scal[P_IYY], scal[P_IZZ], scal[P_IXZ], scal[P_G])
    return rates + (
        (dcmd[0] - x[12]) / scal[P_TAU],
        (dcmd[1] - x[13]) / scal[P_TAU + 1],
        (dcmd[2] - x[14]) / scal[P_TAU + 2],
    )


@register_jitable
def strip_centres(x, strips, at_cg_only, out):
    """Arena-frame positions of every strip centre and, in the last row, the CG (eq. 6.10)."""
    c11, c12, c13, c21, c22, c23, c31, c32, c33 = body_to_arena_dcm(*attitude_trig(x))
    n = strips.shape[0]
    for i in range(n):
        if at_cg_only:
            out[i, 0], out[i, 1], out[i, 2] = x[0], x[1], x[2]
        else:
            rx, ry, rz = strips[i, S_RX], strips[i, S_RY], strips[i, S_RZ]
            out[i, 0] = x[0] + c11 * rx + c12 * ry + c13 * rz
            out[i, 1] = x[1] + c21 * rx + c22 * ry + c23 * rz
            out[i, 2] = x[2] - (c31 * rx + c32 * ry + c33 * rz)
    out[n, 0], out[n, 1], out[n, 2] = x[0], x[1], x[2]
