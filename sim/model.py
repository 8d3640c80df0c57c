"""Assemble the exudyn multibody model of one vehicle in a track-following frame.

Bodies (6-DOF rigid, Tait–Bryan Rxyz nodes): car body, two bogie frames, four wheelsets
(pitch locked: no spin DOF, wheel spin fixed at V/r0). Six small masses carry the series
stiffness of the lateral and yaw dampers. Elements:

* primary, per axle box: coil spring k1 and axle-box arm node k0 in parallel longitudinally
  and laterally; vertically the arm node is in series with the coil spring
  (k_z = k0z·k1z/(k0z + k1z), an ASSUMPTION of this model: the arm pivots, so the node only
  adds its compliance to the vertical load path); linear vertical damper c1;
* secondary, per bogie: air springs k2 (x, y, z) with vertical damping, lateral damper and
  two yaw dampers (bilinear, in series with a spring; yaw curve scaled by α), anti-roll bar
  k4 (roll), traction rod k5 (x), lateral bump stop (gap, then piecewise-linear curve);
* wheel–rail contact per wheelset: one compiled symbolic connector computing both wheels
  with :func:`sim.contact.law.wheel_force`; the contact geometry is linearised about the
  current shift each step (table segment chosen in the pre-step function) and the rail
  irregularity is fed through symbolic variables.

Frame: x forward, y left, z up, origin at rail top on the track centre line below the car
body centre. Wheelsets are numbered from the front (0..3); wheels L then R.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import exudyn as exu
import numpy as np
from exudyn.advancedUtilities import CreateSymbolicUserFunction
from exudyn.itemInterface import (
    CoordinateConstraint,
    LoadForceVector,
    LoadTorqueVector,
    MarkerBodyPosition,
    MarkerBodyRigid,
    MarkerNodeCoordinate,
    MassPoint,
    NodePoint,
    NodePointGround,
    ObjectConnectorCartesianSpringDamper,
    ObjectConnectorRigidBodySpringDamper,
    ObjectGenericODE2,
    ObjectGround,
    SensorNode,
)
from exudyn.rigidBodyUtilities import RigidBodyInertia

from .contact.geometry import ContactTable, tabulate
from .contact.hertz import hertz_contact, kalker_coefficients
from .contact.law import ContactConstants, MathOps, NumpyOps, wheel_force
from .contact.profiles import load_profile
from .metrics import full_unloading_window
from .params import Scenario
from .track import Irregularity, Layout, layout_geometry, realise
from .units import GRAVITY
from .wind import loads_at

esym = exu.symbolic


@dataclass
class Built:
    """An assembled model and what the run and post-processing need of it."""

    mbs: exu.MainSystem
    sc: exu.SystemContainer
    scenario: Scenario
    table: ContactTable
    constants: ContactConstants
    irregularity: Irregularity
    layout: Layout
    ws_x: np.ndarray  # nominal longitudinal positions of the wheelsets [m]
    route_x0: np.ndarray  # route position of each wheelset at t = 0 [m]
    static_wheel_load: float  # [N]
    drop: float  # static Hertz approach: bodies start this much below nominal [m]
    ws_nodes: list[int]
    carbody_node: int
    bogie_nodes: list[int]
    sensors: dict[str, list[int]]
    status: dict = field(default_factory=lambda: {"stop": None})
    keep_alive: list = field(default_factory=list)


def _resolve(base: Path, p: str) -> Path:
    q = Path(p)
    return q if q.is_absolute() else (base / q).resolve()


def contact_setup(sc: Scenario) -> tuple[ContactTable, ContactConstants, float]:
    """Contact table, constants and static wheel load [N] for a scenario."""
    v, tr = sc.vehicle, sc.track
    wheel = load_profile(_resolve(v.base_dir, v.wheel.profile), "wheel")
    rail = load_profile(_resolve(tr.base_dir, tr.rail_profile), "rail")
    table = tabulate(
        wheel,
        rail,
        track_gauge=tr.track_gauge,
        flange_back_spacing=v.wheel.flange_back_spacing,
        taping_line_offset=v.wheel.taping_line_offset,
    )
    total_mass = v.carbody.mass + 2 * v.bogie.mass + 4 * v.wheelset.mass
    wheel_load = GRAVITY * total_mass / 8.0
    rt = float("inf") if v.wheel.transverse_radius == "inf" else v.wheel.transverse_radius
    hz = hertz_contact(
        wheel_radius=v.geometry.wheel_radius,
        rail_crown_radius=tr.rail_crown_radius,
        wheel_transverse_radius=rt,
        young_modulus=tr.young_modulus,
        poisson_ratio=tr.poisson_ratio,
        normal_force=wheel_load,
    )
    c11, c22, c23 = kalker_coefficients(hz.a_ref, hz.b_ref)
    k = ContactConstants(
        speed=sc.speed,
        wheel_radius=v.geometry.wheel_radius,
        half_span=table.half_contact_span,
        c_hertz=hz.c_hertz,
        damping=tr.contact_damping,
        damping_depth=0.1 * hz.delta_ref,
        friction=tr.friction,
        shear_modulus=tr.young_modulus / (2 * (1 + tr.poisson_ratio)),
        ab_per_delta=hz.a_ref * hz.b_ref / hz.delta_ref,
        c11=c11,
        c22=c22,
        c23=c23,
    )
    return table, k, wheel_load


def _contact_function(
    table: ContactTable,
    k: ContactConstants,
    drop: float,
    rail_now: np.ndarray,
    rail_rate: np.ndarray,
    curv_now: np.ndarray,
):
    """Generalised contact forces on the 4 wheelsets' 24 coordinates (Python floats).

    The table is read exactly (uniform grid, linear interpolation) at every Newton iterate;
    rail irregularity values come from the pre-step function (``rail_now``/``rail_rate``,
    rows: left y, right y, left z, right z; columns: wheelsets) and the track curvature at
    each wheelset (``curv_now`` [1/m]).
    """
    s0 = float(table.shift[0])
    inv_ds = 1.0 / float(table.shift[1] - table.shift[0])
    nmax = len(table.shift) - 2
    cols = [
        table.rise.tolist(),
        np.sin(table.contact_angle).tolist(),
        np.cos(table.contact_angle).tolist(),
        table.radius_change.tolist(),
        table.lateral_offset.tolist(),
    ]
    rise_c, sin_c, cos_c, dr_c, e_c = cols
    ops = MathOps
    sides = ((1.0, 0), (-1.0, 1))
    sin, cos = math.sin, math.cos

    # Jacobian: each wheelset's forces depend on its own 6 coordinates and 6 velocities only,
    # so a vectorised forward difference over 12 perturbations per wheelset (numpy) replaces
    # exudyn's 48 scalar calls.
    shift = np.asarray(table.shift)
    sin_t, cos_t = np.sin(table.contact_angle), np.cos(table.contact_angle)
    eps_q = np.array([1e-7, 1e-7, 1e-8, 1e-8, 1e-8, 1e-8])
    eps_v = np.array([1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 1e-5])
    n_pert = 13

    def forces_np(Q, V):
        """Generalised forces (4, n, 6) for states Q, V (4, n, 6)."""
        out = np.zeros_like(Q)
        kin = {
            "xd": V[..., 0],
            "z": Q[..., 2] - drop,
            "roll": Q[..., 3],
            "yaw": Q[..., 5],
            "yd": V[..., 1],
            "zd": V[..., 2],
            "rolld": V[..., 3],
            "yawd": V[..., 5],
        }
        for sigma, si in sides:
            s = sigma * (Q[..., 1] - rail_now[si][:, None])
            geo = {
                "rise": np.interp(s, shift, table.rise),
                "sin_delta": np.interp(s, shift, sin_t),
                "cos_delta": np.interp(s, shift, cos_t),
                "dr": np.interp(s, shift, table.radius_change),
                "e": np.interp(s, shift, table.lateral_offset),
            }
            rail = {
                "z": rail_now[2 + si][:, None],
                "zd": rail_rate[2 + si][:, None],
                "yd": rail_rate[si][:, None],
                "kappa": curv_now[:, None],
            }
            f = wheel_force(NumpyOps, sigma, k, kin, geo, rail)
            out[..., 0] += f["Fx"]
            out[..., 1] += f["Fy"]
            out[..., 2] += f["Fz"]
            out[..., 3] += f["Mx"]
            out[..., 4] += f["My"]
            out[..., 5] += f["Mz"]
        roll = Q[..., 3]
        cr, sr = np.cos(roll), np.sin(roll)
        my, mz = out[..., 4].copy(), out[..., 5].copy()
        out[..., 4] = cr * my + sr * mz
        out[..., 5] = -sr * my + cr * mz
        return out

    def jac(mbs, t, itemNumber, q, q_t, f_ode2, f_ode2_t):
        q0 = np.asarray(q).reshape(4, 1, 6)
        v0 = np.asarray(q_t).reshape(4, 1, 6)
        Q = np.repeat(q0, n_pert, axis=1)
        V = np.repeat(v0, n_pert, axis=1)
        for j in range(6):
            Q[:, 1 + j, j] += eps_q[j]
            V[:, 7 + j, j] += eps_v[j]
        F = forces_np(Q, V)
        J = np.zeros((24, 24))
        for i in range(4):
            dq = (F[i, 1:7] - F[i, 0]) / eps_q[:, None]  # (6 coords, 6 forces)
            dv = (F[i, 7:13] - F[i, 0]) / eps_v[:, None]
            J[6 * i : 6 * i + 6, 6 * i : 6 * i + 6] = -(f_ode2 * dq.T + f_ode2_t * dv.T)
        return J

    def uf(mbs, t, itemNumber, q, q_t):
        out = [0.0] * 24
        rn, rr = rail_now, rail_rate
        for i in range(4):
            o = 6 * i
            y = q[o + 1]
            roll = q[o + 3]
            kin = {
                "xd": q_t[o],
                "z": q[o + 2] - drop,
                "roll": roll,
                "yaw": q[o + 5],
                "yd": q_t[o + 1],
                "zd": q_t[o + 2],
                "rolld": q_t[o + 3],
                "yawd": q_t[o + 5],
            }
            fx = fy = fz = mx = my = mz = 0.0
            for sigma, si in sides:
                s = sigma * (y - rn[si, i])
                u = (s - s0) * inv_ds
                j = int(u)
                j = 0 if j < 0 else (nmax if j > nmax else j)
                w = u - j
                w = 0.0 if w < 0.0 else (1.0 if w > 1.0 else w)
                geo = {
                    "rise": rise_c[j] + w * (rise_c[j + 1] - rise_c[j]),
                    "sin_delta": sin_c[j] + w * (sin_c[j + 1] - sin_c[j]),
                    "cos_delta": cos_c[j] + w * (cos_c[j + 1] - cos_c[j]),
                    "dr": dr_c[j] + w * (dr_c[j + 1] - dr_c[j]),
                    "e": e_c[j] + w * (e_c[j + 1] - e_c[j]),
                }
                rail = {"z": rn[2 + si, i], "zd": rr[2 + si, i], "yd": rr[si, i], "kappa": curv_now[i]}
                f = wheel_force(ops, sigma, k, kin, geo, rail)
                fx += f["Fx"]
                fy += f["Fy"]
                fz += f["Fz"]  # noqa: E702
                mx += f["Mx"]
                my += f["My"]
                mz += f["Mz"]  # noqa: E702
            # moments -> generalised forces of the Tait–Bryan (Rxyz) angles: G^T M, pitch ~ 0
            cr, sr = cos(roll), sin(roll)
            out[o] = fx
            out[o + 1] = fy
            out[o + 2] = fz  # noqa: E702
            out[o + 3] = mx
            out[o + 4] = cr * my + sr * mz
            out[o + 5] = -sr * my + cr * mz  # noqa: E702
        return out

    return uf, jac


def _add_linear_contact(mbs, wsets, ws_x, r0, table, k, wheel_load, drop) -> None:
    """Benchmark floor: each wheelset on linear springs/dampers to ground (tangent values of
    the Hertz and Kalker laws at the static load; no user function)."""
    i0 = int(np.argmin(np.abs(table.shift)))
    n0 = wheel_load / np.cos(table.contact_angle[i0])
    dn0 = (n0 / k.c_hertz) ** (2.0 / 3.0)
    kz = 2 * 1.5 * n0 / dn0  # two wheels, Hertz tangent stiffness
    gab = k.shear_modulus * k.ab_per_delta * dn0
    c_lat, c_lon = 2 * gab * k.c22 / k.speed, 2 * gab * k.c11 / k.speed
    b = table.half_contact_span
    # lateral: gravitational stiffness at the centred contact plus a linear flange-like spring
    # (1e7 N/m, an assumption of the floor) so the wheelsets stay on the rails under wind
    ky = 2 * n0 * np.gradient(np.sin(table.contact_angle), table.shift)[i0] + 1e7
    stiff = np.diag([0.0, ky, kz, kz * b * b, 0.0, 0.0])
    damp = np.diag([c_lon, c_lat, 0.0, 0.0, 0.0, c_lon * b * b])
    ground = mbs.AddObject(ObjectGround())
    for i, (ws, _) in enumerate(wsets):
        mg = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground, localPosition=[ws_x[i], 0.0, r0]))
        mw = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ws, localPosition=[0.0, 0.0, 0.0]))
        mbs.AddObject(
            ObjectConnectorRigidBodySpringDamper(
                markerNumbers=[mg, mw],
                stiffness=stiff,
                damping=damp,
                offset=[0.0, 0.0, -drop + 2 * wheel_load / kz, 0.0, 0.0, 0.0],
            )
        )


def _bilinear(c_low: float, c_high: float, knee: float, v):
    return c_high * v + (c_low - c_high) * knee * esym.tanh(v * (1.0 / knee))


def build(sc: Scenario, *, floor: bool = False) -> Built:
    """Build the exudyn system for ``sc`` (vehicle with design already applied).

    ``floor=True`` builds the solver's floor for benchmarks only: the same bodies, nodes and
    connectors with every contact and damper law replaced by linear springs and dampers (no
    user functions), linearised about the static state.
    """
    v, geo, pri, sec = sc.vehicle, sc.vehicle.geometry, sc.vehicle.primary, sc.vehicle.secondary
    table, k, wheel_load = contact_setup(sc)
    r0 = geo.wheel_radius
    mc, mb = v.carbody.mass, v.bogie.mass

    # static preload: every body lowered by the Hertz approach of the static wheel load
    i0 = int(np.argmin(np.abs(table.shift)))
    cos0 = np.cos(table.contact_angle[i0])
    n0 = wheel_load / cos0
    drop = (n0 / k.c_hertz) ** (2.0 / 3.0) / cos0

    scont = exu.SystemContainer()
    mbs = scont.AddSystem()
    mbs.AddObject(ObjectGround())
    g_vec = [0.0, 0.0, -GRAVITY]

    def rigid(body, pos):
        inertia = RigidBodyInertia(body.mass, np.diag([body.inertia_xx, body.inertia_yy, body.inertia_zz]))
        b = mbs.CreateRigidBody(
            referencePosition=list(pos),
            inertia=inertia,
            gravity=g_vec,
            nodeType=exu.NodeType.RotationRxyz,
            returnDict=True,
        )
        return b["bodyNumber"], b["nodeNumber"]

    hc, hb = v.carbody.cg_height, v.bogie.cg_height
    carbody, cb_node = rigid(v.carbody, (0.0, 0.0, hc - drop))
    xb = np.array([geo.semi_bogie_distance, -geo.semi_bogie_distance])
    bogies = [rigid(v.bogie, (x, 0.0, hb - drop)) for x in xb]
    ws_x = np.array(
        [xb[0] + geo.semi_wheelbase, xb[0] - geo.semi_wheelbase, xb[1] + geo.semi_wheelbase, xb[1] - geo.semi_wheelbase]
    )
    wsets = [rigid(v.wheelset, (x, 0.0, r0 - drop)) for x in ws_x]
    # bodies in order car body, bogies 1-2, wheelsets 1-4: (body, mass data, model x [m], height [m])
    frames = [(carbody, v.carbody, 0.0, hc)]
    frames += [(b, v.bogie, float(x), hb) for (b, _), x in zip(bogies, xb, strict=True)]
    frames += [(w, v.wheelset, float(x), r0) for (w, _), x in zip(wsets, ws_x, strict=True)]
    # connectors whose ends sit on bodies in different track frames on a curve:
    # (object, "cartesian" | "rigid", body A, marker position on A, body B, position on B, base offset)
    links: list[tuple] = []

    def link(obj, kind, ia, pa, ib, pb, base):
        links.append((obj, kind, ia, np.asarray(pa, float), ib, np.asarray(pb, float), np.asarray(base, float)))
        return obj

    def pos_marker(body, local):
        return mbs.AddMarker(MarkerBodyPosition(bodyNumber=body, localPosition=list(local)))

    def rigid_marker(body, local):
        return mbs.AddMarker(MarkerBodyRigid(bodyNumber=body, localPosition=list(local)))

    # --- primary suspension (8 axle boxes)
    kz_pri = pri.k0z * pri.k1z / (pri.k0z + pri.k1z) if pri.arm_vertical == "series" else pri.k0z + pri.k1z
    w_primary = GRAVITY * (mc + 2 * mb) / 8.0
    for iw, (ws, _) in enumerate(wsets):
        bogie = bogies[iw // 2][0]
        dx = ws_x[iw] - xb[iw // 2]
        for side in (1.0, -1.0):
            pa, pb = (dx, side * geo.primary_half_span, r0 - hb), (0.0, side * geo.primary_half_span, 0.0)
            base = [0.0, 0.0, -w_primary / kz_pri]
            obj = mbs.AddObject(
                ObjectConnectorCartesianSpringDamper(
                    markerNumbers=[pos_marker(bogie, pa), pos_marker(ws, pb)],
                    stiffness=[pri.k0x + pri.k1x, pri.k0y + pri.k1y, kz_pri],
                    damping=[0.0, 0.0, pri.c1],
                    offset=base,
                )
            )
            link(obj, "cartesian", 1 + iw // 2, pa, 3 + iw, pb, base)

    # --- secondary suspension (per bogie)
    w_air = GRAVITY * mc / 4.0
    hs = geo.secondary_height
    keep = []
    bump = sec.bump_stop
    pts = np.array([bump.gap, *bump.deflection])
    forces = np.array([0.0, *bump.force])
    slopes = np.diff(forces) / np.diff(pts)
    dslopes = np.diff(np.concatenate([[0.0], slopes]))

    def bump_uf(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
        d = displacement[1]
        ad = esym.abs(d)
        f = esym.Real(0.0)
        for x_i, ds in zip(pts[:-1], dslopes, strict=True):
            f = f + ds * esym.max(ad - x_i, esym.Real(0.0))
        return [esym.Real(0.0), esym.sign(d) * f, esym.Real(0.0)]

    bump_sym = CreateSymbolicUserFunction(
        mbs, bump_uf, "springForceUserFunction", itemTypeName="ObjectConnectorCartesianSpringDamper"
    )
    keep.append(bump_sym)
    ld, yd = sec.lateral_damper, sec.yaw_damper
    alpha = sec.alpha

    def lat_uf(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
        return [esym.Real(0.0), _bilinear(ld.c_low, ld.c_high, ld.knee_speed, velocity[1]), esym.Real(0.0)]

    def yaw_uf(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
        return [alpha * _bilinear(yd.c_low, yd.c_high, yd.knee_speed, velocity[0]), esym.Real(0.0), esym.Real(0.0)]

    lat_sym = CreateSymbolicUserFunction(
        mbs, lat_uf, "springForceUserFunction", itemTypeName="ObjectConnectorCartesianSpringDamper"
    )
    yaw_sym = CreateSymbolicUserFunction(
        mbs, yaw_uf, "springForceUserFunction", itemTypeName="ObjectConnectorCartesianSpringDamper"
    )
    keep += [lat_sym, yaw_sym]
    md = sc.solver.damper_mass

    def series_damper(j, bogie, local_cb, local_bg, k_series, uf, c_lin):
        """Damper in series with a spring via a small mass; on a curve the geometric offset
        goes on the spring, so the damper strokes at the rate the geometry changes."""
        node = mbs.AddNode(NodePoint(referenceCoordinates=[local_cb[0], local_cb[1], local_cb[2] + hc - drop]))
        mass = mbs.AddObject(MassPoint(nodeNumber=node, mass=md))
        mm = pos_marker(mass, (0.0, 0.0, 0.0))
        spring = mbs.AddObject(
            ObjectConnectorCartesianSpringDamper(
                markerNumbers=[pos_marker(carbody, local_cb), mm], stiffness=[k_series] * 3, damping=[0.0] * 3
            )
        )
        link(spring, "cartesian", 0, local_cb, 1 + j, local_bg, [0.0, 0.0, 0.0])
        mbs.AddObject(
            ObjectConnectorCartesianSpringDamper(
                markerNumbers=[mm, pos_marker(bogie, local_bg)],
                stiffness=[0.0] * 3,
                damping=c_lin if floor else [0.0] * 3,
                springForceUserFunction=0 if floor else uf,
            )
        )

    for j, (bogie, _) in enumerate(bogies):
        x = xb[j]
        for side in (1.0, -1.0):
            pa, pb = (x, side * geo.airspring_half_span, hs - hc), (0.0, side * geo.airspring_half_span, hs - hb)
            base = [0.0, 0.0, -w_air / sec.k2z]
            obj = mbs.AddObject(
                ObjectConnectorCartesianSpringDamper(
                    markerNumbers=[pos_marker(carbody, pa), pos_marker(bogie, pb)],
                    stiffness=[sec.k2x, sec.k2y, sec.k2z],
                    damping=[0.0, 0.0, sec.c2z],
                    offset=base,
                )
            )
            link(obj, "cartesian", 0, pa, 1 + j, pb, base)
        # traction rod (longitudinal)
        pa, pb = (x, 0.0, geo.traction_rod_height - hc), (0.0, 0.0, geo.traction_rod_height - hb)
        obj = mbs.AddObject(
            ObjectConnectorCartesianSpringDamper(
                markerNumbers=[pos_marker(carbody, pa), pos_marker(bogie, pb)],
                stiffness=[sec.k5, 0.0, 0.0],
                damping=[0.0] * 3,
            )
        )
        link(obj, "cartesian", 0, pa, 1 + j, pb, [0.0, 0.0, 0.0])
        # anti-roll bar (relative roll only)
        kr = np.zeros((6, 6))
        kr[3, 3] = sec.k4
        pa, pb = (x, 0.0, hs - hc), (0.0, 0.0, hs - hb)
        obj = mbs.AddObject(
            ObjectConnectorRigidBodySpringDamper(
                markerNumbers=[rigid_marker(carbody, pa), rigid_marker(bogie, pb)],
                stiffness=kr,
                damping=np.zeros((6, 6)),
            )
        )
        link(obj, "rigid", 0, pa, 1 + j, pb, np.zeros(6))
        # lateral bump stop (its user function receives the displacement net of the offset)
        obj = mbs.AddObject(
            ObjectConnectorCartesianSpringDamper(
                markerNumbers=[pos_marker(carbody, pa), pos_marker(bogie, pb)],
                stiffness=[0.0] * 3,
                damping=[0.0] * 3,
                springForceUserFunction=0 if floor else bump_sym,
            )
        )
        link(obj, "cartesian", 0, pa, 1 + j, pb, [0.0, 0.0, 0.0])
        # lateral damper and yaw dampers with series stiffness
        hl = geo.lateral_damper_height
        series_damper(
            j, bogie, (x, 0.0, hl - hc), (0.0, 0.0, hl - hb), ld.series_stiffness, lat_sym, [0.0, ld.c_high, 0.0]
        )
        for side in (1.0, -1.0):
            yl = side * geo.yaw_damper_half_span
            hy = geo.yaw_damper_height
            series_damper(
                j,
                bogie,
                (x, yl, hy - hc),
                (0.0, yl, hy - hb),
                yd.series_stiffness,
                yaw_sym,
                [alpha * yd.c_high, 0.0, 0.0],
            )

    # --- wheel–rail contact (one Python force function for all wheelsets) and pitch locks
    gnode = mbs.AddNode(NodePointGround())
    gmarker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=gnode, coordinate=0))
    for _, node in wsets:
        mpitch = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=4))
        mbs.AddObject(CoordinateConstraint(markerNumbers=[gmarker, mpitch]))
    rail_now = np.zeros((4, 4))  # rails (left y, right y, left z, right z) at each wheelset
    rail_rate = np.zeros((4, 4))  # their time derivatives
    curv_now = np.zeros(4)  # track curvature at each wheelset [1/m]
    if floor:
        _add_linear_contact(mbs, wsets, ws_x, r0, table, k, wheel_load, drop)
    else:
        contact_uf, contact_jac = _contact_function(table, k, drop, rail_now, rail_rate, curv_now)
        mbs.AddObject(
            ObjectGenericODE2(
                nodeNumbers=[n for _, n in wsets],
                forceUserFunction=contact_uf,
                jacobianUserFunction=contact_jac,
                stiffnessMatrix=np.zeros((24, 24)),
                dampingMatrix=np.zeros((24, 24)),
            )
        )
        keep += [contact_uf, contact_jac]

    # --- wind loads on the car body centre
    mcb = rigid_marker(carbody, (0.0, 0.0, 0.0))
    load_f = mbs.AddLoad(LoadForceVector(markerNumber=mcb, loadVector=[0.0, 0.0, 0.0]))
    load_m = mbs.AddLoad(LoadTorqueVector(markerNumber=mcb, loadVector=[0.0, 0.0, 0.0]))

    # --- track irregularity along the route
    route_x0 = ws_x - ws_x.min()
    length = route_x0.max() + sc.speed * sc.solver.end_time + 50.0
    irr = realise(
        sc.track.irregularity,
        length,
        fade_start=route_x0.max(),
        fade_length=sc.track.fade_in_length,
        base_dir=sc.track.base_dir,
    )
    layout = layout_geometry(sc.track.layout, length, start=float(route_x0.max()))
    car_x0 = float(-ws_x.min())  # route position of the car-body centre at t = 0 [m]
    gust = sc.wind.history
    gust_start = None if gust.start_position is None else (gust.start_position + route_x0.max() - car_x0) / sc.speed
    curve = _CurveFrames(mbs, frames, links, ws_x, sc.speed) if not layout.straight else None

    # --- sensors (every step; post-processing resamples)
    ot = exu.OutputVariableType
    sensors: dict[str, list[int]] = {"ws_q": [], "ws_v": []}
    for _, node in wsets:
        sensors["ws_q"].append(
            mbs.AddSensor(SensorNode(nodeNumber=node, storeInternal=True, outputVariableType=ot.Coordinates))
        )
        sensors["ws_v"].append(
            mbs.AddSensor(SensorNode(nodeNumber=node, storeInternal=True, outputVariableType=ot.Coordinates_t))
        )
    sensors["cb_q"] = [
        mbs.AddSensor(SensorNode(nodeNumber=cb_node, storeInternal=True, outputVariableType=ot.Coordinates))
    ]
    sensors["cb_a"] = [
        mbs.AddSensor(SensorNode(nodeNumber=cb_node, storeInternal=True, outputVariableType=ot.Coordinates_tt))
    ]

    built = Built(
        mbs=mbs,
        sc=scont,
        scenario=sc,
        table=table,
        constants=k,
        irregularity=irr,
        layout=layout,
        ws_x=ws_x,
        route_x0=route_x0,
        static_wheel_load=wheel_load,
        drop=drop,
        ws_nodes=[n for _, n in wsets],
        carbody_node=cb_node,
        bogie_nodes=[n for _, n in bogies],
        sensors=sensors,
        keep_alive=keep,
    )

    s_lim = sc.solver.max_lateral_shift
    speed, wind = sc.speed, sc.wind
    node_ids = built.ws_nodes
    coords = ot.Coordinates

    lift_lim = sc.solver.max_wheel_lift or table.flange_height
    stop_unloaded = sc.solver.stop_at_full_unloading
    # complete unloading must last as long as the metrics' post-processing window before it ends
    # the run, so the early stop decides only what the post-processed metric would (issue 17)
    hold = full_unloading_window(sc.postprocess, sc.solver.output_rate, speed, sc.solver.end_time)
    skip = sc.postprocess.skip_time_s  # the metrics ignore what happens before
    unloaded_since = np.full((2, 2), np.nan)  # (side L/R, bogie front/rear): start of the unloading [s]
    half = table.half_contact_span
    start_of_step = exu.ConfigurationType.StartOfStep

    def prestep(mbs, t):
        # the state read here is the last converged one, at the start of the step that ends at t:
        # the checks compare it with the rails at that time, the contact gets the rails at t
        t_state = mbs.systemData.GetTime(start_of_step) if t > 0.0 else 0.0
        qs = np.array([mbs.GetNodeOutput(n, coords) for n in node_ids])
        y = qs[:, 1]
        if not np.all(np.isfinite(qs)):
            built.status["stop"] = ("diverged", f"non-finite wheelset state at t = {t_state:.3f} s")
            return False
        vals_state, _ = irr.at(route_x0 + speed * t_state)
        vals, slopes = irr.at(route_x0 + speed * t)
        rail_now[:] = vals
        rail_rate[:] = slopes * speed
        heading = 0.0  # of the track at the car body since the approach [rad]
        if curve is not None:
            curv_now[:], heading = curve.update(layout, t)
        s = np.stack([y - vals_state[0], -(y - vals_state[1])])  # (2, 4) shift towards own flange
        if np.any(s > s_lim):
            iw = int(np.argmax(s.max(axis=0)))
            built.status["stop"] = (
                "flange_climb",
                f"wheelset {iw + 1} shifted {s.max() * 1e3:.1f} mm "
                f"towards its flange at t = {t_state:.3f} s (limit {s_lim * 1e3:.1f} mm)",
            )
            return False
        # vertical gap of every wheel above its rail (rigid-contact height at the current shift);
        # gap > 0 is exactly the contact law's zero normal force
        for si, sigma in enumerate((1.0, -1.0)):
            z_w = qs[:, 2] - drop + sigma * half * qs[:, 3]
            gap = z_w - vals_state[2 + si] - np.interp(s[si], table.shift, table.rise)
            if stop_unloaded and t_state >= skip:
                for j, name in enumerate(("front", "rear")):
                    if not (gap[2 * j] > 0.0 and gap[2 * j + 1] > 0.0):
                        unloaded_since[si, j] = np.nan
                        continue
                    if np.isnan(unloaded_since[si, j]):
                        unloaded_since[si, j] = t_state
                    if t_state - unloaded_since[si, j] >= hold:
                        built.status["stop"] = (
                            "unloaded",
                            f"both {'left' if si == 0 else 'right'} wheels of the {name} bogie off their rails from "
                            f"t = {unloaded_since[si, j]:.3f} s to {t_state:.3f} s (unloading complete for "
                            f"{hold * 1e3:.0f} ms, the metrics' post-processing window)",
                        )
                        return False
            if np.any(gap > lift_lim):
                iw = int(np.argmax(gap))
                built.status["stop"] = (
                    "wheel_lift",
                    f"wheelset {iw + 1} {'left' if si == 0 else 'right'} wheel {gap[iw] * 1e3:.1f} mm off its rail at "
                    f"t = {t_state:.3f} s (limit {lift_lim * 1e3:.1f} mm, the flange height)",
                )
                return False
        f, m = loads_at(wind, t, train_speed=speed, heading=heading, cg_height=hc, gust_start=gust_start)
        mbs.SetLoadParameter(load_f, "loadVector", f.tolist())
        mbs.SetLoadParameter(load_m, "loadVector", m.tolist())
        return True

    mbs.SetPreStepUserFunction(prestep)
    built.keep_alive.append(prestep)
    mbs.Assemble()
    prestep(mbs, 0.0)
    return built


class _CurveFrames:
    """Each body moves in the track frame at its own route position; on a curve these frames
    differ in lateral position, heading and cant. Per step this sets

    * on every body the inertial and gravity loads of its frame: per unit mass
      a_y = −g sin φ − V²κ cos φ, a_z = −g cos φ + V²κ sin φ (φ the track roll, κ the
      curvature; the −g already applied is subtracted), and the yaw torque −I_zz V² dκ/dX of
      the frame's turning rate changing along a transition;
    * on every connector between bodies in different frames the offset that makes its
      deflection the physical one: the versine, relative heading and relative cant of the two
      frames at the marker positions (linearised, small angles).

    Neglected (stated in docs/model.md): Coriolis terms of the bodies' small velocities in the
    turning frame, the roll torque of a changing cant rate (zero inside the linear ramps), the
    gyroscopic moment of the wheel spin, and the lift of the centre line by the cant (the cant
    is a rotation about the centre line).
    """

    def __init__(self, mbs, frames, links, ws_x, speed):
        self.mbs = mbs
        self.speed = speed
        self.x_model = np.array([f[2] for f in frames])
        self.x_route0 = self.x_model - ws_x.min()
        self.h = np.array([f[3] for f in frames])
        self.mass = np.array([f[1].mass for f in frames])
        self.izz = np.array([f[1].inertia_zz for f in frames])
        self._ia = np.array([lk[2] for lk in links])
        self._ib = np.array([lk[4] for lk in links])
        self._pa = np.array([lk[3] for lk in links])
        self._pb = np.array([lk[5] for lk in links])
        self._base = np.array([np.pad(lk[6], (0, 6 - lk[6].size)) for lk in links])
        self._objs = [(lk[0], 6 if lk[1] == "rigid" else 3) for lk in links]
        self.loads = []
        for body, *_ in frames:
            m = mbs.AddMarker(MarkerBodyRigid(bodyNumber=body, localPosition=[0.0, 0.0, 0.0]))
            self.loads.append(
                (
                    mbs.AddLoad(LoadForceVector(markerNumber=m, loadVector=[0.0, 0.0, 0.0])),
                    mbs.AddLoad(LoadTorqueVector(markerNumber=m, loadVector=[0.0, 0.0, 0.0])),
                )
            )

    def offsets(self, g: dict) -> np.ndarray:
        """Connector offsets (n_links, 6; the first 3 for Cartesian connectors) for the frame
        geometry ``g`` (arrays over the bodies, car body first)."""
        dX = self.x_model - self.x_model[0]  # only differences to the car body's frame matter
        lat = g["lateral"] - g["lateral"][0] - g["heading"][0] * dX
        yaw = g["heading"] - g["heading"][0]
        roll = g["roll"] - g["roll"][0]

        def shift(i, p):  # (n,) body indices, (n, 3) marker positions -> (n, 3) geometric displacement
            vx, vy, vz = p[:, 0], p[:, 1], self.h[i] + p[:, 2]
            return np.stack([-yaw[i] * vy, lat[i] + yaw[i] * vx - roll[i] * vz, roll[i] * vy], axis=1)

        d = np.zeros((len(self._objs), 6))
        d[:, :3] = shift(self._ib, self._pb) - shift(self._ia, self._pa)
        d[:, 3] = roll[self._ib] - roll[self._ia]
        d[:, 5] = yaw[self._ib] - yaw[self._ia]
        return self._base - d

    def update(self, layout: Layout, t: float) -> tuple[np.ndarray, float]:
        """Set loads and offsets at time ``t`` [s]; returns the curvature at the wheelsets [1/m]
        and the track heading at the car body [rad]."""
        g = layout.at(self.x_route0 + self.speed * t)
        k, r = g["curvature"], g["roll"]
        v2 = self.speed**2
        ay = -GRAVITY * np.sin(r) - v2 * k * np.cos(r)
        az = GRAVITY * (1.0 - np.cos(r)) + v2 * k * np.sin(r)
        mz = -self.izz * v2 * g["curvature_rate"]
        mbs = self.mbs
        for i, (lf, lm) in enumerate(self.loads):
            mbs.SetLoadParameter(lf, "loadVector", [0.0, float(self.mass[i] * ay[i]), float(self.mass[i] * az[i])])
            mbs.SetLoadParameter(lm, "loadVector", [0.0, 0.0, float(mz[i])])
        for (obj, n), off in zip(self._objs, self.offsets(g).tolist(), strict=True):
            mbs.SetObjectParameter(obj, "offset", off[:n])
        return k[3:], float(g["heading"][0])


def solver_settings(sc: Scenario) -> exu.SimulationSettings:
    """Implicit generalized-alpha with modified Newton (brief exudyn-notes.md)."""
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.endTime = sc.solver.end_time
    ti.numberOfSteps = int(round(sc.solver.end_time / sc.solver.step))
    ti.generalizedAlpha.spectralRadius = sc.solver.spectral_radius
    ti.newton.useModifiedNewton = True
    ti.newton.relativeTolerance = sc.solver.relative_tolerance
    ti.newton.absoluteTolerance = sc.solver.absolute_tolerance
    ti.verboseMode = 0
    s.solution.file.write = False
    s.solution.sensors.writePeriod = sc.solver.step
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    return s
