"""The study's decision: the design chosen from the final front by the configured preference and
confirmed on simulations (:func:`decide`, its :class:`Choice`), and the typed record of it (which
design, from where, why, how it simulated; :class:`Decision`), assembled from the choice and the
simulations it used, stored as JSON (:meth:`Decision.to_dict`) and rendered as it is by the report."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from .front import Front
from .goals import Bounded
from .preference import best_finite, scores, scores_met, shortlist
from .verified import Verification

if TYPE_CHECKING:
    from .loop import LoopSettings


@dataclass(frozen=True)
class Choice:
    """The design :func:`decide` chose, and what the choice rested on.

    ``index``: its front row (None: a design of ``data`` was chosen, row ``data_index``); ``x`` (d,)
    the design; ``shortlist`` the front rows simulated, best predicted first, with their outputs
    ``simulated`` (c, m) (NaN rows failed); ``pick`` the position of the shortlist's best simulated
    row; ``score_predicted`` / ``score_simulated`` (c,) (NaN where failed or a constraint broken);
    ``score`` the chosen design's simulated score (NaN if failed); ``ranking`` every simulated
    candidate meeting the constraints, best score first, as ("shortlist", k, score) or ("data", i,
    score): the order the decision's verification tries them in."""

    index: int | None
    data_index: int | None
    x: np.ndarray
    shortlist: np.ndarray
    simulated: np.ndarray
    pick: int
    score_predicted: np.ndarray
    score_simulated: np.ndarray
    score: float
    ranking: tuple[tuple[str, int, float], ...] = ()


def decide(
    front: Front, limits: np.ndarray, s: LoopSettings, evaluate, data=None, constraints: Bounded = Bounded()
) -> Choice:
    """Choose the design from ``front`` by the configured preference and simulate it.

    The ``s.decision_confirm`` best rows by predicted metrics are simulated (``evaluate(X) -> (c, m)``,
    the objectives then the constrained outputs, NaN rows where a simulation failed) and the best
    simulated one meeting ``constraints`` is chosen, scored on the predicted front's scale; with 1
    (the paper) that is the best predicted row. When every simulation fails (or breaks a constraint)
    the best predicted row is kept. With ``s.decision_include_simulated`` the designs already simulated,
    ``data`` = (X (n, d), Y (n, m)), compete on their simulated metrics too and one of them is chosen
    when it scores strictly better than the shortlist's best.
    """
    w = np.asarray(s.decision_weights)
    idx = shortlist(front.F, limits, s.decision_method, w, s.decision_confirm)
    Y = np.asarray(evaluate(front.X[idx]), float).reshape(len(idx), -1)
    score_sim = scores_met(Y, limits, s.decision_method, w, front.F, constraints)
    j = best_finite(score_sim)
    j = 0 if j is None else j
    out = Choice(
        index=int(idx[j]),
        data_index=None,
        x=front.X[idx[j]],
        shortlist=idx,
        simulated=Y,
        pick=j,
        score_predicted=scores(front.F[idx], limits, s.decision_method, w, front.F),
        score_simulated=score_sim,
        score=float(score_sim[j]),
    )
    ranked = [(float(score_sim[k]), 0, int(k)) for k in range(len(idx)) if np.isfinite(score_sim[k])]
    if s.decision_include_simulated and data is not None and len(data[0]):
        score_data = scores_met(data[1], limits, s.decision_method, w, front.F, constraints)
        i = best_finite(score_data)
        if i is not None and not score_data[i] >= out.score:  # strictly better, or the shortlist failed (NaN)
            out = replace(out, index=None, data_index=i, x=np.asarray(data[0], float)[i], score=float(score_data[i]))
        ranked += [(float(score_data[i]), 1, int(i)) for i in np.flatnonzero(np.isfinite(score_data))]
    ranked.sort()  # by score; a tie goes to the shortlist, as the choice above does
    return replace(out, ranking=tuple(("shortlist" if src == 0 else "data", k, score) for score, src, k in ranked))


def alternative(choice: Choice, front: Front, data, entry: tuple[str, int, float]) -> Choice:
    """``choice`` (:func:`decide`'s) with the design of its ``ranking`` entry chosen instead:
    ("shortlist", k, score) the k-th shortlisted front row, ("data", i, score) the i-th design of ``data``."""
    src, k, score = entry
    if src == "shortlist":
        j = int(choice.shortlist[k])
        return replace(choice, index=j, data_index=None, x=front.X[j], pick=k, score=score)
    return replace(choice, index=None, data_index=k, x=np.asarray(data[0], float)[k], score=score)


@dataclass(frozen=True)
class Candidate:
    """A shortlisted front design (optimiser.decision.confirm) and how it scored."""

    front_index: int
    simulation_id: int
    status: str
    score_predicted: float
    score_simulated: float | None  # None: its simulation failed


@dataclass(frozen=True)
class Decision:
    cycle: int  # the loop cycle whose front the design was chosen from
    design: dict[str, float]  # design units
    predicted: dict[str, float]  # the final surrogate's prediction, per metric
    simulated: dict[str, float] | None  # None: the chosen design's simulation failed
    status: str
    simulation_id: int
    from_front: bool  # False: a design simulated before (optimiser.decision.include_simulated) won
    origin: str  # the chosen simulation's origin in the run store (chosen, candidate, lhs, infill, benchmark)
    method: str  # optimiser.decision.method
    confirm: int
    score_simulated: float | None
    front_path: str | None  # the front chosen from, relative to the run directory
    raw_front_path: str | None  # the cycle's NSGA-III front, before a final polish
    n_polished: int | None  # points the final polish moved (None: not polished)
    shortlist: tuple[Candidate, ...] = ()
    verification: Verification | None = None  # robust studies: the paired comparison on unseen track
    recommended: bool | None = None  # True: meets every constraint on every unseen seed; False: nothing verified
    # did (this design is then the decision's first, not recommended); None: not verified
    tried: tuple[dict, ...] = ()  # designs verified before this one and dropped: design, verdict, why

    @classmethod
    def assemble(
        cls,
        choice,
        front,
        rows: list[dict],
        data_rows: list[dict],
        *,
        metric_names: list[str],
        as_design,
        predict,
        cycle: int,
        method: str,
        confirm: int,
        front_path: str | None,
        raw_front_path: str | None,
    ) -> Decision:
        """From ``choice`` (:class:`Choice`, :func:`decide`'s), the ``front`` it chose from, the store
        rows of the shortlist's simulations (``rows``, in shortlist order) and of the simulations before
        (``data_rows``, the rows of decide's ``data``). ``as_design(x)`` -> {name: value};
        ``predict(X)`` -> (mean, std) of the final surrogate."""
        from_front = choice.data_index is None
        row = rows[choice.pick] if from_front else data_rows[choice.data_index]
        if from_front and len(metric_names) == front.F.shape[1]:
            predicted = front.F[choice.index]
        else:  # a design simulated before, or outputs beyond the front's objectives
            predicted = predict(np.asarray(choice.x, float)[None, :])[0][0]
        score = choice.score
        return cls(
            cycle=int(cycle),
            design=as_design(choice.x),
            predicted=dict(zip(metric_names, np.asarray(predicted, float).tolist(), strict=True)),
            simulated=row["metrics"],
            status=row["status"],
            simulation_id=int(row["id"]),
            from_front=from_front,
            origin=row["origin"],
            method=method,
            confirm=int(confirm),
            score_simulated=float(score) if np.isfinite(score) else None,
            front_path=front_path,
            raw_front_path=raw_front_path,
            n_polished=front.n_polished,
            shortlist=tuple(
                Candidate(
                    front_index=int(j),
                    simulation_id=int(r["id"]),
                    status=r["status"],
                    score_predicted=float(sp),
                    score_simulated=float(ss) if np.isfinite(ss) else None,
                )
                for j, r, sp, ss in zip(
                    choice.shortlist, rows, choice.score_predicted, choice.score_simulated, strict=True
                )
            ),
        )

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> Decision:
        fields = {f.name for f in dataclasses.fields(cls)}
        missing = sorted(fields - set(d) - {"shortlist", "verification", "recommended", "tried"})
        if missing:
            raise ValueError(f"stored decision lacks {missing}: it was written by an older version; re-run optimise")
        kw = {k: v for k, v in d.items() if k in fields}
        kw["shortlist"] = tuple(Candidate(**c) for c in d.get("shortlist") or ())
        kw["tried"] = tuple(d.get("tried") or ())
        kw["verification"] = Verification.from_dict(d["verification"]) if d.get("verification") else None
        return cls(**kw)
