"""Track frames on a curve: each body moves in the track frame at its own route position."""

from __future__ import annotations

import numpy as np
from exudyn.itemInterface import LoadForceVector, LoadTorqueVector, MarkerBodyRigid
from numba import njit

from ..track import Layout
from ..units import GRAVITY
from .bodies import Frame
from .links import Link


class TrackFrames:
    """Each body moves in the track frame at its own route position; on a curve these frames
    differ in lateral position, heading and cant. Per step this sets

    * on every body the inertial and gravity loads of its frame: per unit mass
      a_y = −g sin φ − V²κ cos φ, a_z = −g cos φ + V²κ sin φ (φ the track roll, κ the
      curvature; the −g already applied is subtracted), and the yaw torque −I_zz d(Vκ)/dt =
      −I_zz (V² dκ/dX + V̇ κ) of the frame's turning rate changing along a transition or with the
      train's speed (V, V̇ of the reference motion, sim/motion.py);
    * on every connector between bodies in different frames the offset that makes its
      deflection the physical one: the versine, relative heading and relative cant of the two
      frames at the marker positions (linearised, small angles).

    Neglected (stated in docs/model.md): Coriolis terms of the bodies' small velocities in the
    turning frame, the roll torque of a changing cant rate (zero inside the linear ramps), the
    gyroscopic moment of the wheel spin, and the lift of the centre line by the cant (the cant
    is a rotation about the centre line).
    """

    def __init__(self, mbs, frames: list[Frame], links: list[Link], x_rear: float, motion, wheelsets, carbodies=(0,)):
        """``frames``: every body (the first: the reference car body); ``x_rear``: model x of the
        rearmost wheelset [m] (route position 0 at t = 0); ``motion``: the train's reference motion
        (:class:`sim.motion.Motion`); ``wheelsets``: where the wheelsets are in ``frames``, in the
        contact's order; ``carbodies``: where the car bodies are."""
        self.mbs = mbs
        self.motion = motion
        self.wheelsets = np.asarray(wheelsets)
        self.carbodies = np.asarray(carbodies)
        self.x_model = np.array([f.x for f in frames])
        self.x_route0 = self.x_model - x_rear
        self.h = np.array([f.height for f in frames])
        self.mass = np.array([f.data.mass for f in frames])
        self.izz = np.array([f.data.inertia_zz for f in frames])
        self._ia = np.array([lk.ia for lk in links])
        self._ib = np.array([lk.ib for lk in links])
        self._pa = np.array([lk.pa for lk in links])
        self._pb = np.array([lk.pb for lk in links])
        self._base = np.array([np.pad(lk.base, (0, 6 - lk.base.size)) for lk in links])
        self._objs = [(lk.obj, 6 if lk.kind == "rigid" else 3) for lk in links]
        self.loads = []
        for f in frames:
            body = f.body
            m = mbs.AddMarker(MarkerBodyRigid(bodyNumber=body, localPosition=[0.0, 0.0, 0.0]))
            self.loads.append(
                (
                    mbs.AddLoad(LoadForceVector(markerNumber=m, loadVector=[0.0, 0.0, 0.0])),
                    mbs.AddLoad(LoadTorqueVector(markerNumber=m, loadVector=[0.0, 0.0, 0.0])),
                )
            )
        self._last = [None] * len(frames)  # the loads last set on each body (fy, fz, tz) [N, N·m]
        self._last_offsets = [None] * len(links)  # the offsets last set on each connector

    def update(self, layout: Layout, t: float) -> tuple[np.ndarray, list[float]]:
        """Set loads and offsets at time ``t`` [s]; returns the curvature at the wheelsets [1/m]
        and the track heading at each car body [rad]."""
        mo = self.motion
        k, r, heading, lateral, rate = layout.at_few(self.x_route0 + mo.distance(t))
        v2 = float(mo.speed(t)) ** 2
        sin_r, cos_r = np.sin(r), np.cos(r)
        ay = -GRAVITY * sin_r - v2 * k * cos_r
        az = GRAVITY * (1.0 - cos_r) + v2 * k * sin_r
        mz = -self.izz * v2 * rate
        if mo.frame_acceleration:
            mz = mz - self.izz * float(mo.acceleration(t)) * k
        mbs, last = self.mbs, self._last
        values = zip((self.mass * ay).tolist(), (self.mass * az).tolist(), mz.tolist(), strict=True)
        for i, ((lf, lm), (fy, fz, tz)) in enumerate(zip(self.loads, values, strict=True)):
            if last[i] != (fy, fz, tz):  # set only what changed (nothing on the straight approach)
                mbs.SetLoadParameter(lf, "loadVector", [0.0, fy, fz])
                mbs.SetLoadParameter(lm, "loadVector", [0.0, 0.0, tz])
                last[i] = (fy, fz, tz)
        offsets = _offsets(self.x_model, self.h, self._ia, self._ib, self._pa, self._pb, self._base, lateral, heading,
                           r).tolist()  # fmt: skip
        for j, ((obj, n), off) in enumerate(zip(self._objs, offsets, strict=True)):
            off = off[:n]
            if self._last_offsets[j] != off:
                mbs.SetObjectParameter(obj, "offset", off)
                self._last_offsets[j] = off
        return k[self.wheelsets], heading[self.carbodies].tolist()


@njit(cache=True)
def _offsets(x_model, h, ia, ib, pa, pb, base, lateral, heading, roll):
    """Connector offsets (n_links, 6; the first 3 for Cartesian connectors) for the frame geometry
    (``lateral``, ``heading``, ``roll`` over the bodies, car body first): each link's base offset
    less the geometric displacement of its marker b against its marker a in their two frames; only
    differences to the car body's frame matter."""
    n_links = ia.shape[0]
    out = np.empty((n_links, 6))
    for j in range(n_links):
        d = np.zeros(6)
        for side in range(2):
            i = ib[j] if side == 0 else ia[j]
            p = pb[j] if side == 0 else pa[j]
            lat = lateral[i] - lateral[0] - heading[0] * (x_model[i] - x_model[0])
            yaw = heading[i] - heading[0]
            rl = roll[i] - roll[0]
            vx, vy, vz = p[0], p[1], h[i] + p[2]
            sh = (-yaw * vy, lat + yaw * vx - rl * vz, rl * vy)
            for c in range(3):
                d[c] = sh[c] if side == 0 else d[c] - sh[c]
        d[3] = (roll[ib[j]] - roll[0]) - (roll[ia[j]] - roll[0])
        d[5] = (heading[ib[j]] - heading[0]) - (heading[ia[j]] - heading[0])
        for c in range(6):
            out[j, c] = base[j, c] - d[c]
    return out
