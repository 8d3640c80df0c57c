"""The rigid bodies of one car: car body, two bogie frames, four wheelsets (Tait–Bryan Rxyz nodes).

Frame: x forward, y left, z up, origin at rail top on the track centre line below the car body
centre (shifted by ``x0`` [m] along x for a car behind the first). Bodies start lowered by the
static Hertz approach ``drop`` [m] so the model starts at rest.
"""

from __future__ import annotations

from dataclasses import dataclass

import exudyn as exu
import numpy as np
from exudyn.rigidBodyUtilities import RigidBodyInertia

from ..params import Vehicle
from ..units import GRAVITY


@dataclass(frozen=True)
class Frame:
    """A body that moves in its own track frame: exudyn body number, mass data, model x [m],
    height of its centre above rail [m], and its mass-proportional load (gravity; with a drive
    also the frame's d'Alembert acceleration)."""

    body: int
    data: object  # sim.params.Body
    x: float
    height: float
    gravity_load: int = -1


@dataclass(frozen=True)
class Car:
    """The bodies of one car as (body number, node number) pairs, their nominal x positions [m],
    and their frames in the order car body, bogies 1–2, wheelsets 1–4 starting at ``frame0`` in
    the model's list of frames."""

    vehicle: Vehicle
    carbody: tuple[int, int]
    bogies: tuple[tuple[int, int], ...]
    wheelsets: tuple[tuple[int, int], ...]
    xb: np.ndarray  # bogie centres [m]
    ws_x: np.ndarray  # wheelsets [m]
    frames: tuple[Frame, ...]
    frame0: int = 0

    def frame_index(self, part: str, i: int = 0) -> int:
        """Index in the model's frame list of the car body ('carbody'), bogie i or wheelset i."""
        return self.frame0 + {"carbody": 0, "bogie": 1 + i, "wheelset": 3 + i}[part]


def add_car(mbs, v: Vehicle, *, drop: float, x0: float = 0.0, frame0: int = 0, lift: float = 0.0) -> Car:
    """Add one car's seven rigid bodies to ``mbs`` (gravity on each). ``lift`` [m]: every body
    starts this much above its reference (a car lighter than the one whose static approach ``drop``
    the contact takes as reference starts on its own approach, at rest)."""
    geo = v.geometry
    r0 = geo.wheel_radius

    def rigid(body, pos):
        inertia = RigidBodyInertia(body.mass, np.diag([body.inertia_xx, body.inertia_yy, body.inertia_zz]))
        b = mbs.CreateRigidBody(
            referencePosition=list(pos),
            **({"initialDisplacement": [0.0, 0.0, lift]} if lift else {}),
            inertia=inertia,
            gravity=[0.0, 0.0, -GRAVITY],
            nodeType=exu.NodeType.RotationRxyz,
            returnDict=True,
        )
        loads.append(b["loadNumber"])
        return b["bodyNumber"], b["nodeNumber"]

    loads: list[int] = []
    hc, hb = v.carbody.cg_height, v.bogie.cg_height
    carbody = rigid(v.carbody, (x0, 0.0, hc - drop))
    xb = x0 + np.array([geo.semi_bogie_distance, -geo.semi_bogie_distance])
    bogies = tuple(rigid(v.bogie, (x, 0.0, hb - drop)) for x in xb)
    a = geo.semi_wheelbase
    ws_x = np.array([xb[0] + a, xb[0] - a, xb[1] + a, xb[1] - a])
    wheelsets = tuple(rigid(v.wheelset, (x, 0.0, r0 - drop)) for x in ws_x)
    frames = (Frame(carbody[0], v.carbody, float(x0), hc, loads[0]),)
    frames += tuple(Frame(b, v.bogie, float(x), hb, ld) for (b, _), x, ld in zip(bogies, xb, loads[1:3], strict=True))
    frames += tuple(
        Frame(w, v.wheelset, float(x), r0, ld) for (w, _), x, ld in zip(wheelsets, ws_x, loads[3:], strict=True)
    )
    return Car(v, carbody, bogies, wheelsets, xb, ws_x, frames, frame0)


def static_wheel_load(v: Vehicle) -> float:
    """Static vertical load of one wheel [N]: the car's weight over its eight wheels."""
    return GRAVITY * (v.carbody.mass + 2 * v.bogie.mass + 4 * v.wheelset.mass) / 8.0
