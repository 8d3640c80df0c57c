"""The wheel–rail contact law of one wheel and its kinematics, written once and compiled.

One scalar kernel (:func:`wheel_kernel`, compiled with numba) is the formula; the solver's force
function, its Jacobian and the post-processing's wheel forces all loop over it, so the forces the
solver integrates and the P/Q the metrics read are the same arithmetic. Track frame: x forward,
y left, z up; ``sigma`` = +1 for the left wheel, -1 for the right. Forces are those of the rail
on the wheel [N]; moments [N·m] are about the wheelset centre.

Normal: Hertz N = C_H·δn^1.5 + damping, never negative (the wheel may lift off).
Tangential: Kalker's linear theory with creep coefficients scaled by the contact area
(ab ∝ N^(2/3) ∝ δn), saturated by Shen–Hedrick–Elkins (1983):
F = μN(x − x²/3 + x³/27) for x = F'/(μN) ≤ 3, else μN. Spin moment is neglected.
Creepages (track-following frame, wheel spin V/r0 + θ̇: θ̇ the spin coordinate's rate when the
wheelsets spin freely, 0 when the spin is fixed):
ξx = (ẋ − σ b ψ̇ − V Δr/r0 − r θ̇)/V − σ b κ, ξy = (ẏ − ẏ_rail + r φ̇ − Vψ)/(V cos δ),
φ = (ψ̇ cos δ − σ V sin δ/r0)/V + κ cos δ; κ [1/m] is the track curvature (positive to the
left): on a curve the frame turns at Vκ, so the outer wheel travels farther than the inner.

Contact geometry comes from a table over the wheel's roll and lateral shift on uniform grids
(rise, sin and cos of the contact angle, rolling-radius change, contact offset), read by bilinear
interpolation clamped at the ends (:func:`wheel_geometry`; one roll row: the shift alone).
"""

from __future__ import annotations

import math
from dataclasses import astuple, dataclass

import numpy as np
from numba import njit


@dataclass(frozen=True)
class ContactConstants:
    """Constants of the law, all SI (the order is the kernel's constants vector)."""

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

    def vector(self) -> np.ndarray:
        return np.array(astuple(self), dtype=float)


@njit(cache=True)
def creepages(sigma, V, r0, b, r, yaw, xd, yd, rolld, yawd, spind, sin_d, cos_d, dr, ryd, kappa):
    """Longitudinal and lateral creepage [-] and spin [1/m] of one wheel (the module's formulas):
    lever ``b`` [m] from the wheelset centre, rolling radius ``r`` [m] at the contact."""
    xi_x = (xd - sigma * b * yawd - V * dr / r0 - r * spind) / V - sigma * b * kappa
    xi_y = (yd - ryd + r * rolld - V * yaw) / (V * cos_d)
    spin = (yawd * cos_d - sigma * V * sin_d / r0) / V + kappa * cos_d
    return xi_x, xi_y, spin


@njit(cache=True)
def creep_forces(G, ab, c11, c22, c23, mu_n, xi_x, xi_y, spin):
    """Longitudinal and lateral creep force [N] on the wheel in the contact plane: Kalker's linear
    theory over contact area ``ab`` [m²] (shear modulus G [Pa]), saturated at ``mu_n`` = μN [N]
    by Shen–Hedrick–Elkins."""
    gab = G * ab
    f_lon = -gab * c11 * xi_x
    f_lat = -gab * c22 * xi_y - gab * math.sqrt(ab) * c23 * spin
    f_lin = math.sqrt(f_lon * f_lon + f_lat * f_lat + 1e-6)
    # x - x²/3 + x³/27 = 1 - (1 - x/3)³ for x = F'/(μN) <= 3
    u = 1.0 - f_lin / (3.0 * mu_n + 1e-6)
    if u < 0.0:
        u = 0.0
    scale = mu_n * (1.0 - u * u * u) / f_lin
    return scale * f_lon, scale * f_lat


@njit(cache=True)
def wheel_kernel(
    sigma, c, z, roll, yaw, xd, yd, zd, rolld, yawd, spind, rise, sin_d, cos_d, dr, e, rz, rzd, ryd, kappa
):
    """Force and moment on the wheelset from one wheel: (Fx, Fy, Fz, Mx, My, Mz, N), then the lateral
    creep force in the contact plane F_eta [N] and the creepages ξx, ξy [-] they come from.

    ``c``: :meth:`ContactConstants.vector`; wheelset z (from nominal), roll, yaw and the rates
    xd, yd, zd, rolld, yawd and the spin rate beyond V/r0 spind (track frame, SI); geometry at the
    current shift; this rail's irregularity rz, its rates rzd, ryd and the track curvature kappa [1/m]."""
    V, r0, half, c_hertz, damping, depth, mu, G, ab_per_delta, c11, c22, c23 = (
        c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8], c[9], c[10], c[11],
    )  # fmt: skip
    b = half + e
    z_w = z + sigma * half * roll
    zd_w = zd + sigma * half * rolld
    dn = (rise + rz - z_w) * cos_d
    dnp = dn if dn > 0.0 else 0.0
    fade = dnp / depth
    if fade > 1.0:
        fade = 1.0
    n = c_hertz * dnp * math.sqrt(dnp) - damping * fade * (zd_w - rzd) * cos_d
    if n < 0.0:
        n = 0.0
    r = r0 + dr
    xi_x, xi_y, spin = creepages(sigma, V, r0, b, r, yaw, xd, yd, rolld, yawd, spind, sin_d, cos_d, dr, ryd, kappa)
    fx, f_eta = creep_forces(G, ab_per_delta * dnp, c11, c22, c23, mu * n, xi_x, xi_y, spin)
    fy = -sigma * n * sin_d + f_eta * cos_d
    fz = n * cos_d + sigma * f_eta * sin_d
    return fx, fy, fz, sigma * b * fz + r * fy, -r * fx, -sigma * b * fx, n, f_eta, xi_x, xi_y


@njit(cache=True)
def lookup(s, shift0, inv_ds, cols):
    """Contact geometry (rise, sin δ, cos δ, Δr, e) at shift ``s`` [m] from ``cols`` (5, m) on the
    uniform grid shift0 + j/inv_ds, linear, clamped at the ends."""
    nmax = cols.shape[1] - 2
    u = (s - shift0) * inv_ds
    j = int(math.floor(u))
    if j < 0:
        j = 0
    elif j > nmax:
        j = nmax
    w = u - j
    if w < 0.0:
        w = 0.0
    elif w > 1.0:
        w = 1.0
    return (
        cols[0, j] + w * (cols[0, j + 1] - cols[0, j]),
        cols[1, j] + w * (cols[1, j + 1] - cols[1, j]),
        cols[2, j] + w * (cols[2, j + 1] - cols[2, j]),
        cols[3, j] + w * (cols[3, j + 1] - cols[3, j]),
        cols[4, j] + w * (cols[4, j + 1] - cols[4, j]),
    )


@njit(cache=True)
def wheel_geometry(sigma, y, roll, roll0, inv_dr, shift0, inv_ds, cols):
    """Contact geometry (rise, sin δ, cos δ, Δr, e) of the wheel ``sigma`` of a wheelset at lateral
    position ``y`` [m] over its rail and roll [rad], from ``cols`` (5, n_roll, m): the table over the
    wheel's own roll σ·roll (grid roll0 + i/inv_dr) and shift σ·y, bilinear, clamped at the ends.
    A single roll row is the table read at the shift alone (the roll neglected)."""
    s = sigma * y
    if cols.shape[1] == 1:
        return lookup(s, shift0, inv_ds, cols[:, 0, :])
    u = (sigma * roll - roll0) * inv_dr
    i = int(math.floor(u))
    if i < 0:
        i = 0
    elif i > cols.shape[1] - 2:
        i = cols.shape[1] - 2
    w = u - i
    if w < 0.0:
        w = 0.0
    elif w > 1.0:
        w = 1.0
    a = lookup(s, shift0, inv_ds, cols[:, i, :])
    b = lookup(s, shift0, inv_ds, cols[:, i + 1, :])
    return (
        a[0] + w * (b[0] - a[0]),
        a[1] + w * (b[1] - a[1]),
        a[2] + w * (b[2] - a[2]),
        a[3] + w * (b[3] - a[3]),
        a[4] + w * (b[4] - a[4]),
    )


@njit(cache=True)
def wheel_on_rail(sigma, c, drop, q, v, spind, ry, rz, ryd, rzd, kappa, roll0, inv_dr, shift0, inv_ds, cols):
    """One wheel of a wheelset with coordinates ``q`` and velocities ``v`` (6,: x, y, z, roll,
    pitch, yaw; z from the reference at rest, which lies ``drop`` [m] below nominal) and spin rate
    beyond V/r0 ``spind`` [rad/s] on its rail
    (lateral ry, vertical rz irregularity [m], their rates, curvature [1/m]): the kernel's tuple."""
    rise, sin_d, cos_d, dr, e = wheel_geometry(sigma, q[1] - ry, q[3], roll0, inv_dr, shift0, inv_ds, cols)
    return wheel_kernel(
        sigma, c, q[2] - drop, q[3], q[5], v[0], v[1], v[2], v[3], v[5], spind, rise, sin_d, cos_d, dr, e, rz, rzd,
        ryd, kappa,
    )  # fmt: skip


@njit(cache=True)
def wheelset_generalised(c, drop, q, v, spind, now, rate, kappa, roll0, inv_dr, shift0, inv_ds, cols, out):
    """Generalised forces of both wheels on the wheelset's six Tait–Bryan (Rxyz) coordinates into
    ``out`` (6,): forces summed, moments mapped by G^T (pitch ≈ 0); out[4], the moment about the
    axle, is what drives the spin. ``now``, ``rate`` (4,): left y, right y, left z, right z of the
    rails and their rates; ``spind`` the spin rate beyond V/r0 [rad/s]."""
    for k in range(6):
        out[k] = 0.0
    my = 0.0
    mz = 0.0
    for si in range(2):
        sigma = 1.0 - 2.0 * si
        fx, fy, fz, mx, m_y, m_z, n, _, _, _ = wheel_on_rail(
            sigma,
            c,
            drop,
            q,
            v,
            spind,
            now[si],
            now[2 + si],
            rate[si],
            rate[2 + si],
            kappa,
            roll0,
            inv_dr,
            shift0,
            inv_ds,
            cols,
        )
        out[0] += fx
        out[1] += fy
        out[2] += fz
        out[3] += mx
        my += m_y
        mz += m_z
    cr, sr = math.cos(q[3]), math.sin(q[3])
    out[4] = cr * my + sr * mz
    out[5] = -sr * my + cr * mz


@njit(cache=True)
def _wheelset_vector(c, drop, q, v, i, n, spin, now, rate, curv, roll0, inv_dr, shift0, inv_ds, cols, buf, out):
    """Wheelset i's generalised forces into ``out`` (7,): its six coordinates, then its spin
    (the moment about the axle; the body's pitch, locked, gets none when the spin is free)."""
    o = 6 * i
    spind = v[6 * n + i] if spin else 0.0
    wheelset_generalised(
        c,
        drop,
        q[o : o + 6],
        v[o : o + 6],
        spind,
        now[:, i],
        rate[:, i],
        curv[i],
        roll0,
        inv_dr,
        shift0,
        inv_ds,
        cols,
        buf,
    )
    for k in range(6):
        out[k] = buf[k]
    out[6] = buf[4]
    if spin:
        out[4] = 0.0


@njit(cache=True)
def contact_forces(q, v, now, rate, curv, c, drop, roll0, inv_dr, shift0, inv_ds, cols):
    """Generalised contact forces on n wheelsets' coordinates ``q``, ``v``: (6n,), or (7n,) with
    the wheelsets' spin angles after their 6n coordinates; ``now``, ``rate`` (4, n) the rails at
    each wheelset, ``curv`` (n,) the curvature."""
    n = curv.shape[0]
    spin = q.shape[0] == 7 * n
    out = np.zeros(q.shape[0])
    buf = np.zeros(6)
    f = np.zeros(7)
    for i in range(n):
        _wheelset_vector(c, drop, q, v, i, n, spin, now, rate, curv, roll0, inv_dr, shift0, inv_ds, cols, buf, f)
        out[6 * i : 6 * i + 6] = f[:6]
        if spin:
            out[6 * n + i] = f[6]
    return out


@njit(cache=True)
def contact_jacobian(
    q, v, now, rate, curv, c, drop, roll0, inv_dr, shift0, inv_ds, cols, f_ode2, f_ode2_t, eps_q, eps_v
):
    """−(f_ode2 ∂F/∂q + f_ode2_t ∂F/∂v) (m, m) by forward differences for m = 6n or 7n coordinates
    (:func:`contact_forces`); each wheelset's forces depend on its own 6 coordinates, 6 velocities
    and spin rate only (block diagonal up to the spin's placing)."""
    n = curv.shape[0]
    spin = q.shape[0] == 7 * n
    m = q.shape[0]
    J = np.zeros((m, m))
    f0 = np.zeros(7)
    f1 = np.zeros(7)
    buf = np.zeros(6)
    qq = q.copy()
    vv = v.copy()
    idx = np.zeros(7, dtype=np.int64)
    nk = 7 if spin else 6
    for i in range(n):
        for k in range(6):
            idx[k] = 6 * i + k
        idx[6] = 6 * n + i
        _wheelset_vector(c, drop, qq, vv, i, n, spin, now, rate, curv, roll0, inv_dr, shift0, inv_ds, cols, buf, f0)
        for jj in range(nk):
            j = idx[jj]
            if jj < 6:  # the spin angle itself enters no force
                qq[j] += eps_q[jj]
                _wheelset_vector(
                    c, drop, qq, vv, i, n, spin, now, rate, curv, roll0, inv_dr, shift0, inv_ds, cols, buf, f1
                )
                qq[j] -= eps_q[jj]
                for r in range(nk):
                    J[idx[r], j] -= f_ode2 * (f1[r] - f0[r]) / eps_q[jj]
            vv[j] += eps_v[jj]
            _wheelset_vector(c, drop, qq, vv, i, n, spin, now, rate, curv, roll0, inv_dr, shift0, inv_ds, cols, buf, f1)
            vv[j] -= eps_v[jj]
            for r in range(nk):
                J[idx[r], j] -= f_ode2_t * (f1[r] - f0[r]) / eps_v[jj]
    return J


@njit(cache=True)
def wheel_forces_series(q, v, spind, speed, now, rate, curv, c, drop, roll0, inv_dr, shift0, inv_ds, cols):
    """Vertical P, lateral Q, longitudinal X [N] and the wear number Tγ = |Fx·ξx| + |Fy·ξy| [N]
    (creep forces in the contact plane times their creepages) (2n, nt) of every wheel (ws1 L, ws1 R,
    …) over a history: ``q``, ``v`` (n, nt, 6); ``spind`` (n, nt) spin rates beyond V/r0 [rad/s];
    ``speed`` (nt,) the reference speed [m/s]; ``now``, ``rate`` (n, 4, nt); ``curv`` (n, nt)."""
    n, nt = q.shape[0], q.shape[1]
    P = np.zeros((2 * n, nt))
    Q = np.zeros((2 * n, nt))
    X = np.zeros((2 * n, nt))
    T = np.zeros((2 * n, nt))
    ct = c.copy()
    for t in range(nt):
        ct[0] = speed[t]
        for i in range(n):
            for si in range(2):
                sigma = 1.0 - 2.0 * si
                fx, fy, fz, mx, my, mz, nn, f_eta, xi_x, xi_y = wheel_on_rail(
                    sigma, ct, drop, q[i, t], v[i, t], spind[i, t], now[i, si, t], now[i, 2 + si, t], rate[i, si, t],
                    rate[i, 2 + si, t], curv[i, t], roll0, inv_dr, shift0, inv_ds, cols,
                )  # fmt: skip
                P[2 * i + si, t] = fz
                Q[2 * i + si, t] = fy
                X[2 * i + si, t] = fx
                T[2 * i + si, t] = abs(fx * xi_x) + abs(f_eta * xi_y)
    return P, Q, X, T
