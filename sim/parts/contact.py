"""Wheel–rail contact of a set of wheelsets: one exudyn element computing every wheel.

The forces come from :func:`sim.contact.law.wheel_on_rail` (the law and its kinematics, written
once) in two back ends: Python floats for the solver's force function and numpy arrays for its
Jacobian, a forward difference over all wheelsets and perturbations at once (each wheelset's
forces depend on its own 6 coordinates and 6 velocities only: 12 perturbations per wheelset in
one vectorised call replace exudyn's scalar calls). The rails' irregularity at each wheelset and
the track curvature are inputs the pre-step function writes into :class:`RailInputs`.
Wheelset pitch is locked (no spin DOF; wheel spin fixed at V/r0).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from exudyn.itemInterface import (
    CoordinateConstraint,
    MarkerBodyRigid,
    MarkerNodeCoordinate,
    NodePointGround,
    ObjectConnectorRigidBodySpringDamper,
    ObjectGenericODE2,
    ObjectGround,
)

from ..contact.geometry import ContactTable
from ..contact.law import ContactConstants, MathOps, NumpyOps, wheel_on_rail, wheelset_generalised


@dataclass
class RailInputs:
    """Per step inputs of the contact, for n wheelsets: ``now`` (4, n) rails' left y, right y,
    left z, right z [m]; ``rate`` (4, n) their time derivatives [m/s]; ``curvature`` (n,) [1/m]."""

    now: np.ndarray
    rate: np.ndarray
    curvature: np.ndarray

    @classmethod
    def zeros(cls, n: int) -> RailInputs:
        return cls(np.zeros((4, n)), np.zeros((4, n)), np.zeros(n))


def _rail(inputs: RailInputs, si: int, i, expand: bool = False) -> dict:
    def pick(a):
        x = a[i]
        return x[:, None] if expand else x

    return {
        "y": pick(inputs.now[si]),
        "z": pick(inputs.now[2 + si]),
        "yd": pick(inputs.rate[si]),
        "zd": pick(inputs.rate[2 + si]),
        "kappa": pick(inputs.curvature),
    }


def contact_functions(table: ContactTable, k: ContactConstants, drop: float, inputs: RailInputs, n: int):
    """(force function, Jacobian function) of the generalised contact forces on n wheelsets' 6n
    coordinates, for exudyn's ObjectGenericODE2."""
    scalar, vector = table.lookup_scalar(), table.lookup_np()
    sides = ((1.0, 0), (-1.0, 1))
    eps_q = np.array([1e-7, 1e-7, 1e-8, 1e-8, 1e-8, 1e-8])
    eps_v = np.array([1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 1e-5])
    n_pert = 13
    every = np.arange(n)

    def forces_np(Q, V):
        """Generalised forces (n, m, 6) for states Q, V (n, m, 6)."""
        q = [Q[..., j] for j in range(6)]
        v = [V[..., j] for j in range(6)]
        left, right = (
            wheel_on_rail(NumpyOps, sigma, k, drop, q, v, _rail(inputs, si, every, expand=True), vector)
            for sigma, si in sides
        )
        return np.stack(wheelset_generalised(NumpyOps, left, right, q[3]), axis=-1)

    def jac(mbs, t, itemNumber, q, q_t, f_ode2, f_ode2_t):
        Q = np.repeat(np.asarray(q).reshape(n, 1, 6), n_pert, axis=1)
        V = np.repeat(np.asarray(q_t).reshape(n, 1, 6), n_pert, axis=1)
        for j in range(6):
            Q[:, 1 + j, j] += eps_q[j]
            V[:, 7 + j, j] += eps_v[j]
        F = forces_np(Q, V)
        J = np.zeros((6 * n, 6 * n))
        for i in range(n):
            dq = (F[i, 1:7] - F[i, 0]) / eps_q[:, None]  # (6 coords, 6 forces)
            dv = (F[i, 7:13] - F[i, 0]) / eps_v[:, None]
            J[6 * i : 6 * i + 6, 6 * i : 6 * i + 6] = -(f_ode2 * dq.T + f_ode2_t * dv.T)
        return J

    def uf(mbs, t, itemNumber, q, q_t):
        out = []
        for i in range(n):
            qi, vi = q[6 * i : 6 * i + 6], q_t[6 * i : 6 * i + 6]
            left, right = (
                wheel_on_rail(MathOps, sigma, k, drop, qi, vi, _rail(inputs, si, i), scalar) for sigma, si in sides
            )
            out.extend(wheelset_generalised(MathOps, left, right, qi[3]))
        return out

    return uf, jac


def lock_pitch(mbs, nodes: list[int]) -> None:
    """Fix every wheelset's pitch coordinate (no spin DOF in the track-following frame)."""
    gnode = mbs.AddNode(NodePointGround())
    gmarker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=gnode, coordinate=0))
    for node in nodes:
        mpitch = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=4))
        mbs.AddObject(CoordinateConstraint(markerNumbers=[gmarker, mpitch]))


def add_contact(mbs, nodes: list[int], table: ContactTable, k: ContactConstants, drop: float, inputs: RailInputs):
    """One ObjectGenericODE2 on the wheelset ``nodes``; returns the functions to keep alive."""
    uf, jac = contact_functions(table, k, drop, inputs, len(nodes))
    m = 6 * len(nodes)
    mbs.AddObject(
        ObjectGenericODE2(
            nodeNumbers=list(nodes),
            forceUserFunction=uf,
            jacobianUserFunction=jac,
            stiffnessMatrix=np.zeros((m, m)),
            dampingMatrix=np.zeros((m, m)),
        )
    )
    return [uf, jac]


def add_linear_contact(mbs, wheelsets, ws_x, r0, table: ContactTable, k: ContactConstants, wheel_load, drop) -> None:
    """Benchmark floor: each wheelset on linear springs/dampers to ground (tangent values of the
    Hertz and Kalker laws at the static load; no user function)."""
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
    for i, (ws, _) in enumerate(wheelsets):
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
