"""The study's decision as one typed record: which design was chosen, from where, why, and how it
simulated. Assembled here from :func:`optimise.loop.decide`'s choice and the simulations it used;
stored as JSON (:meth:`Decision.to_dict`) and rendered as it is by the report."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .verified import Verification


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
        """From ``choice`` (:class:`optimise.loop.Choice`, :func:`optimise.loop.decide`'s), the ``front``
        it chose from, the store rows of the shortlist's simulations (``rows``, in shortlist order) and
        of the simulations before (``data_rows``, the rows of decide's ``data``). ``as_design(x)`` ->
        {name: value};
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

    def with_verification(self, verification: Verification) -> Decision:
        return dataclasses.replace(self, verification=verification)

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
