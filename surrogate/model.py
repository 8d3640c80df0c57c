"""The surrogate kinds behind one contract (:class:`surrogate.base.Surrogate`): ``paper_mlp`` and
``ensemble`` (surrogate.mlp), ``gp`` (surrogate.gp). :func:`create` makes an unfitted one from its
settings, :func:`load` reads a stored one and refuses one trained for another design space."""

from __future__ import annotations

from pathlib import Path

from .base import FORMAT, Cube, ModelMismatchError, Surrogate, SurrogateFitError
from .gp import GP_ALPHA_LADDER, GPSurrogate, condition_gp
from .mlp import NetworkSurrogate
from .settings import Settings

KINDS = {"paper_mlp": NetworkSurrogate, "ensemble": NetworkSurrogate, "gp": GPSurrogate}

__all__ = [
    "FORMAT",
    "Cube",
    "GP_ALPHA_LADDER",
    "KINDS",
    "ModelMismatchError",
    "Settings",
    "Surrogate",
    "SurrogateFitError",
    "condition_gp",
    "create",
    "load",
]


def create(settings: Settings, names_in, names_out, cube: Cube) -> Surrogate:
    """An unfitted surrogate of ``settings.kind`` from inputs ``names_in``, modelled in the design
    space's unit ``cube`` (:class:`surrogate.base.Cube`), to outputs ``names_out``."""
    if settings.kind not in KINDS:
        raise ValueError(f"surrogate kind {settings.kind!r}: allowed {sorted(KINDS)}")
    return KINDS[settings.kind](settings, names_in, names_out, cube)


def load(path: str | Path, *, names_in, cube: Cube) -> Surrogate:
    """A stored surrogate (``.gp.pkl``: a GP, otherwise networks), checked against the design
    space's names and unit ``cube``."""
    path = Path(path)
    kind = GPSurrogate if path.name.endswith(".gp.pkl") else NetworkSurrogate
    return kind.read(path, names_in, cube)
