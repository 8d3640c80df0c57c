"""Primary and secondary suspension of one car.

* primary, per axle box: coil spring k1 and axle-box arm node k0 in parallel longitudinally and
  laterally; vertically the arm node is in series with the coil spring (k_z = k0z·k1z/(k0z + k1z),
  an ASSUMPTION of this model: the arm pivots, so the node only adds its compliance to the vertical
  load path) or in parallel (``arm_vertical``); linear vertical damper c1;
* secondary, per bogie: air springs k2 (x, y, z) with vertical damping, lateral damper and two yaw
  dampers (bilinear, in series with a spring via a small mass; yaw curve scaled by α), anti-roll
  bar k4 (roll), traction rod k5 (x), lateral bump stop (gap, then piecewise-linear curve).

Static preload: spring offsets carry the static loads, so the model starts at rest. With
``floor`` every nonlinear law is replaced by its linear damper (benchmarks only).
"""

from __future__ import annotations

import exudyn as exu
import numpy as np
from exudyn.advancedUtilities import CreateSymbolicUserFunction
from exudyn.itemInterface import (
    MarkerBodyPosition,
    MarkerBodyRigid,
    MassPoint,
    NodePoint,
    ObjectConnectorCartesianSpringDamper,
    ObjectConnectorRigidBodySpringDamper,
)

from ..units import GRAVITY
from .bodies import Car
from .links import Links

esym = exu.symbolic


def _pos_marker(mbs, body, local):
    return mbs.AddMarker(MarkerBodyPosition(bodyNumber=body, localPosition=list(local)))


def _rigid_marker(mbs, body, local):
    return mbs.AddMarker(MarkerBodyRigid(bodyNumber=body, localPosition=list(local)))


def bilinear(c_low: float, c_high: float, knee: float, v):
    """Damper force [N] at velocity v [m/s]: slope c_low below the knee speed, c_high above,
    smoothed by tanh (symbolic)."""
    return c_high * v + (c_low - c_high) * knee * esym.tanh(v * (1.0 / knee))


def add_primary(mbs, car: Car, links: Links) -> None:
    """Eight axle boxes: bogie frame to wheelset."""
    v = car.vehicle
    geo, pri = v.geometry, v.primary
    r0, hb = geo.wheel_radius, v.bogie.cg_height
    kz = pri.k0z * pri.k1z / (pri.k0z + pri.k1z) if pri.arm_vertical == "series" else pri.k0z + pri.k1z
    w_primary = GRAVITY * (v.carbody.mass + 2 * v.bogie.mass) / 8.0
    for iw, (ws, _) in enumerate(car.wheelsets):
        j = iw // 2
        bogie = car.bogies[j][0]
        dx = car.ws_x[iw] - car.xb[j]
        for side in (1.0, -1.0):
            pa, pb = (dx, side * geo.primary_half_span, r0 - hb), (0.0, side * geo.primary_half_span, 0.0)
            base = [0.0, 0.0, -w_primary / kz]
            obj = mbs.AddObject(
                ObjectConnectorCartesianSpringDamper(
                    markerNumbers=[_pos_marker(mbs, bogie, pa), _pos_marker(mbs, ws, pb)],
                    stiffness=[pri.k0x + pri.k1x, pri.k0y + pri.k1y, kz],
                    damping=[0.0, 0.0, pri.c1],
                    offset=base,
                )
            )
            links.add(obj, "cartesian", car.frame_index("bogie", j), pa, car.frame_index("wheelset", iw), pb, base)


def add_secondary(
    mbs, car: Car, links: Links, *, damper_mass: float, drop: float, floor: bool = False, lift: float = 0.0
) -> list:
    """Per bogie: air springs, traction rod, anti-roll bar, bump stop, lateral and yaw dampers.
    Returns the symbolic user functions, which must be kept alive with the system."""
    laws = _secondary_laws(mbs, car.vehicle.secondary)
    for j in range(len(car.bogies)):
        _secondary_of_bogie(mbs, car, links, j, laws, damper_mass=damper_mass, drop=drop, floor=floor, lift=lift)
    return list(laws)


def _secondary_laws(mbs, sec) -> tuple:
    """The secondary suspension's nonlinear laws as exudyn symbolic user functions: the lateral bump
    stop (piecewise linear beyond its gap), the bilinear lateral damper and the yaw damper scaled by α."""
    bump = sec.bump_stop
    pts = np.array([bump.gap, *bump.deflection])
    forces = np.array([0.0, *bump.force])
    dslopes = np.diff(np.concatenate([[0.0], np.diff(forces) / np.diff(pts)]))

    def bump_uf(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
        d = displacement[1]
        ad = esym.abs(d)
        f = esym.Real(0.0)
        for x_i, ds in zip(pts[:-1], dslopes, strict=True):
            f = f + ds * esym.max(ad - x_i, esym.Real(0.0))
        return [esym.Real(0.0), esym.sign(d) * f, esym.Real(0.0)]

    ld, yd, alpha = sec.lateral_damper, sec.yaw_damper, sec.alpha

    def lat_uf(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
        return [esym.Real(0.0), bilinear(ld.c_low, ld.c_high, ld.knee_speed, velocity[1]), esym.Real(0.0)]

    def yaw_uf(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
        return [alpha * bilinear(yd.c_low, yd.c_high, yd.knee_speed, velocity[0]), esym.Real(0.0), esym.Real(0.0)]

    kind = "springForceUserFunction"
    item = "ObjectConnectorCartesianSpringDamper"
    return tuple(CreateSymbolicUserFunction(mbs, uf, kind, itemTypeName=item) for uf in (bump_uf, lat_uf, yaw_uf))


def _series_damper(mbs, car: Car, links: Links, j: int, local_cb, local_bg, k_series, uf, c_lin, *, damper_mass,
                   drop, floor, lift) -> None:  # fmt: skip
    """Damper in series with a spring via a small mass between the car body and bogie ``j``; on a
    curve the geometric offset goes on the spring, so the damper strokes at the rate the geometry changes."""
    carbody, bogie = car.carbody[0], car.bogies[j][0]
    hc = car.vehicle.carbody.cg_height
    node = mbs.AddNode(
        NodePoint(
            referenceCoordinates=[car.frames[0].x + local_cb[0], local_cb[1], local_cb[2] + hc - drop],
            **({"initialCoordinates": [0.0, 0.0, lift]} if lift else {}),
        )
    )
    mass = mbs.AddObject(MassPoint(nodeNumber=node, mass=damper_mass))
    mm = _pos_marker(mbs, mass, (0.0, 0.0, 0.0))
    spring = mbs.AddObject(
        ObjectConnectorCartesianSpringDamper(
            markerNumbers=[_pos_marker(mbs, carbody, local_cb), mm], stiffness=[k_series] * 3, damping=[0.0] * 3
        )
    )
    links.add(spring, "cartesian", car.frame_index("carbody"), local_cb, car.frame_index("bogie", j), local_bg,
              [0.0, 0.0, 0.0])  # fmt: skip
    mbs.AddObject(
        ObjectConnectorCartesianSpringDamper(
            markerNumbers=[mm, _pos_marker(mbs, bogie, local_bg)],
            stiffness=[0.0] * 3,
            damping=c_lin if floor else [0.0] * 3,
            springForceUserFunction=0 if floor else uf,
        )
    )


def _secondary_of_bogie(mbs, car: Car, links: Links, j: int, laws: tuple, *, damper_mass, drop, floor, lift) -> None:
    """Bogie ``j``'s secondary suspension: two air springs, the traction rod, the anti-roll bar, the
    lateral bump stop, the lateral damper and the two yaw dampers (``laws`` from :func:`_secondary_laws`)."""
    v = car.vehicle
    geo, sec = v.geometry, v.secondary
    hc, hb = v.carbody.cg_height, v.bogie.cg_height
    carbody, bogie = car.carbody[0], car.bogies[j][0]
    bump_sym, lat_sym, yaw_sym = laws
    ld, yd, alpha = sec.lateral_damper, sec.yaw_damper, sec.alpha
    w_air = GRAVITY * v.carbody.mass / 4.0
    hs = geo.secondary_height
    i_cb, i_bg = car.frame_index("carbody"), car.frame_index("bogie", j)
    x = car.xb[j] - car.frames[0].x  # bogie centre in car-body coordinates

    def cartesian(pa, pb, link_offset=(0.0, 0.0, 0.0), **kw):
        """A Cartesian connector car body → bogie (``kw`` its settings), registered with the links."""
        obj = mbs.AddObject(
            ObjectConnectorCartesianSpringDamper(
                markerNumbers=[_pos_marker(mbs, carbody, pa), _pos_marker(mbs, bogie, pb)], **kw
            )
        )
        links.add(obj, "cartesian", i_cb, pa, i_bg, pb, list(link_offset))

    for side in (1.0, -1.0):  # air springs
        pa, pb = (x, side * geo.airspring_half_span, hs - hc), (0.0, side * geo.airspring_half_span, hs - hb)
        base = [0.0, 0.0, -w_air / sec.k2z]
        cartesian(pa, pb, base, stiffness=[sec.k2x, sec.k2y, sec.k2z], damping=[0.0, 0.0, sec.c2z], offset=base)
    # traction rod (longitudinal)
    pa, pb = (x, 0.0, geo.traction_rod_height - hc), (0.0, 0.0, geo.traction_rod_height - hb)
    cartesian(pa, pb, stiffness=[sec.k5, 0.0, 0.0], damping=[0.0] * 3)
    # anti-roll bar (relative roll only)
    kr = np.zeros((6, 6))
    kr[3, 3] = sec.k4
    pa, pb = (x, 0.0, hs - hc), (0.0, 0.0, hs - hb)
    obj = mbs.AddObject(
        ObjectConnectorRigidBodySpringDamper(
            markerNumbers=[_rigid_marker(mbs, carbody, pa), _rigid_marker(mbs, bogie, pb)],
            stiffness=kr,
            damping=np.zeros((6, 6)),
        )
    )
    links.add(obj, "rigid", i_cb, pa, i_bg, pb, np.zeros(6))
    # lateral bump stop (its user function receives the displacement net of the offset)
    cartesian(pa, pb, stiffness=[0.0] * 3, damping=[0.0] * 3, springForceUserFunction=0 if floor else bump_sym)
    # lateral damper and yaw dampers with series stiffness
    kw = {"damper_mass": damper_mass, "drop": drop, "floor": floor, "lift": lift}
    hl = geo.lateral_damper_height
    _series_damper(mbs, car, links, j, (x, 0.0, hl - hc), (0.0, 0.0, hl - hb), ld.series_stiffness, lat_sym,
                   [0.0, ld.c_high, 0.0], **kw)  # fmt: skip
    for side in (1.0, -1.0):
        yl = side * geo.yaw_damper_half_span
        hy = geo.yaw_damper_height
        _series_damper(mbs, car, links, j, (x, yl, hy - hc), (0.0, yl, hy - hb), yd.series_stiffness, yaw_sym,
                       [alpha * yd.c_high, 0.0, 0.0], **kw)  # fmt: skip
