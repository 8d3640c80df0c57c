"""The five import names crosswind installs at the top level (``pipeline``, ``sampling``,
``surrogate``, ``optimise``, ``sim``: the folders the design fixes) and the check that each one is
crosswind's own.

They are generic names, so something else can answer to one of them: a module or folder of that
name in the working directory or earlier on ``sys.path`` (Python then imports it instead of
crosswind's), or another distribution installed into the same site-packages (pip then writes
both into one folder). :func:`check` finds each name's package without importing it and refuses
one that does not sit beside ``pipeline``, naming the name, the path it resolves to and the fix.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

NAMES = ("pipeline", "sampling", "surrogate", "optimise", "sim")


class ImportNameClash(ImportError):
    """One of crosswind's import names resolves to something that is not crosswind's."""

    bad_input = True


def check() -> None:
    """Raise :class:`ImportNameClash` when one of :data:`NAMES` resolves outside the folder that
    holds crosswind's ``pipeline``."""
    home = Path(__file__).resolve().parent.parent
    for name in NAMES:
        spec = importlib.util.find_spec(name)
        where = None if spec is None else (spec.origin or next(iter(spec.submodule_search_locations or ()), None))
        if where is None:
            raise ImportNameClash(f"import name {name!r}: not found beside crosswind's pipeline in {home}")
        path = Path(where).resolve()
        top = path.parent.parent if path.name == "__init__.py" else path.parent
        if path.name != "__init__.py" or top != home:
            raise ImportNameClash(
                f"import name {name!r} resolves to {path}, not to crosswind's {home / name}: a module or folder "
                f"called {name!r} earlier on sys.path (e.g. in the working directory) shadows it; rename it, or run "
                "crosswind from another directory"
            )
