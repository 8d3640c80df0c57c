"""The optimise stage: the loop over the run store, the decision, its verification on unseen realisations,
and the verification of any design against the benchmark."""

from __future__ import annotations

import dataclasses
import time

from optimise.decision import Choice, Decision, alternative, decide
from optimise.goals import Bounded
from optimise.loop import LoopSettings, Simulated, decision_front, run_loop
from optimise.verified import first_verified
from pipeline.errors import StageError
from pipeline.study.histories import simulate_histories
from pipeline.study.records import metric_array, on_every_realisation, save_front_file, successful_rows, training_data
from pipeline.study.robust import verify
from pipeline.study.sample import race, simulate_designs
from pipeline.study.sensitivity import stage_sensitivity
from pipeline.study.study import Study
from pipeline.study.train import StoreRecorder, trainer


def loop_settings(study: Study) -> LoopSettings:
    """The loop's settings from the config: every LoopSettings field is the optimiser option of the
    same name (``decision_x`` is ``decision.x``), so an option is declared in the config schema and
    in LoopSettings and copied here by name, never by hand."""
    o = study.exp.optimiser
    kw = {}
    for f in dataclasses.fields(LoopSettings):
        src, name = (o.decision, f.name.removeprefix("decision_")) if f.name.startswith("decision_") else (o, f.name)
        if not hasattr(src, name):
            raise AttributeError(f"LoopSettings.{f.name} has no optimiser option to come from")
        value = getattr(src, name)
        kw[f.name] = tuple(value) if isinstance(value, list) else value
    return LoopSettings(**kw)


def stage_optimise(study: Study, executor, log=print) -> dict:
    """Run (or resume) the loop, then choose, simulate, verify and store the preferred design."""
    t0 = time.perf_counter()
    X, _ = training_data(study)
    if len(X) < 4:
        raise StageError(f"only {len(X)} successful simulations in the store; run 'crosswind sample' first")

    rungs = study.robust.infill_rungs if study.robust is not None else None
    bounded = study.bounded()

    def evaluator(Xk, *, origin, cycle):
        if origin == "infill" and rungs:  # raced: the criterion sees the designs on every realisation
            ids, full, _ = race(study, Xk, origin, cycle, executor, rungs, bounded)
        else:
            ids, full = simulate_designs(study, Xk, origin, cycle, executor), None
        if origin == "infill":  # which simulation answers which front row: the report's parity plot
            study.store.upsert_cycle(cycle, infill_sim_ids=ids)
        Y = metric_array(study.store.by_ids(ids), study.outputs)
        return Y if full is None else Simulated(Y, full)

    s = loop_settings(study)
    if len(bounded):
        log(
            "constraints: "
            + "; ".join(f"{n} (bound {b:.4g})" for n, b in zip(bounded.names, bounded.bounds, strict=True))
        )
    rec = StoreRecorder(study, log)
    out = run_loop(
        evaluator=evaluator,
        recorder=rec,
        train=trainer(study, executor),
        space=study.space,
        limits=study.limits,
        settings=s,
        log=log,
        constraints=bounded,
    )
    final = out.final_cycle
    chosen = None if final is None else _choose(study, rec, final, executor, log, s, bounded)
    study.store.set_meta("loop", {**out.to_dict(), "wall_time_s": time.perf_counter() - t0})
    stage_sensitivity(study)
    simulate_histories(study, chosen.design if chosen else None, executor, log=log)
    return {**out.to_dict(), "chosen": chosen.to_dict() if chosen else None}


def _choose(
    study: Study, rec: StoreRecorder, final: int, executor, log, s: LoopSettings, bounded: Bounded
) -> Decision | None:
    """The decision on the final cycle's front (polished first when configured) with the loop's
    settings and constraints: the shortlist simulated, the design chosen and stored, then verified
    on unseen track (robust studies)."""
    final_rec = rec.get_cycle(final) or {}
    done = successful_rows(study)  # every simulation the loop has made, in order
    model = rec.load_surrogate(final)  # the final cycle's surrogate: the polish and the predictions
    front, front_path = _final_front(study, model, rec, final, final_rec, done, s, bounded, log)
    if front is None or not len(front):
        return None
    origin = "chosen" if s.decision_confirm == 1 else "candidate"
    rows = []

    def simulate_shortlist(Xc):
        rows.extend(study.store.by_ids(simulate_designs(study, Xc, origin, final, executor)))
        return metric_array(rows, study.outputs)

    full = [r for r in done if on_every_realisation(study, r)]
    data = training_data(study, full)
    choice = decide(front, study.limits, s, simulate_shortlist, data, bounded)

    def assemble(c: Choice) -> Decision:
        return Decision.assemble(
            c,
            front,
            rows,
            full,
            metric_names=study.outputs,
            as_design=study.space.as_dict,
            predict=model.predict,
            cycle=final,
            method=s.decision_method,
            confirm=s.decision_confirm,
            front_path=front_path,
            raw_front_path=final_rec.get("front_path"),
        )

    chosen = assemble(choice)
    study.store.set_meta("chosen", chosen.to_dict())
    if study.robust is not None and study.robust.verify_seeds:
        others = [assemble(alternative(choice, front, data, e)) for e in choice.ranking[1:]]
        bench = study.space.as_dict(study.space.benchmark())
        log(f"verifying against the benchmark on {len(study.robust.verify_seeds)} unseen realisations")
        chosen = first_verified(
            [chosen, *others],
            lambda design: verify(study, {"chosen": design, "benchmark": bench}, executor, bounded=bounded),
            study.exp.optimiser.decision.verify_budget,
            log,
        )
        study.store.set_meta("chosen", chosen.to_dict())
    return chosen


def _final_front(study: Study, model, rec: StoreRecorder, final: int, final_rec: dict, done: list, s: LoopSettings,
                 bounded: Bounded, log):  # fmt: skip
    """The final cycle's front and its file, polished on the final surrogate ``model`` first with
    ``optimiser.polish: final``."""
    front = rec.load_front(final)
    front_path = final_rec.get("front_path")
    if front is not None and len(front) and s.polish == "final":
        # the guards (distance to data, trust region, output floor) see what the final surrogate
        # was trained on, as NSGA-III did in that cycle, not the cycle's own re-simulations
        X, Y = training_data(study, done)
        n_train = final_rec.get("n_train") or len(X)
        front = decision_front(model, front, study.space, study.limits, s,
                               X[:n_train], Y[:n_train], bounded)  # fmt: skip
        log(f"polished the final front: {front.n_polished} of {len(front)} points moved")
        polished_path = study.store.subdir("fronts") / f"front_cycle{final:03d}_polished.npz"
        front_path = save_front_file(polished_path, front, study)
    return front, front_path


def stage_verify(study: Study, design: dict[str, float], executor) -> dict:
    """A design (design units) against the benchmark on the study's unseen realisations, every
    load case on every one (pipeline/robust.verify), e.g. another study's choice judged on this
    study's disciplines. The benchmark is simulated on the training realisations first when the run
    has not (the constraints' benchmark-relative bounds come from it)."""
    if study.robust is None or not study.robust.verify_seeds:
        raise StageError("verify needs robust.verify_seeds in the config: the unseen realisations to verify on")
    study.space.check(study.space.vector(design))
    simulate_designs(study, study.space.benchmark()[None, :], "benchmark", None, executor)
    bench = study.space.as_dict(study.space.benchmark())
    ver = verify(study, {"chosen": design, "benchmark": bench}, executor, bounded=study.bounded())
    return {"design": design, **ver.to_dict()}
