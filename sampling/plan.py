"""One evaluation plan: a design × load cases × track realisations → simulation runs → one result.

A design is judged by simulating it in every load case on every track realisation of the plan;
the runs' results are then combined the same way wherever a design is judged (the study's
objectives, its verification on unseen track, the speed searches):

1. per realisation, the cases are combined metric by metric, worst first
   (:func:`sampling.cases.combine`), each metric over the cases that produce it, so a case may
   measure a metric set of its own; with several cases every case's metrics are also kept under
   ``<case>.<metric>``. A case of another discipline (``own``: running stability, ride, curving) keeps
   its metrics under its own name only, out of the worst-over-cases safety metrics;
2. over the realisations, every metric is aggregated as the robust settings say
   (:func:`sampling.realisations.aggregate`); one realisation (no robust settings) is taken as it is.

A case may run on the plan's first n realisations only (``case_seeds``: a short discipline case
judged on fewer track realisations than the crosswind case, to spend the budget where the scatter
is); its metrics are then aggregated over the realisations it ran on, the robust settings' way or
its own (``case_aggregates``: a stability case held on its worst realisation). Verification
(:meth:`EvaluationPlan.on_seeds`) runs every case on every seed.

A case without random inputs (a run-down on ideal track) is the same run on every realisation:
its scenario is not reseeded, so its model hash is one and the store keeps one run of it.

A race (successive halving over the realisations) may screen the designs on the safety cases alone
and run a case of another discipline only on the designs it promotes past its first rung
(``promoted``): :meth:`EvaluationPlan.screening` is the plan of that first rung, the promoted cases
left out and the kept cases' metrics still under ``<case>.<metric>``, so a constraint measured in a
kept case is judged there too.

Realisations are common random numbers: the k-th realisation is the same seed for every design, so
differences between designs are paired. A plan whose track has no random realisations but asks for
seeds is refused when it is made (:class:`PlanError`).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from sim.errors import InputError
from sim.params import Scenario
from sim.result import SimResult

from .cases import cases_hash, combine
from .realisations import SOURCES, CaseAggregate, Fidelity, RobustSpec, aggregate, random_sources, with_track_seed


class PlanError(InputError):
    """An evaluation plan that cannot be made: names the case, the track and what is needed."""


@dataclass(frozen=True)
class Run:
    """One simulation of a plan: load case ``case`` on realisation ``seed`` (None: the track's own)."""

    case: str
    seed: int | None
    scenario: Scenario


@dataclass(frozen=True)
class EvaluationPlan:
    """Load cases (name, scenario) and track seeds (None: the track as configured, one realisation),
    with the robust settings that aggregate over the seeds."""

    cases: tuple[tuple[str, Scenario], ...]
    robust: RobustSpec | None = None
    seeds: tuple[int | None, ...] = field(default=None)  # default: the robust training seeds, or (None,)
    own: frozenset[str] = frozenset()  # cases whose metrics stay under '<case>.<metric>' only
    case_seeds: tuple[tuple[str, int], ...] = ()  # (case, n): that case runs on the first n seeds only
    case_aggregates: tuple[tuple[str, CaseAggregate], ...] = ()  # (case, how its metrics aggregate over seeds)
    promoted: frozenset[str] = frozenset()  # cases a race runs only on the designs past its first rung
    named: bool = False  # keep '<case>.<metric>' names with one case (a screening plan of a multi-case one)

    def __post_init__(self):
        if not self.cases:
            raise PlanError("an evaluation plan needs at least one load case")
        names = [n for n, _ in self.cases]
        if len(set(names)) != len(names):
            raise PlanError(f"load case names must be distinct, got {names}")
        for name in [*self.own, *(c for c, _ in self.case_seeds), *self.promoted]:
            if name not in names:
                raise PlanError(f"load case {name!r} is not one of the plan's cases {names}")
        if self.own and len(self.own) == len(names):
            raise PlanError(f"every load case {names} keeps its metrics to itself; at least one must be a safety case")
        for name, n in self.case_seeds:
            if name not in self.own:
                raise PlanError(
                    f"load case {name!r}: realisations {n}: only a case of another discipline (safety: false) may run "
                    "on fewer realisations; the safety metrics are the worst over cases on every realisation"
                )
            if n < 1:
                raise PlanError(f"load case {name!r}: realisations must be >= 1, got {n}")
        for name in sorted(self.promoted - self.own):
            raise PlanError(
                f"load case {name!r}: race: promoted: only a case of another discipline (safety: false) may be left "
                "out of a race's first rung; the safety metrics are the objectives every design is ranked on"
            )
        for name, how in self.case_aggregates:
            if name not in names:
                raise PlanError(f"load case {name!r} is not one of the plan's cases {names}")
            if name not in self.own:
                raise PlanError(
                    f"load case {name!r}: aggregate {how.text!r}: only a case of another discipline (safety: false) "
                    "aggregates its own way; the safety metrics are the worst over cases, aggregated as robust says"
                )
        if self.seeds is None:
            object.__setattr__(self, "seeds", tuple(self.robust.track_seeds) if self.robust else (None,))
        if any(s is not None for s in self.seeds):
            fixed = [name for name, _ in self.cases if self.fixed(name)]
            if len(fixed) == len(self.cases):  # the one check that a track has random realisations
                name, sc = self.cases[0]
                try:
                    with_track_seed(sc, 0, self.sources)
                except ValueError as exc:
                    case = f" (load case {name!r})" if len(self.cases) > 1 else ""
                    raise PlanError(f"track seeds {list(self.seeds)}{case}: {exc}") from None

    def on_seeds(self, seeds: tuple[int, ...]) -> EvaluationPlan:
        """The same cases and aggregate on other realisations (e.g. the verification seeds), every
        case on every one of them."""
        return replace(self, seeds=tuple(seeds), case_seeds=())

    def first(self, n: int) -> EvaluationPlan:
        """The same plan on its first ``n`` realisations only (successive halving's first rung)."""
        return replace(self, seeds=tuple(self.seeds[:n]))

    def at(self, fidelity: Fidelity | None) -> EvaluationPlan:
        """The same plan with every load case at a cheaper ``fidelity`` (None: this plan)."""
        if fidelity is None:
            return self
        return replace(self, cases=tuple((name, fidelity.apply(name, sc)) for name, sc in self.cases))

    def screening(self) -> EvaluationPlan:
        """The plan of a race's first rung: the cases ``promoted`` left out (this plan when none are),
        the kept cases' metrics under their own names as in the whole plan."""
        if not self.promoted:
            return self
        kept = [n for n, _ in self.cases if n not in self.promoted]
        return replace(self.only(kept), promoted=frozenset(), named=True)

    def only(self, names) -> EvaluationPlan:
        """The same plan with the load cases ``names`` only (a screening's cheaper subset)."""
        known = [n for n, _ in self.cases]
        bad = [n for n in names if n not in known]
        if bad:
            raise PlanError(f"load cases {bad} are not the plan's; its cases are {known}")
        keep = set(names)
        cases = tuple((n, sc) for n, sc in self.cases if n in keep)
        own = frozenset(self.own & keep)
        if own == keep:  # no safety case left: the kept cases' metrics under their own names only
            own = frozenset()
        return replace(self, cases=cases, own=own, case_seeds=tuple((n, k) for n, k in self.case_seeds if n in keep),
                       case_aggregates=tuple((n, a) for n, a in self.case_aggregates if n in keep and n in own),
                       promoted=frozenset(self.promoted & keep))  # fmt: skip

    def fixed(self, name: str) -> bool:
        """Whether load case ``name`` has no random input acting among the plan's sources (the same run
        on every realisation)."""
        sc = dict(self.cases)[name]
        return not set(random_sources(sc, acting=True)) & set(self.sources)

    def _cases_on(self, j: int) -> list[tuple[str, Scenario]]:
        """The cases run on the plan's j-th realisation."""
        limit = dict(self.case_seeds)
        return [(name, sc) for name, sc in self.cases if j < limit.get(name, len(self.seeds))]

    @property
    def sources(self) -> tuple[str, ...]:
        """The random inputs a realisation seed draws (the robust settings', default all)."""
        return self.robust.sources if self.robust is not None else SOURCES

    def runs(self) -> list[Run]:
        """Every run of a design, realisation-major, the cases in order within each realisation."""
        fixed = (
            {name for name, _ in self.cases if self.fixed(name)} if any(s is not None for s in self.seeds) else set()
        )
        return [
            Run(name, seed, sc if seed is None or name in fixed else with_track_seed(sc, seed, self.sources))
            for j, seed in enumerate(self.seeds)
            for name, sc in self._cases_on(j)
        ]

    def per_realisation(self, results: list[SimResult]) -> list[tuple[int | None, SimResult]]:
        """Results in :meth:`runs` order → [(seed, result combined over the cases run on it)]."""
        counts = [len(self._cases_on(j)) for j in range(len(self.seeds))]
        if len(results) != sum(counts):
            raise PlanError(f"{len(results)} results for a plan of {sum(counts)} runs")
        out, start = [], 0
        for j, seed in enumerate(self.seeds):
            part = results[start : start + counts[j]]
            start += counts[j]
            if len(self.cases) == 1 and not self.named:
                out.append((seed, part[0]))
            else:
                names = [c for c, _ in self._cases_on(j)]
                out.append((seed, combine(list(zip(names, part, strict=True)), own=self.own)))
        return out

    def hash(self, design_si: dict[str, float]) -> str:
        """The model hash of a design judged on the plan's cases (one realisation)."""
        return cases_hash(self.cases, design_si, self.own)

    def judge(self, results: list[SimResult]) -> SimResult:
        """One result of a design from its runs' results (in :meth:`runs` order)."""
        per = self.per_realisation(results)
        if self.robust is None:
            if len(per) != 1:
                raise PlanError("several realisations need robust settings to aggregate them")
            return per[0][1]
        return aggregate(per, self.robust, dict(self.case_aggregates))
