"""What every surrogate kind shares: the contract, the errors, the checks and the stored metadata.

``fit(X, Y)`` returns the model; ``predict(X)`` -> (mean (n, m), std (n, m) or None) in the
outputs' own units. X: (n, d) designs in design units; Y: (n, m) outputs in their units.
"""

from __future__ import annotations

import hashlib
import json
import platform
from dataclasses import asdict
from pathlib import Path
from typing import Protocol

import numpy as np

from .settings import Settings
from .transforms import OutputChain

FORMAT = 2  # stored-model format: named output transforms and the input's log mask (a file of another is refused)


class ModelMismatchError(ValueError):
    """A stored surrogate was trained for another design space or output set, or stored in another format."""

    bad_input = True  # the command line exits 2 with the message (sim.errors.is_bad_input)


class SurrogateFitError(RuntimeError):
    """A surrogate could not be fitted to the data (the message says which output and why)."""

    bad_input = True


class Cube(Protocol):
    """The design space's unit cube the surrogate models in, given to it by the design space
    (``sampling.designspace.DesignSpace.cube``): bounds (d,), the log mask (d,) and the maps."""

    lower: np.ndarray
    upper: np.ndarray
    log: np.ndarray

    def warped_bounds(self) -> tuple[np.ndarray, np.ndarray]: ...
    def to_unit(self, x: np.ndarray) -> np.ndarray: ...
    def from_unit(self, u: np.ndarray) -> np.ndarray: ...
    def to_dict(self) -> dict: ...


class Surrogate(Protocol):
    settings: Settings
    names_in: list[str]
    names_out: list[str]
    cube: Cube

    def fit(self, X: np.ndarray, Y: np.ndarray, weights: np.ndarray | None = None) -> Surrogate: ...
    def predict(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]: ...
    def save(self, path: str | Path, extra: dict | None = None) -> Path: ...
    def fingerprint(self) -> str: ...


class SurrogateBase:
    """Names, the input cube and the output chain; the checks and metadata every kind stores."""

    def __init__(self, settings: Settings, names_in, names_out, cube: Cube):
        self.settings = settings
        self.names_in = list(names_in)
        self.names_out = list(names_out)
        if len(cube.lower) != len(self.names_in):
            raise ValueError(f"unit cube of {len(cube.lower)} variables for inputs {self.names_in}")
        self.cube = cube

    @property
    def lower(self) -> np.ndarray:
        return self.cube.lower

    @property
    def upper(self) -> np.ndarray:
        return self.cube.upper

    @staticmethod
    def _weights(weights, n: int) -> np.ndarray | None:
        """Per-sample weights (n,), checked finite and positive; None: every sample alike."""
        if weights is None:
            return None
        w = np.asarray(weights, dtype=float).reshape(-1)
        if w.shape != (n,) or not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise ValueError(f"weights must be {n} finite positive numbers, got shape {w.shape}")
        return w

    def _targets(self, X: np.ndarray, Y: np.ndarray) -> np.ndarray:
        """Check (X, Y), fit the output chain on Y and return the model's targets."""
        X, Y = np.asarray(X, dtype=float), np.asarray(Y, dtype=float)
        self._check_x(X)
        if Y.ndim != 2 or Y.shape != (len(X), len(self.names_out)):
            raise ValueError(f"Y must be (n, {len(self.names_out)}), got {Y.shape}")
        measured = np.isfinite(Y).sum(axis=0)  # NaN: not measured on that sample (a raced case)
        for name, k in zip(self.names_out, measured, strict=True):
            if k < 2:
                raise SurrogateFitError(
                    f"output {name!r}: measured (finite) on {k} of {len(Y)} samples; at least 2 are needed to fit it"
                )
        s = self.settings
        self.outputs = OutputChain.fitted(
            self.names_out,
            Y,
            caps=s.output_caps,
            scales=s.output_scales,
            log=s.log_outputs,
            standardise=s.standardise_outputs,
        )
        self.n_train_ = len(X)
        return self.outputs.forward(Y)

    def _check_x(self, X: np.ndarray) -> None:
        if X.ndim != 2 or X.shape[1] != len(self.names_in):
            raise ValueError(f"X must be (n, {len(self.names_in)}) in the order {self.names_in}, got {X.shape}")

    def _checked(self, X) -> np.ndarray:
        if not hasattr(self, "n_train_"):
            raise RuntimeError("surrogate is not fitted: call fit() or load() first")
        X = np.asarray(X, dtype=float)
        self._check_x(X)
        return X

    def fingerprint(self) -> str:
        payload = {"in": self.names_in, "out": self.names_out, **self.cube.to_dict()}
        return hashlib.sha256(json.dumps(payload).encode()).hexdigest()[:16]

    def meta(self, extra: dict | None = None) -> dict:
        import torch

        return {
            "format": FORMAT,
            "settings": asdict(self.settings),
            "names_in": self.names_in,
            "names_out": self.names_out,
            **self.cube.to_dict(),
            "outputs": self.outputs.to_list(),
            "n_train": self.n_train_,
            "fingerprint": self.fingerprint(),
            "torch": str(torch.__version__),
            "numpy": np.__version__,
            "python": platform.python_version(),
            "train_info": getattr(self, "train_info_", []),
            **(extra or {}),
        }

    @classmethod
    def restored(cls, meta: dict, path: Path, names_in, cube: Cube):
        """An unfitted model of this kind from stored ``meta``, checked against the design space's
        names and ``cube``."""
        if meta.get("format") != FORMAT:
            raise ModelMismatchError(
                f"{path}: stored in surrogate format {meta.get('format', 1)}, this version reads format {FORMAT}; "
                "retrain it (crosswind train)"
            )
        want = cube.to_dict()
        same = len(meta["lower"]) == len(want["lower"]) and (
            np.allclose(meta["lower"], want["lower"])
            and np.allclose(meta["upper"], want["upper"])
            and list(meta["log"]) == list(want["log"])
        )
        if meta["names_in"] != list(names_in) or not same:
            raise ModelMismatchError(
                f"{path}: surrogate was trained for variables {meta['names_in']} with bounds "
                f"{meta['lower']}..{meta['upper']} (log {meta['log']}), not for {list(names_in)} "
                f"{want['lower']}..{want['upper']} (log {want['log']})"
            )
        obj = cls(Settings(**meta["settings"]), meta["names_in"], meta["names_out"], cube)
        obj.n_train_ = meta["n_train"]
        obj.outputs = OutputChain.from_list(meta["outputs"])
        obj.meta_ = meta
        return obj
