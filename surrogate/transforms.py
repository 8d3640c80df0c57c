"""The surrogate's input and output transforms, each with its inverse written once.

Inputs: the surrogate receives its unit cube from the design space (:class:`surrogate.base.Cube`;
the design space's own, ``sampling.designspace.UnitCube``), so it models a design as it was sampled.

Outputs (:class:`OutputChain`): steps applied in order and undone in reverse — :class:`Cap`
(a metric clipped, e.g. Q/P at 1.5: spikes as P -> 0 would wreck the fit; not invertible, so
the model predicts the capped metric), :class:`Divide` (fixed scales, e.g. a force / 200 kN),
:class:`Log` (fit log y) and :class:`Standardise` (z-score, fitted on the data). The inverse also
carries a predictive spread through, to first order (d(e^u) = e^u du). An output not measured on a
sample (NaN: a load case a race ran on promoted designs only) stays NaN through every step.
"""

from __future__ import annotations

import numpy as np

LOG_FLOOR = 1e-6  # log steps: y floored here so log(y) stays finite


class Cap:
    """y[:, j] clipped at ``caps[j]``; the inverse is the identity (the capped metric is modelled)."""

    kind = "cap"

    def __init__(self, caps: dict[int, float]):
        self.caps = {int(j): float(c) for j, c in caps.items()}

    def forward(self, y):
        for j, c in self.caps.items():
            y[:, j] = np.minimum(y[:, j], c)
        return y

    def inverse(self, t, s):
        return t, s

    def params(self):
        return {"caps": {str(j): c for j, c in self.caps.items()}}


class Divide:
    """y / divisor (m,)."""

    kind = "divide"

    def __init__(self, divisors):
        self.divisors = np.asarray(divisors, dtype=float)

    def forward(self, y):
        return y / self.divisors

    def inverse(self, t, s):
        return t * self.divisors, None if s is None else s * self.divisors

    def params(self):
        return {"divisors": self.divisors.tolist()}


class Log:
    """log(max(y, LOG_FLOOR)) in the columns ``cols``."""

    kind = "log"

    def __init__(self, cols):
        self.cols = [int(j) for j in cols]

    def forward(self, y):
        y[:, self.cols] = np.log(np.maximum(y[:, self.cols], LOG_FLOOR))
        return y

    def inverse(self, t, s):
        t[..., self.cols] = np.exp(t[..., self.cols])
        if s is not None:
            s[..., self.cols] = t[..., self.cols] * s[..., self.cols]
        return t, s

    def params(self):
        return {"cols": self.cols}


class Standardise:
    """(y − mean) / std, mean and std (m,) fitted on the training targets (std floored at 1e-12)."""

    kind = "standardise"

    def __init__(self, mean, std):
        self.mean, self.std = np.asarray(mean, dtype=float), np.asarray(std, dtype=float)

    @classmethod
    def fitted(cls, y):
        """Fitted on targets y (n, m), each column over its measured (finite) values."""
        if np.isnan(y).any():
            return cls(np.nanmean(y, axis=0), np.maximum(np.nanstd(y, axis=0), 1e-12))
        return cls(y.mean(axis=0), np.maximum(y.std(axis=0), 1e-12))

    def forward(self, y):
        return (y - self.mean) / self.std

    def inverse(self, t, s):
        return t * self.std + self.mean, None if s is None else s * self.std

    def params(self):
        return {"mean": self.mean.tolist(), "std": self.std.tolist()}


STEPS = {c.kind: c for c in (Cap, Divide, Log, Standardise)}


class OutputChain:
    """Metrics (n, m) -> model targets and back, through ``steps`` in order."""

    def __init__(self, steps: list):
        self.steps = list(steps)

    @classmethod
    def fitted(cls, names, Y, *, caps=None, scales=None, log=(), standardise=False) -> OutputChain:
        """The chain for metrics ``names`` and training data Y (n, m): cap ``caps`` {name: value},
        divide by ``scales`` {name: value} (1 for the others), log of ``log`` [names], then
        z-score when ``standardise``. Unknown names are refused."""
        names = list(names)
        for what, given in (("output_caps", caps or {}), ("output_scales", scales or {}), ("log_outputs", log)):
            bad = sorted(set(given) - set(names))
            if bad:
                raise ValueError(f"surrogate {what}: {bad} are not outputs of this model; its outputs are {names}")
        steps = []
        if caps:
            steps.append(Cap({names.index(n): c for n, c in caps.items()}))
        steps.append(Divide([float((scales or {}).get(n, 1.0)) for n in names]))
        if log:
            steps.append(Log([names.index(n) for n in log]))
        chain = cls(steps)
        if standardise:
            chain.steps.append(Standardise.fitted(chain.forward(Y)))
        return chain

    def forward(self, y: np.ndarray) -> np.ndarray:
        t = np.array(y, dtype=float, copy=True)
        for step in self.steps:
            t = step.forward(t)
        return t

    def inverse(self, t: np.ndarray, spread: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray | None]:
        """Targets (…, m) and optionally their spread back in the metrics' units."""
        t = np.array(t, dtype=float, copy=True)
        s = None if spread is None else np.array(spread, dtype=float, copy=True)
        for step in reversed(self.steps):
            t, s = step.inverse(t, s)
        return t, s

    def to_list(self) -> list[dict]:
        return [{"kind": st.kind, **st.params()} for st in self.steps]

    @classmethod
    def from_list(cls, items: list[dict]) -> OutputChain:
        steps = []
        for item in items:
            kw = {k: v for k, v in item.items() if k != "kind"}
            if item["kind"] == "cap":
                kw["caps"] = {int(j): c for j, c in kw["caps"].items()}
            steps.append(STEPS[item["kind"]](**kw))
        return cls(steps)
