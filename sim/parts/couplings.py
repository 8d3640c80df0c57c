"""Connections between the car bodies of a train (:class:`sim.params.Coupling`).

The coupling point lies midway between two car-body centres, at the coupling height; a marker on
each car body sits there, so the connectors start undeflected.

* ``ivs``: the coupler buffer, longitudinally free inside its backlash b and stiff beyond it,
  F_el = k·(u − clamp(u, −b, b)) (a piecewise-linear stand-in for the impact-test curve), with the
  draft gear's hysteresis as a loading and an unloading branch, F = F_el·(e + (1 − e)·s),
  s = ½(1 + tanh(sign(F_el)·u̇ / v₀)): the loading curve while the deflection grows, e times it while
  it returns (the loading/unloading-curve model of draft gears in longitudinal train dynamics, Cole,
  Handbook of Railway Vehicle Dynamics, 2006; e = 1: elastic); laterally and vertically the coupling
  point's own stiffness; and two linear
  longitudinal dampers at ±the damper half span, which also damp the cars' relative yaw;
* ``fixed``: the rigid connection, a stiff spring in all three directions (rotations free), with
  5 % of its critical damping against one car body's mass so it does not ring.
"""

from __future__ import annotations

import exudyn as exu
import numpy as np
from exudyn.advancedUtilities import CreateSymbolicUserFunction
from exudyn.itemInterface import MarkerBodyPosition, ObjectConnectorCartesianSpringDamper

from ..params import Coupling
from .bodies import Car
from .links import Links

esym = exu.symbolic


class _Numeric:
    """The arithmetic :func:`coupler_force` needs, on floats and arrays."""

    min, max, tanh, sign = staticmethod(np.minimum), staticmethod(np.maximum), staticmethod(np.tanh), np.sign

    @staticmethod
    def const(x):
        return x


class _Symbolic:
    """The same on exudyn's symbolic expressions (the solver's compiled user function)."""

    min, max, tanh, sign = esym.min, esym.max, esym.tanh, esym.sign
    const = esym.Real


def coupler_force(u, v, stiffness: float, backlash: float, unloading_ratio: float = 1.0, v0: float = 0.01, m=_Numeric):
    """Coupler buffer force [N] at longitudinal deflection ``u`` [m] and its rate ``v`` [m/s]: zero
    inside ±``backlash`` [m], ``stiffness`` [N/m] beyond while loading (|u| growing), times
    ``unloading_ratio`` while unloading, blended over ``v0`` [m/s]. ``m``: the arithmetic (numbers,
    or exudyn symbolic for the solver: one formula for both)."""
    f = stiffness * (u - m.min(m.max(u, m.const(-backlash)), m.const(backlash)))
    if unloading_ratio >= 1.0:
        return f
    return f * (unloading_ratio + (1.0 - unloading_ratio) * 0.5 * (1.0 + m.tanh(m.sign(f) * v / v0)))


def add_coupling(mbs, cp: Coupling, front: Car, rear: Car, links: Links) -> list:
    """Connect ``front`` and ``rear`` car bodies; returns the user functions to keep alive."""
    hf, hr = front.vehicle.carbody.cg_height, rear.vehicle.carbody.cg_height
    half = cp.centre_distance / 2.0
    i_f, i_r = front.frame_index("carbody"), rear.frame_index("carbody")
    cb_f, cb_r = front.carbody[0], rear.carbody[0]

    def connector(dy: float, stiffness, damping, uf=0) -> None:
        pa = (-half, dy, cp.height - hf)  # on the front car body, behind its centre
        pb = (half, dy, cp.height - hr)  # on the rear car body, ahead of its centre
        obj = mbs.AddObject(
            ObjectConnectorCartesianSpringDamper(
                markerNumbers=[
                    mbs.AddMarker(MarkerBodyPosition(bodyNumber=cb_f, localPosition=list(pa))),
                    mbs.AddMarker(MarkerBodyPosition(bodyNumber=cb_r, localPosition=list(pb))),
                ],
                stiffness=list(stiffness),
                damping=list(damping),
                springForceUserFunction=uf,
            )
        )
        links.add(obj, "cartesian", i_f, pa, i_r, pb, [0.0, 0.0, 0.0])

    if cp.kind == "fixed":
        k = cp.fixed_stiffness
        c = 0.05 * 2.0 * np.sqrt(k * front.vehicle.carbody.mass)
        connector(0.0, [k] * 3, [c] * 3)
        return []
    k, b, e, v0 = cp.coupler_stiffness, cp.backlash, cp.unloading_ratio, cp.hysteresis_speed

    def buffer_uf(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
        f = coupler_force(displacement[0], velocity[0], k, b, e, v0, m=_Symbolic)
        return [f, stiffness[1] * displacement[1], stiffness[2] * displacement[2]]

    sym = CreateSymbolicUserFunction(
        mbs, buffer_uf, "springForceUserFunction", itemTypeName="ObjectConnectorCartesianSpringDamper"
    )
    connector(0.0, [0.0, cp.lateral_stiffness, cp.vertical_stiffness], [0.0] * 3, sym)
    if cp.damper > 0.0:
        for side in (1.0, -1.0):
            connector(side * cp.damper_half_span, [0.0] * 3, [cp.damper, 0.0, 0.0])
    return [sym]
