"""The paper's loop: train → NSGA-III on the surrogate → re-simulate k front solutions →
criterion → stop or add them to the training set; then choose a design.

The loop holds no state of its own: every step is read from and written to a ``recorder``
(the pipeline's run store), and every random choice is seeded from the config and the cycle
number, so a killed loop re-derives the same cycle and the store's de-duplication returns
the simulations already done. The simulator is an ``evaluator`` (the vehicle model through
the sampling executor, or an analytic test problem).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Protocol

import numpy as np

from surrogate.model import SurrogateFitError

from .accuracy import accuracy_criterion
from .front import Front
from .goals import Bounded
from .infill import candidates, select
from .nsga import run_nsga3
from .polish import polish_front
from .preference import hypervolume
from .problem import SurrogateProblem


@dataclass(frozen=True)
class Simulated:
    """Re-simulations raced over the realisations: outputs Y (k, m) (a NaN row where a simulation
    failed) and which rows stand on every realisation (``full``, (k,) bool); the accuracy criterion
    is judged on those, a row on fewer realisations carrying their scatter as well as the surrogate's error."""

    Y: np.ndarray
    full: np.ndarray


@dataclass(frozen=True)
class LoopOutcome:
    """How the loop ended: whether the criterion was met, the last cycle with a front (None: none), and why."""

    converged: bool
    final_cycle: int | None
    reason: str

    def to_dict(self) -> dict:
        return asdict(self)


class Evaluator(Protocol):
    def __call__(self, X: np.ndarray, *, origin: str, cycle: int | None) -> np.ndarray | Simulated:
        """Simulate designs X (k, d); metrics (k, m), a NaN row where a simulation failed (or
        :class:`Simulated`, when raced)."""


class Recorder(Protocol):
    def training_data(self) -> tuple[np.ndarray, np.ndarray]: ...
    def training_weights(self) -> np.ndarray | None: ...
    def n_simulations(self) -> int: ...
    def get_cycle(self, cycle: int) -> dict | None: ...
    def save_cycle(self, cycle: int, **fields) -> None: ...
    def load_surrogate(self, cycle: int): ...
    def save_surrogate(self, cycle: int, model) -> str: ...
    def load_front(self, cycle: int) -> Front | None: ...
    def save_front(self, cycle: int, front: Front) -> str: ...


@dataclass(frozen=True)
class LoopSettings:
    population: int
    generations: int
    partitions: int
    seed: int
    infill_k: int
    infill_strategy: str
    criterion_pct: float
    max_cycles: int
    max_simulations: int
    constraints: bool
    decision_method: str
    decision_weights: tuple[float, ...]
    min_cv_r2: float | None = None  # also require every metric's CV R² ≥ this to stop (None: paper)
    trust_radius_factor: float | None = None  # trust region: r = factor × median nearest-neighbour distance
    output_floor_margin: float | None = None  # predictions ≥ min(Y) − margin × range(Y) per metric (None: off)
    polish: str = "off"  # off | final (the front the design is chosen from) | every_cycle (optimise/polish.py)
    infill_beta: float = 2.0  # optimistic infill: NSGA-III also on mean − beta × std (lower confidence bound)
    decision_confirm: int = 1  # simulate this many best-predicted front designs, choose on the simulations
    decision_include_simulated: bool = False  # the designs already simulated compete in the decision too


POOL_CYCLE_OFFSET = 5000  # the optimistic pool's NSGA-III draws from a seed stream of its own


class Optimistic:
    """A surrogate seen optimistically: its mean − ``beta`` × std (a lower confidence bound)."""

    def __init__(self, model, beta: float):
        self.model, self.beta = model, beta

    def predict(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        mean, std = self.model.predict(X)
        if std is None:
            raise ValueError("optimistic infill needs a surrogate with a predictive std (ensemble or gp)")
        return mean - self.beta * std, std


def trust_radius(X: np.ndarray, space, factor: float) -> float:
    """factor × the median nearest-neighbour distance of the designs X (n, d) in ``space``'s unit cube."""
    u = space.to_unit(X)
    d = np.sqrt(((u[:, None, :] - u[None, :, :]) ** 2).sum(axis=2))
    np.fill_diagonal(d, np.inf)
    return float(factor * np.median(d.min(axis=1)))


class Objectives:
    """A surrogate of the outputs seen through its first ``n`` columns, the objectives."""

    def __init__(self, model, n: int):
        self.model, self.n = model, n

    def predict(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        mean, std = self.model.predict(X)
        return mean[:, : self.n], None if std is None else std[:, : self.n]


def optimise_on(
    model,
    space,
    limits,
    s: LoopSettings,
    cycle: int,
    X_train: np.ndarray | None = None,
    Y_train: np.ndarray | None = None,
    constraints: Bounded = Bounded(),
) -> Front:
    """NSGA-III on the surrogate (its outputs the objectives, then the constrained metrics); front
    X, F (predicted objectives), std where available."""
    problem = surrogate_problem(model, space, limits, s, X_train, Y_train, constraints)
    front = run_nsga3(
        problem, population=s.population, generations=s.generations, partitions=s.partitions, seed=s.seed + 7919 * cycle
    )
    if s.polish == "every_cycle":
        front = polished(model, front, problem, X_train, len(limits))
    _, std = Objectives(model, len(limits)).predict(front.X) if len(front.X) else (None, None)
    return front.replace(std=std)


def surrogate_problem(
    model, space, limits, s: LoopSettings, X_train=None, Y_train=None, constraints: Bounded = Bounded()
) -> SurrogateProblem:
    """The pymoo problem over ``model`` with the configured guards (limits, trust region, output
    floor on the objectives) and the constraints on other outputs."""
    guards = {}
    n = len(limits)
    if s.trust_radius_factor is not None and X_train is not None and len(X_train) > 1:
        guards = {"trust_points": X_train, "trust_radius": trust_radius(X_train, space, s.trust_radius_factor)}
    if s.output_floor_margin is not None and Y_train is not None and len(Y_train) > 1:
        span = np.ptp(Y_train[:, :n], axis=0)
        guards["output_floor"] = Y_train[:, :n].min(axis=0) - s.output_floor_margin * span
        guards["output_scale"] = span
    return SurrogateProblem(
        model.predict, space, n_obj=n, limits=limits if s.constraints else None, constraints=constraints, **guards
    )


def polished(model, front: Front, problem: SurrogateProblem, X_train: np.ndarray | None = None, n_obj=None) -> Front:
    """The front refined along each point's direction on ``model``'s objectives within ``problem``'s
    constraints, no point moving farther from the simulated designs ``X_train`` than it started."""
    if not len(front.X):
        return front
    view = Objectives(model, n_obj or front.F.shape[1])
    X, F, n = polish_front(view.predict, front.X, front.F, problem.space, feasible=problem.feasible, data=X_train)
    _, std = view.predict(X)
    return front.replace(X=X, F=F, std=std, n_polished=n)


def optimistic_pool(
    model, space, limits, s: LoopSettings, cycle: int, X_train=None, Y_train=None, constraints: Bounded = Bounded()
) -> dict:
    """NSGA-III on mean − β·std: designs the surrogate is unsure of and might be better than its
    front (exploration where the data is thin). pool_X, pool_F (mean), pool_lcb."""
    pool = optimise_on(
        Optimistic(model, s.infill_beta), space, limits, s, cycle + POOL_CYCLE_OFFSET, X_train, Y_train, constraints
    )
    mean = Objectives(model, len(limits)).predict(pool.X)[0] if len(pool.X) else pool.F
    return {"pool_X": pool.X, "pool_F": mean, "pool_lcb": pool.F}


def fitted_by(make: Callable[[], object]) -> Callable[..., tuple]:
    """The loop's ``train`` that fits ``make()`` and measures no CV quality (None)."""
    return lambda X, Y, w=None: (make().fit(X, Y, weights=w), None)


def run_loop(
    *,
    evaluator: Evaluator,
    recorder: Recorder,
    train: Callable[..., tuple],
    space,
    limits: np.ndarray,
    settings: LoopSettings,
    log: Callable[[str], None] = lambda m: None,
    constraints: Bounded = Bounded(),
) -> LoopOutcome:
    """Run (or resume) the loop; returns how it ended.

    The surrogate and the evaluator work on the outputs: the objectives (as many as ``limits``)
    first, then the metrics ``constraints`` hold to bounds; the accuracy criterion is the paper's,
    summed over the objectives, and the per-metric errors of every output are stored with it.
    ``train(X, Y, w)`` returns the cycle's fitted surrogate and its CV quality (a dict with "r2"
    per output, or None: :func:`fitted_by`)."""
    s = settings
    final, converged, reason = None, False, "cycle limit reached"
    for c in range(s.max_cycles):
        rec = recorder.get_cycle(c)
        if rec and rec.get("stage") == "evaluated":
            final = c
            if rec.get("converged"):
                converged, reason = True, "criterion met"
                break
            continue
        if recorder.n_simulations() >= s.max_simulations:
            reason = f"simulation budget of {s.max_simulations} reached"
            break
        X, Y = recorder.training_data()
        model = _trained(recorder, train, c, X, Y, log)
        if isinstance(model, str):  # the fit failed: the study stops with the reason
            reason = model
            break
        front = _front(recorder, model, space, limits, s, c, X, Y, constraints, log)
        final = c
        if not len(front) and not (front.pool_X is not None and len(front.pool_X)):
            reason = (
                f"cycle {c}: NSGA-III found no design the surrogate predicts to meet the constraints"
                + (f" ({', '.join(constraints.names)})" if len(constraints) else "")
                + "; loosen them or sample more designs"
            )
            log(reason)
            recorder.save_cycle(c, stage="evaluated", criterion_pct=float("inf"), converged=0)
            break
        converged, any_ok = _resimulate(evaluator, recorder, model, front, limits, s, c, constraints, log)
        if converged:
            reason = "criterion met"
            break
        if not any_ok:
            reason = f"every re-simulation of cycle {c} failed; see the failure reasons in the run store"
            break
    return LoopOutcome(converged, final, reason)


def _trained(recorder: Recorder, train, c: int, X, Y, log):
    """Cycle ``c``'s surrogate: the stored one, or ``train(X, Y, w)``'s (weighted by the realisations
    behind each target), its cross-validated quality stored with it; the reason (a str) if the fit failed."""
    model = recorder.load_surrogate(c)
    if model is not None:
        return model
    log(f"cycle {c}: training the surrogate on {len(X)} simulations")
    try:
        model, quality = train(X, Y, recorder.training_weights())  # weights: the realisations behind each target
    except SurrogateFitError as exc:  # a study never crashes on a fit: it stops with the reason
        reason = f"cycle {c}: the surrogate could not be fitted to {len(X)} simulations: {exc}"
        log(reason)
        return reason
    recorder.save_cycle(
        c, n_train=len(X), surrogate_path=recorder.save_surrogate(c, model), quality=quality, stage="trained"
    )
    return model


def _front(recorder: Recorder, model, space, limits, s: LoopSettings, c: int, X, Y, constraints: Bounded, log) -> Front:
    """Cycle ``c``'s front of the surrogate: the stored one, or NSGA-III's (with the optimistic pool
    when that infill is configured), stored with its hypervolume."""
    front = recorder.load_front(c)
    if front is not None:
        return front
    log(f"cycle {c}: NSGA-III on the surrogate ({s.population} x {s.generations})")
    front = optimise_on(model, space, limits, s, c, X_train=X, Y_train=Y, constraints=constraints)
    if s.infill_strategy == "optimistic":
        front = front.replace(
            **optimistic_pool(model, space, limits, s, c, X_train=X, Y_train=Y, constraints=constraints)
        )
    hv = hypervolume(front.F, limits)
    recorder.save_cycle(c, front_path=recorder.save_front(c, front), n_front=len(front.F), hypervolume=hv,
                        stage="optimised")  # fmt: skip
    return front


def _resimulate(
    evaluator: Evaluator, recorder: Recorder, model, front: Front, limits, s: LoopSettings, c: int, constraints, log
) -> tuple[bool, bool]:
    """Re-simulate cycle ``c``'s infill and judge the paper's criterion on it (on the designs on every
    realisation when raced), with the R² gate; stores the cycle evaluated. Returns (converged,
    whether any re-simulation succeeded)."""
    k = min(s.infill_k, s.max_simulations - recorder.n_simulations())
    idx = select(front.F, k, s.infill_strategy, seed=s.seed + 104729 * c, std=front.std, pool_lcb=front.pool_lcb)
    Xc, Fc = candidates(front)
    log(f"cycle {c}: re-simulating {len(idx)} of {len(Fc)} candidate solutions")
    Ysim = evaluator(Xc[idx], origin="infill", cycle=c)
    Ysim, full = (Ysim.Y, Ysim.full) if isinstance(Ysim, Simulated) else (Ysim, np.ones(len(Ysim), bool))
    ok = np.all(np.isfinite(Ysim[:, : len(limits)]), axis=1)  # a race's constraint cases may not have run
    n_failed = int((~ok).sum())
    P = Fc[idx] if not len(constraints) else model.predict(Xc[idx])[0]  # the objectives as F, then the rest
    crit = cycle_criterion(P[full], Ysim[full], limits, constraints)
    converged = bool(ok.any() and crit["criterion_pct"] <= s.criterion_pct)
    if converged and not r2_accepted((recorder.get_cycle(c) or {}).get("quality"), s.min_cv_r2, c, log):
        converged = False
    recorder.save_cycle(
        c,
        criterion_pct=crit["criterion_pct"],
        per_metric_pct=crit["per_metric_pct"],
        infill_index=idx.tolist(),
        n_failed=n_failed,
        converged=int(converged),
        stage="evaluated",
    )
    log(f"cycle {c}: criterion {crit['criterion_pct']:.1f} % (threshold {s.criterion_pct:g} %), {n_failed} failed")
    return converged, bool(ok.any())


def cycle_criterion(P: np.ndarray, Ysim: np.ndarray, limits, constraints: Bounded) -> dict:
    """The paper's criterion over the objectives of the re-simulations that succeeded (``P``
    predicted, ``Ysim`` simulated outputs (k, m), NaN rows failed), with every output's mean relative
    error; infinite when none succeeded."""
    ok = np.all(np.isfinite(Ysim), axis=1)
    scale = np.concatenate([np.asarray(limits, float), constraints.scales()])
    if not ok.any():
        return {"criterion_pct": float("inf"), "per_metric_pct": [float("nan")] * len(scale), "k": 0}
    crit = accuracy_criterion(P[ok], Ysim[ok], floor=1e-6 * scale)
    # the paper's criterion sums the objectives' mean errors; the constrained outputs' stay beside it
    crit["criterion_pct"] = float(sum(crit["per_metric_pct"][: len(limits)]))
    return crit


def r2_accepted(quality: dict | None, min_cv_r2: float | None, cycle: int, log) -> bool:
    """Whether the cycle's cross-validated R² of every output reaches ``min_cv_r2`` (None: no gate)."""
    if min_cv_r2 is None:
        return True
    r2 = (quality or {}).get("r2") or {}
    if r2 and min(r2.values()) >= min_cv_r2:
        return True
    worst = min(r2.values()) if r2 else float("nan")
    log(f"cycle {cycle}: criterion met but CV R² {worst:.2f} < {min_cv_r2:g}: not accepted")
    return False


def decision_front(
    model, front: Front, space, limits, s: LoopSettings, X_train=None, Y_train=None, constraints: Bounded = Bounded()
) -> Front:
    """The front the design is chosen from: the final cycle's, polished on its surrogate when
    ``s.polish == "final"`` (within the same guards as NSGA-III)."""
    if s.polish != "final":
        return front
    problem = surrogate_problem(model, space, limits, s, X_train, Y_train, constraints)
    return polished(model, front, problem, X_train, len(limits))
