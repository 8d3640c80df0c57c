"""The wheel–rail contact law of one wheel, written once for two back ends.

The same function runs on Python floats (the solver's force function) and on numpy arrays
(its Jacobian, post-processing, tests), so the forces the solver integrates and the P/Q the
metrics read are one formula. Track frame: x forward, y left, z up; ``sigma`` = +1
for the left wheel, -1 for the right. Forces are those of the rail on the wheel [N];
moments [N·m] are about the wheelset centre.

Normal: Hertz N = C_H·δn^1.5 + damping, never negative (the wheel may lift off).
Tangential: Kalker's linear theory with creep coefficients scaled by the contact area
(ab ∝ N^(2/3) ∝ δn), saturated by Shen–Hedrick–Elkins (1983):
F = μN(x − x²/3 + x³/27) for x = F'/(μN) ≤ 3, else μN. Spin moment is neglected.
Creepages (track-following frame, wheel spin fixed at V/r0):
ξx = (ẋ − σ b ψ̇ − V Δr/r0)/V − σ b κ, ξy = (ẏ − ẏ_rail + r φ̇ − Vψ)/(V cos δ),
φ = (ψ̇ cos δ − σ V sin δ/r0)/V + κ cos δ; κ [1/m] is the track curvature (positive to the
left): on a curve the frame turns at Vκ, so the outer wheel travels farther than the inner.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ContactConstants:
    """Constants of the law, all SI."""

    speed: float  # V [m/s]
    wheel_radius: float  # r0 [m]
    half_span: float  # track centre -> taping line [m]
    c_hertz: float  # [N/m^1.5]
    damping: float  # normal contact damping [N·s/m]
    damping_depth: float  # approach over which damping fades in [m]
    friction: float  # μ [-]
    shear_modulus: float  # G [Pa]
    ab_per_delta: float  # contact area a·b per metre of approach [m]
    c11: float
    c22: float
    c23: float


def wheel_force(ops, sigma: float, k: ContactConstants, kin: dict, geo: dict, rail: dict):
    """Force and moment on the wheelset from one wheel.

    kin: xd, z, roll, yaw, yd, zd, rolld, yawd (wheelset, track frame, SI).
    geo: rise [m], sin_delta, cos_delta [-], dr [m], e [m] at the current shift.
    rail: z [m], zd [m/s], yd [m/s] of this rail's irregularity; optional kappa [1/m], the
    track curvature at the wheelset.
    Returns dict Fx, Fy, Fz, Mx, My, Mz, N (same type as the inputs).
    """
    V = k.speed
    b = k.half_span + geo["e"]
    sin_d = geo["sin_delta"]
    cos_d = geo["cos_delta"]
    z_w = kin["z"] + sigma * k.half_span * kin["roll"]
    zd_w = kin["zd"] + sigma * k.half_span * kin["rolld"]
    dn = (geo["rise"] + rail["z"] - z_w) * cos_d
    dnp = ops.maximum(dn, 0.0)
    fade = ops.minimum(dnp * (1.0 / k.damping_depth), 1.0)
    n = ops.maximum(k.c_hertz * dnp * ops.sqrt(dnp) - k.damping * fade * (zd_w - rail["zd"]) * cos_d, 0.0)
    r = k.wheel_radius + geo["dr"]
    kappa = rail.get("kappa", 0.0)
    xi_x = (kin["xd"] - sigma * b * kin["yawd"] - V * geo["dr"] / k.wheel_radius) / V - sigma * b * kappa
    xi_y = (kin["yd"] - rail["yd"] + r * kin["rolld"] - V * kin["yaw"]) / (V * cos_d)
    spin = (kin["yawd"] * cos_d - sigma * V * sin_d / k.wheel_radius) / V + kappa * cos_d
    ab = k.ab_per_delta * dnp
    gab = k.shear_modulus * ab
    f_lon = -gab * k.c11 * xi_x
    f_lat = -gab * k.c22 * xi_y - gab * ops.sqrt(ab) * k.c23 * spin
    f_lin = ops.sqrt(f_lon * f_lon + f_lat * f_lat + 1e-6)
    mu_n = k.friction * n
    # x - x²/3 + x³/27 = 1 - (1 - x/3)³ for x = F'/(μN) <= 3
    u = ops.maximum(1.0 - f_lin / (3.0 * mu_n + 1e-6), 0.0)
    scale = mu_n * (1.0 - u * u * u) / f_lin
    fx = scale * f_lon
    f_eta = scale * f_lat
    fy = -sigma * n * sin_d + f_eta * cos_d
    fz = n * cos_d + sigma * f_eta * sin_d
    return {
        "Fx": fx,
        "Fy": fy,
        "Fz": fz,
        "Mx": sigma * b * fz + r * fy,
        "My": -r * fx,
        "Mz": -sigma * b * fx,
        "N": n,
    }


def wheel_on_rail(ops, sigma: float, k: ContactConstants, drop: float, q, v, rail: dict, lookup):
    """One wheel of a wheelset on its rail: the kinematics the solver, its Jacobian and the
    post-processing all use. ``q``, ``v``: the wheelset's six coordinates and velocities (x, y, z,
    roll, pitch, yaw; track frame; z from the reference at rest, which lies ``drop`` [m] below
    nominal); ``rail``: y, z, yd, zd [m, m/s] of this rail's irregularity and kappa [1/m];
    ``lookup(s)``: the contact geometry (rise, sin_delta, cos_delta, dr, e) at shift ``s``
    towards the wheel's own flange. Returns :func:`wheel_force`'s dict."""
    kin = {"xd": v[0], "z": q[2] - drop, "roll": q[3], "yaw": q[5], "yd": v[1], "zd": v[2], "rolld": v[3], "yawd": v[5]}
    return wheel_force(ops, sigma, k, kin, lookup(sigma * (q[1] - rail["y"])), rail)


def wheelset_generalised(ops, left: dict, right: dict, roll):
    """Generalised forces of both wheels on the wheelset's six Tait–Bryan (Rxyz) coordinates:
    forces summed, moments mapped by G^T (pitch ≈ 0)."""
    my, mz = left["My"] + right["My"], left["Mz"] + right["Mz"]
    cr, sr = ops.cos(roll), ops.sin(roll)
    return (
        left["Fx"] + right["Fx"],
        left["Fy"] + right["Fy"],
        left["Fz"] + right["Fz"],
        left["Mx"] + right["Mx"],
        cr * my + sr * mz,
        -sr * my + cr * mz,
    )


class MathOps:
    """Scalar back end (Python floats) for :func:`wheel_force`: the solver's user function."""

    import math as _math

    maximum = staticmethod(max)
    minimum = staticmethod(min)
    sqrt = staticmethod(_math.sqrt)
    sin = staticmethod(_math.sin)
    cos = staticmethod(_math.cos)


class NumpyOps:
    """numpy back end for :func:`wheel_force`."""

    import numpy as _np

    maximum = staticmethod(_np.maximum)
    minimum = staticmethod(_np.minimum)
    sqrt = staticmethod(_np.sqrt)
    sin = staticmethod(_np.sin)
    cos = staticmethod(_np.cos)
