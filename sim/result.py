"""The result of one simulation (or of a design over load cases or track realisations).

One frozen type from the model to the store and the reports; :meth:`SimResult.to_dict` is its JSON
form (the CLI's ``--json``, the run store), without the time histories.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

OK = "ok"
STOPS_WITH_METRICS = ("flange_climb", "wheel_lift", "unloaded")  # ended early by a stop rule, metrics up to there


@dataclass(frozen=True)
class SimResult:
    status: str  # ok | flange_climb | wheel_lift | unloaded | diverged | solver_failed | error | failed | timeout
    reason: str | None = None
    metrics: dict[str, float] | None = None  # the metrics' own units (forces in kN)
    max_location: dict[str, dict] | None = None  # per metric: where, time_s, distance_m, … (car, case, realisation)
    simulated_time_s: float | None = None
    wall_time_s: float | None = None
    model_hash: str | None = None
    cpu_time_s: float | None = None  # the worker's CPU seconds: a run's cost, whatever else shares the machine
    static_wheel_load_kN: float | None = None
    wheel_lift_time_s: float | None = None
    postprocess: dict | None = None  # how the metrics were read (sim.params.Postprocess)
    per_car: dict[str, dict[str, float]] | None = None  # a train: each car's metrics
    train_speed_kmh: dict[str, float] | None = None  # under a drive: start, end
    cases: dict[str, dict] | None = None  # over load cases: each case's status, reason, metrics
    realisations: dict[str, dict] | None = None  # over track realisations: each seed's status, reason, metrics
    history: dict | None = field(default=None, repr=False, compare=False)  # time histories (simulate(history=True))

    @property
    def ok(self) -> bool:
        return self.status == OK

    @classmethod
    def failure(cls, status: str, reason: str, **kw) -> SimResult:
        """A run that produced nothing to measure, with why."""
        return cls(status=status, reason=reason, **kw)

    def replace(self, **changes) -> SimResult:
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """JSON form: the core fields always, the optional ones where set; never the histories."""
        core = ("status", "reason", "metrics", "max_location", "simulated_time_s", "wall_time_s", "model_hash")
        out = {}
        for f in dataclasses.fields(self):
            if f.name == "history":
                continue
            v = getattr(self, f.name)
            if f.name in core or v is not None:
                out[f.name] = v
        return out

    @classmethod
    def from_dict(cls, d: dict) -> SimResult:
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - names)
        if unknown:
            raise ValueError(f"simulation result: unknown fields {unknown}; known {sorted(names)}")
        return cls(**d)
