"""The design space: names, units, bounds, benchmark values; conversion to SI at the boundary.

Designs are given in the paper's units (``c1`` in kN·s/m, stiffnesses in N/m, ``k4`` in
N·m/rad, ``alpha`` dimensionless) as ``{name: value}``; :meth:`DesignSpace.to_si` converts
once for the model.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from sim.errors import InputError
from sim.units import factor


class DesignError(InputError):
    """A design has unknown or missing variables, or a value outside the bounds."""


class BenchmarkMismatch(DesignError):
    """The design space's benchmark is not the vehicle's own suspension."""


@dataclass(frozen=True)
class UnitCube:
    """Design units (n, d) <-> unit cube, per variable linear or (``log``) logarithmic."""

    lower: np.ndarray
    upper: np.ndarray
    log: np.ndarray | None = None  # (d,) bool; None: every variable linear

    def __post_init__(self):
        lo, hi = np.asarray(self.lower, dtype=float), np.asarray(self.upper, dtype=float)
        log = np.zeros(len(lo), bool) if self.log is None else np.asarray(self.log, dtype=bool)
        if lo.shape != hi.shape or log.shape != lo.shape:
            raise DesignError(f"unit cube: lower {lo.shape}, upper {hi.shape} and log {log.shape} differ in shape")
        if np.any(hi <= lo):
            raise DesignError(f"unit cube: every upper bound must exceed its lower bound, got {lo} .. {hi}")
        if np.any(log & (lo <= 0)):
            raise DesignError(f"unit cube: a log-scaled variable needs a positive lower bound, got {lo[log]}")
        object.__setattr__(self, "lower", lo)
        object.__setattr__(self, "upper", hi)
        object.__setattr__(self, "log", log)

    def warped_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The bounds in the warped coordinates (log of the bound where ``log``)."""
        return np.where(self.log, np.log(np.where(self.log, self.lower, 1.0)), self.lower), np.where(
            self.log, np.log(np.where(self.log, self.upper, 1.0)), self.upper
        )

    def to_unit(self, x: np.ndarray) -> np.ndarray:
        x = np.array(np.atleast_2d(x), dtype=float)
        if self.log.any():
            x[:, self.log] = np.log(x[:, self.log])
        a, b = self.warped_bounds()
        return (x - a) / (b - a)

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        a, b = self.warped_bounds()
        x = a + np.atleast_2d(np.asarray(u, dtype=float)) * (b - a)
        if self.log.any():
            x[:, self.log] = np.exp(x[:, self.log])
        return x

    def to_dict(self) -> dict:
        return {"lower": self.lower.tolist(), "upper": self.upper.tolist(), "log": self.log.tolist()}


@dataclass(frozen=True)
class Variable:
    name: str
    unit: str
    lower: float
    upper: float
    benchmark: float
    log: bool = False


@dataclass(frozen=True)
class DesignSpace:
    variables: tuple[Variable, ...]

    @classmethod
    def box(cls, lower, upper, log=None, names=None) -> DesignSpace:
        """Dimensionless variables (``x0``, ``x1``, … unless ``names``) in the box ``lower``..``upper``
        (``log``: per variable), the benchmark at the box's centre (a test problem's space)."""
        lo, hi = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
        log = np.zeros(len(lo), bool) if log is None else np.asarray(log, dtype=bool)
        names = [f"x{i}" for i in range(len(lo))] if names is None else list(names)
        return cls(tuple(
            Variable(n, "-", float(a), float(b), float(np.sqrt(a * b) if g else (a + b) / 2), bool(g))
            for n, a, b, g in zip(names, lo, hi, log, strict=True)
        ))  # fmt: skip

    @property
    def names(self) -> list[str]:
        return [v.name for v in self.variables]

    @property
    def lower(self) -> np.ndarray:
        return np.array([v.lower for v in self.variables])

    @property
    def upper(self) -> np.ndarray:
        return np.array([v.upper for v in self.variables])

    @property
    def log(self) -> np.ndarray:
        """(d,) bool: the variables sampled (and modelled) in log space."""
        return np.array([v.log for v in self.variables], dtype=bool)

    @property
    def dim(self) -> int:
        return len(self.variables)

    def benchmark(self) -> np.ndarray:
        return np.array([v.benchmark for v in self.variables])

    def vector(self, design: dict[str, float], *, check_bounds: bool = True) -> np.ndarray:
        """(d,) array in design units from ``{name: value}``; rejects unknown/missing names
        and values outside the bounds."""
        unknown = sorted(set(design) - set(self.names))
        missing = [n for n in self.names if n not in design]
        if unknown or missing:
            raise DesignError(f"design variables: unknown {unknown}, missing {missing}; expected exactly {self.names}")
        x = np.array([float(design[n]) for n in self.names])
        if check_bounds:
            self.check(x)
        return x

    def check_model(self, scenario) -> None:
        """The space against the model it designs (a sim.params.Scenario), :class:`DesignError` naming
        what disagrees: every variable must be one the model can set (sim.params.DESIGN_FIELDS, and
        TRAIN_DESIGN_FIELDS where the train has ivs couplings), and the benchmark must be the
        vehicle's own suspension: ``--design benchmark`` and a study's benchmark run simulate the
        design space's values, so a vehicle that says otherwise is refused, never simulated as a
        hybrid of the two."""
        from sim.params import DESIGN_FIELDS, TRAIN_DESIGN_FIELDS

        allowed = list(DESIGN_FIELDS) + list(TRAIN_DESIGN_FIELDS)
        unknown = sorted(set(self.names) - set(allowed))
        if unknown:
            raise DesignError(f"design_space: unknown variables {unknown}; allowed {allowed}")
        train_vars = sorted(set(self.names) & set(TRAIN_DESIGN_FIELDS))
        couplings = scenario.train.couplings if scenario.train is not None else []
        if train_vars and not any(c.kind == "ivs" for c in couplings):
            raise DesignError(f"design_space: {train_vars} need scenario.train with ivs couplings")
        bad = []
        for v in self.variables:
            if v.name not in DESIGN_FIELDS:
                continue
            group, field = DESIGN_FIELDS[v.name]
            own = float(getattr(getattr(scenario.vehicle, group), field)) / factor(v.unit)
            if not math.isclose(own, v.benchmark, rel_tol=1e-6, abs_tol=1e-12):
                bad.append(
                    f"{v.name}: design_space.{v.name}.benchmark = {v.benchmark:g} {v.unit}, the vehicle's {own:g}"
                )
        if bad:
            lines = "\n  ".join(bad)
            raise BenchmarkMismatch(f"the design space's benchmark is not the vehicle's suspension:\n  {lines}")

    def near_bounds(self, x: np.ndarray, share: float = 0.02) -> list[str]:
        """The variables of design ``x`` (d,) within ``share`` of their range (in the unit cube, log
        where the variable is) of a bound, each as "name = value unit, within 2 % of its upper end
        (bound)"."""
        u = self.to_unit(np.asarray(x, dtype=float))[0]
        out = []
        for v, xi, ui in zip(self.variables, x, u, strict=True):
            if ui <= share or ui >= 1.0 - share:
                end, bound = ("lower", v.lower) if ui <= share else ("upper", v.upper)
                out.append(
                    f"{v.name} = {xi:.4g} {v.unit}, within {share * 100:g} % of its range's {end} end ({bound:g})"
                )
        return out

    def check(self, x: np.ndarray) -> None:
        """Raise :class:`DesignError` naming every variable of ``x`` (d,) outside its bounds."""
        bad = [
            f"{v.name} = {xi:g} {v.unit} (allowed {v.lower:g} .. {v.upper:g})"
            for v, xi in zip(self.variables, x, strict=True)
            if not (v.lower - 1e-12 * abs(v.lower) <= xi <= v.upper + 1e-12 * abs(v.upper))
        ]
        if bad:
            raise DesignError("design outside the design space: " + "; ".join(bad))

    def as_dict(self, x: np.ndarray) -> dict[str, float]:
        return {n: float(v) for n, v in zip(self.names, x, strict=True)}

    def to_si(self, x: np.ndarray) -> dict[str, float]:
        """``{name: SI value}`` for a design vector ``x`` (d,) in design units."""
        return {v.name: float(xi) * factor(v.unit) for v, xi in zip(self.variables, x, strict=True)}

    @cached_property
    def cube(self) -> UnitCube:
        """The space's unit cube (log-scaled variables in log space): the one the sampler draws in,
        the optimiser measures distances in and the surrogate models in."""
        return UnitCube(self.lower, self.upper, self.log)

    def to_unit(self, x: np.ndarray) -> np.ndarray:
        """Map designs (n, d) to the unit cube (log-scaled variables in log space)."""
        return self.cube.to_unit(x)

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        """Inverse of :meth:`to_unit`: unit-cube points (n, d) to design units."""
        return self.cube.from_unit(u)

    def read_design(self, spec: str) -> np.ndarray:
        """``'benchmark'`` or a JSON file ``{name: value}`` (design units) -> (d,) vector."""
        if spec == "benchmark":
            return self.benchmark()
        path = Path(spec)
        if not path.is_file():
            raise DesignError(f"--design {spec!r}: expected 'benchmark' or a JSON file {{name: value}}")
        try:
            data = json.loads(path.read_text())
        except json.JSONDecodeError as exc:
            raise DesignError(f"{path}: not valid JSON ({exc})") from exc
        if not isinstance(data, dict):
            raise DesignError(f"{path}: expected a JSON object {{name: value}}")
        return self.vector(data)
