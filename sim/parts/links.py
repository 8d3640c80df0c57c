"""Connectors whose two ends sit on bodies in different track frames.

On a curve every body moves in the track frame at its own route position; a connector between two
of them needs, each step, the offset that makes its deflection the physical one
(:class:`sim.parts.frames.TrackFrames`). The parts that add connectors register them here.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Link:
    """``obj`` of ``kind`` 'cartesian' (3 offsets) or 'rigid' (6), between frame ``ia`` at marker
    position ``pa`` and frame ``ib`` at ``pb`` (body coordinates [m]), with the static ``base`` offset."""

    obj: int
    kind: str
    ia: int
    pa: np.ndarray
    ib: int
    pb: np.ndarray
    base: np.ndarray


@dataclass
class Links:
    items: list[Link] = field(default_factory=list)

    def add(self, obj: int, kind: str, ia: int, pa, ib: int, pb, base) -> int:
        self.items.append(
            Link(obj, kind, ia, np.asarray(pa, float), ib, np.asarray(pb, float), np.asarray(base, float))
        )
        return obj
