"""The experiment config's schema: the sections of an experiment YAML as validated models (each
field with its unit and what is allowed), the loaded experiment with its provenance and hash."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from sampling.designspace import DesignSpace, Variable
from sampling.plan import EvaluationPlan
from sampling.realisations import CaseAggregate, RobustSpec
from sim.metrics import METRIC_KEYS, REGISTRY
from sim.params import (
    Drive,
    Postprocess,
    RunDown,
    Scenario,
    Solver,
    Track,
    Train,
    Vehicle,
    Wind,
)
from sim.units import UnitError, factor, parse
from surrogate.settings import Settings as SurrogateSettings

INCLUDES = {
    ("scenario", "vehicle"): Vehicle,
    ("scenario", "track"): Track,
    ("scenario", "wind"): Wind,
    ("scenario", "train"): Train,
}


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)


class VariableSpec(Strict):
    unit: str
    min: float
    max: float
    benchmark: float
    log: bool = False
    note: str | None = None

    @model_validator(mode="after")
    def _bounds(self):
        try:
            factor(self.unit)
        except UnitError as exc:
            raise ValueError(str(exc)) from None
        if not self.min < self.max:
            raise ValueError(f"min ({self.min:g}) must be smaller than max ({self.max:g})")
        if not self.min <= self.benchmark <= self.max:
            raise ValueError(f"benchmark {self.benchmark:g} outside [{self.min:g}, {self.max:g}]")
        if self.log and self.min <= 0:
            raise ValueError("log scale needs min > 0")
        return self


class ScenarioSpec(Strict):
    vehicle: Vehicle
    track: Track
    wind: Wind
    speed: str = Field(description="running speed, e.g. '350 km/h'")
    solver: Solver
    postprocess: Postprocess = Postprocess()
    train: Train | None = None
    drive: Drive | None = None
    run_down: RunDown | None = None

    @field_validator("speed", mode="before")
    @classmethod
    def _speed(cls, v: object) -> str:
        try:
            value = parse(v, "speed")
        except UnitError as exc:
            raise ValueError(str(exc)) from None
        if value <= 0:
            raise ValueError("speed must be positive")
        return v


def _limit(name: str) -> float:
    """A metric's default limit, the registry's."""
    return REGISTRY[name].limit


class Limits(Strict):
    """Limits of the five metrics (and EN 14067-6 unloading), in the metrics' units; defaults the
    registry's (sim.metrics.registry)."""

    derailment_coefficient: float = Field(_limit("derailment_coefficient"), gt=0)
    vertical_force_kN: float = Field(_limit("vertical_force_kN"), gt=0)
    wheel_load_reduction: float = Field(_limit("wheel_load_reduction"), gt=0)
    wheelset_lateral_force_kN: Annotated[float, Field(gt=0)] | Literal["auto"] = Field(
        _limit("wheelset_lateral_force_kN"),
        description="H limit [kN]; 'auto': 15 + P0/3 with P0 the vehicle's own static axle load [kN] (GB/T 5599); "
        "55.5 is the paper's figure (P0 = 121.5 kN)",
    )
    overturning_coefficient: float = Field(_limit("overturning_coefficient"), gt=0)
    en14067_unloading: float = Field(_limit("en14067_unloading"), gt=0)


class SamplingSpec(Strict):
    n_initial: int = Field(200, ge=2)
    seed: int = 1
    lhs_optimization: Literal["random-cd", "lloyd", "none"] = "random-cd"
    workers: int = Field(2, ge=1)
    scheduler: str | None = None
    timeout_s: float = Field(900.0, gt=0)
    retries: int = Field(1, ge=0)


_SURROGATE = SurrogateSettings()  # the defaults live once, in surrogate.settings.Settings


class SurrogateSpec(Strict):
    """The surrogate's settings as the config gives them (surrogate.settings.Settings, validated);
    every default is Settings' own, except the paper's choices for the crosswind metrics, which only
    this schema knows: Q/P capped at ``qp_cap``, forces divided by ``output_scales`` (P_lim / 200 kN,
    H / 150 kN), ``log_qp`` (see :meth:`settings`)."""

    kind: Literal["paper_mlp", "ensemble", "gp"] = _SURROGATE.kind
    hidden: list[int] = Field(default_factory=lambda: list(_SURROGATE.hidden), min_length=1)
    activations: list[Literal["tanh", "softplus", "sigmoid", "relu", "silu"]] = Field(
        default_factory=lambda: list(_SURROGATE.activations), min_length=1
    )
    learning_rate: float = Field(_SURROGATE.learning_rate, gt=0)
    rho: float = Field(_SURROGATE.rho, gt=0, lt=1)
    epochs: int = Field(_SURROGATE.epochs, ge=1)
    batch_size: int = Field(_SURROGATE.batch_size, ge=0, description="0 = full batch")
    validation_fraction: float = Field(_SURROGATE.validation_fraction, ge=0, lt=1)
    patience: int = Field(_SURROGATE.patience, ge=1)
    ensemble_size: int = Field(_SURROGATE.ensemble_size, ge=1)
    qp_cap: float = Field(1.5, gt=0, description="Q/P clipped here before fitting (spikes as P -> 0 would wreck it)")
    output_scales: dict[str, float] = Field(
        default_factory=lambda: {"vertical_force_kN": 200.0, "wheelset_lateral_force_kN": 150.0},
        description="fixed divisor per metric (the paper's output scaling); 1 for the others",
    )
    cv_folds: int = Field(_SURROGATE.cv_folds, ge=2)
    seed: int = _SURROGATE.seed
    threads: int = Field(_SURROGATE.threads, ge=1)
    standardise_outputs: bool = Field(
        _SURROGATE.standardise_outputs, description="z-score targets (False: paper's fixed scales)"
    )
    log_qp: bool = Field(False, description="fit log(Q/P) instead of Q/P")
    gp_hyper_max: int | None = Field(
        _SURROGATE.gp_hyper_max,
        ge=10,
        description="gp: fit the kernel's hyperparameters on at most this many samples (seeded subset), then "
        "condition the GP on all of them; bounds the O(n^3)-per-step fit (None: all samples)",
    )
    gp_length_scale_min: float = Field(
        _SURROGATE.gp_length_scale_min,
        gt=0,
        le=10,
        description="gp: the shortest length scale of the Matérn kernel, as a fraction of each design variable's "
        "range (a shorter one would fit the realisations' scatter as the design's effect)",
    )

    @model_validator(mode="after")
    def _layers(self):
        if len(self.hidden) != len(self.activations):
            raise ValueError(f"hidden has {len(self.hidden)} layers but activations has {len(self.activations)}")
        bad = sorted(set(self.output_scales) - set(METRIC_KEYS))
        if bad:
            raise ValueError(f"output_scales: unknown metrics {bad}; known {list(METRIC_KEYS)}")
        return self

    def settings(self) -> SurrogateSettings:
        """The surrogate's own settings: the Q/P choices given by the metric's name."""
        d = self.model_dump()
        qp_cap, log_qp = d.pop("qp_cap"), d.pop("log_qp")
        qp = "derailment_coefficient"
        return SurrogateSettings(**d, output_caps={qp: qp_cap}, log_outputs=[qp] if log_qp else [])


class DecisionSpec(Strict):
    method: Literal["asf", "pseudo_weights", "min_worst_ratio"] = "min_worst_ratio"
    weights: list[float] = Field(default_factory=lambda: [0.2] * 5, min_length=5, max_length=5)
    confirm: int = Field(
        1,
        ge=1,
        le=100,
        description="simulate this many front designs with the best predicted preference score and choose the one "
        "whose simulated metrics score best (designs the loop already re-simulated are not simulated again); "
        "1: choose on the surrogate's prediction and simulate that design only (the paper)",
    )
    verify_budget: int = Field(
        3,
        ge=1,
        le=20,
        description="robust studies: verify at most this many designs, in the decision's order, until one meets "
        "every constraint on every unseen realisation; when none does, none is recommended",
    )
    include_simulated: bool = Field(
        False,
        description="let every design this run has already simulated successfully (benchmark, LHS, infill) compete "
        "in the decision on its simulated metrics; one of them is chosen when it scores better than every "
        "shortlisted front design. Off: the design comes from the front (the paper)",
    )


class OptimiserSpec(Strict):
    population: int = Field(300, ge=5)
    generations: int = Field(300, ge=1)
    partitions: int = Field(6, ge=1)
    seed: int = 1
    infill_k: int = Field(20, ge=1)
    infill_strategy: Literal["random", "spread", "uncertainty", "optimistic"] = "random"
    infill_beta: float = Field(
        2.0,
        gt=0,
        description="optimistic infill: half the picks come from NSGA-III on mean − beta × std (needs ensemble or gp)",
    )
    polish: Literal["off", "final", "every_cycle"] = Field(
        "off",
        description="refine front points along their own directions on the surrogate after NSGA-III "
        "(kept only where all predicted metrics improve, every constraint holds and the point ends no farther "
        "from the simulated designs than it started): off, the final front the design is chosen from, or every "
        "cycle's front. Measured on shifted DTLZ2 (medians of 20 seeds): IGD -0.010 at 670 evaluations, -0.005 at "
        "300; on the real paper study it changed the decision for predicted gains of 0.1 %; see docs/benchmarks.md",
    )
    criterion_pct: float = Field(35.0, gt=0)
    max_cycles: int = Field(25, ge=1)
    max_simulations: int = Field(700, ge=1)
    constraints: bool = False
    min_cv_r2: float | None = Field(
        None,
        le=1,
        description="also require every metric's cross-validated R² ≥ this "
        "before accepting the criterion (None: the paper's criterion alone)",
    )
    trust_radius_factor: float | None = Field(
        None,
        gt=0,
        description="keep NSGA-III within this multiple of the "
        "median nearest-neighbour distance of the simulated designs (None: off)",
    )
    output_floor_margin: float | None = Field(
        None,
        ge=0,
        description="treat a metric predicted below (smallest simulated value − margin × simulated range) "
        "as infeasible: a guard against NSGA-III exploiting surrogate errors (None: off)",
    )
    decision: DecisionSpec = DecisionSpec()


class Experiment(Strict):
    name: str
    description: str = ""
    scenario: ScenarioSpec
    design_space: dict[str, VariableSpec]
    limits: Limits = Limits()
    sampling: SamplingSpec = SamplingSpec()
    surrogate: SurrogateSpec = SurrogateSpec()
    optimiser: OptimiserSpec = OptimiserSpec()
    constraints: dict[str, str] = Field(
        {},
        description="constraints on other disciplines' metrics, '<case>.<metric>': expression (optimise.goals: "
        "'<= 1', '>= 0.2', '<= 1.1 * benchmark', '<= limit'); each is a constraint of NSGA-III on the surrogate's "
        "prediction and of the decision on the simulations",
    )
    robust: RobustSpec | None = Field(
        None,
        description="judge every design over several track realisations (track_seeds, the same for every "
        "design), its metrics aggregated (mean | max | mean_plus_k_sigma with k | quantile or cvar with level), "
        "and verify the chosen design against the benchmark on verify_seeds never used to train or choose; "
        "None: one realisation, the track file's seed (the paper)",
    )

    def build_scenario(self) -> Scenario:
        s = self.scenario
        return Scenario(**{name: getattr(s, name) for name in Scenario.model_fields})

    def design_space_obj(self) -> DesignSpace:
        return DesignSpace(
            tuple(
                Variable(name=n, unit=v.unit, lower=v.min, upper=v.max, benchmark=v.benchmark, log=v.log)
                for n, v in self.design_space.items()
            )
        )


class Loaded(BaseModel):
    """A validated experiment with its provenance."""

    model_config = ConfigDict(arbitrary_types_allowed=True)
    experiment: Experiment
    path: Path
    resolved: dict[str, Any]  # the merged raw config (includes expanded, overrides applied)
    cases: list[tuple[str, Scenario]] = []  # load cases (name, scenario); empty: the scenario alone
    own: list[str] = []  # load cases of other disciplines (safety: false)
    case_seeds: list[tuple[str, int]] = []  # (case, n): runs on the first n training realisations only
    case_aggregates: list[tuple[str, CaseAggregate]] = []  # (case, its own aggregate over realisations)
    promoted: list[str] = []  # load cases a race runs on the designs past its first rung only (race: promoted)
    overrides: list[str] = []  # the command line's --set, as given
    sources: dict[str, str] = {}  # included file of each section ('scenario.wind': its path)

    def wind_basis(self) -> dict:
        """What the scenario's wind loads rest on: the wind file (or 'inline') and its basis
        (CFD, wind tunnel, measured, published, ASSUMED; 'not stated' where the file says none)."""
        sc = self.experiment.build_scenario()
        winds = [("scenario", sc.wind, self.sources.get("scenario.wind", "inline"))]
        if sc.train is not None:
            winds += [(c.name, c.wind, "the train file") for c in sc.train.cars if c.wind is not None]
        parts = [{"car": car, "file": str(f), "name": w.name, "basis": w.basis or "not stated"} for car, w, f in winds]
        bases = {p["basis"] for p in parts}
        return {"file": parts[0]["file"], "basis": parts[0]["basis"] if len(bases) == 1 else "mixed", "winds": parts}

    def plan(self, *, robust: bool = True) -> EvaluationPlan:
        """How a design is judged: every load case on every training realisation, aggregated
        (``robust=False``: on the track files' own realisation)."""
        return EvaluationPlan(
            tuple(self.scenarios),
            self.experiment.robust if robust else None,
            own=frozenset(self.own),
            case_seeds=tuple(self.case_seeds) if robust else (),
            case_aggregates=tuple(self.case_aggregates) if robust else (),
            promoted=frozenset(self.promoted) if robust else frozenset(),
        )

    @property
    def scenarios(self) -> list[tuple[str, Scenario]]:
        """Every load case a design is simulated in (the scenario alone when none are listed)."""
        return self.cases or [("scenario", self.experiment.build_scenario())]

    @property
    def config_hash(self) -> str:
        """The study's identity: its resolved config without where the files lie (``base_dir``), so a
        checkout moved or cloned elsewhere resumes its run directories; the data files those paths
        point to enter each simulation's model hash by their digest."""
        text = json.dumps(_placeless(self.resolved), sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


HASH_FREE = ("base_dir", "basis")  # where the files lie; what a wind's loads rest on (metadata, not physics)


def _placeless(node):
    """``node`` without any key of :data:`HASH_FREE`, at every depth."""
    if isinstance(node, dict):
        return {k: _placeless(v) for k, v in node.items() if k not in HASH_FREE}
    if isinstance(node, list):
        return [_placeless(v) for v in node]
    return node
