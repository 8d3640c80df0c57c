"""The study's surrogate: its settings, training with cross-validated quality, and the loop's persistence."""

from __future__ import annotations

from functools import partial
from pathlib import Path

from pipeline.errors import StageError
from pipeline.study.records import design_key, load_front_file, save_front_file, training_data, training_weights
from pipeline.study.study import Study
from sampling.executors import JobFailed, gather
from surrogate import model as surrogates
from surrogate.model import ModelMismatchError, Settings, Surrogate, SurrogateFitError
from surrogate.quality import serially, validated_fit


def surrogate_settings(study: Study) -> Settings:
    return study.exp.surrogate.settings()


def surrogate_factory(study: Study) -> partial:
    """A picklable ``() -> Surrogate`` (unfitted) for the study's settings, space and outputs."""
    sp = study.space
    return partial(surrogates.create, surrogate_settings(study), sp.names, study.outputs, sp.cube)


def make_surrogate(study: Study) -> Surrogate:
    return surrogate_factory(study)()


def trainer(study: Study, executor=None):
    """The loop's ``train(X, Y, w) -> (surrogate, CV quality)``: the fit on all the data and the k
    folds' fits are independent, so they run together on ``executor`` (the simulations' pool, idle
    while the surrogate trains), or here one after another without one. Each fit is seeded and
    single-threaded, so where it runs does not change it."""
    sp = study.exp.surrogate
    run = serially if executor is None else partial(_on, executor)

    def train(X, Y, w=None):
        model, q = validated_fit(surrogate_factory(study), X, Y, folds=sp.cv_folds, seed=sp.seed, weights=w, run=run)
        q.pop("predictions")
        return model, q

    return train


def _on(executor, jobs) -> list:
    try:
        return gather(executor, jobs)
    except JobFailed as exc:  # the loop stops on a fit that failed, with its reason
        raise SurrogateFitError(str(exc)) from exc


def load_surrogate(study: Study, path: Path) -> Surrogate:
    """A surrogate stored by this study, checked against its design space."""
    sp = study.space
    return surrogates.load(path, names_in=sp.names, cube=sp.cube)


def stage_train(study: Study, cycle: int | None = None) -> dict:
    """Train the surrogate on every successful simulation and report its CV quality."""
    X, Y = training_data(study)
    if len(X) < 4:
        raise StageError(f"only {len(X)} successful simulations in the store; run 'crosswind sample' first")
    cycle = cycle if cycle is not None else len(study.store.cycles())
    w = training_weights(study)
    model, q = trainer(study)(X, Y, w)
    path = study.store.subdir("models") / f"surrogate_cycle{cycle:03d}.pt"
    path = model.save(path, extra={"config_hash": study.loaded.config_hash, "trained_by": "train"})
    study.store.upsert_cycle(cycle, n_train=len(X), surrogate_path=str(path.relative_to(study.store.root)), quality=q)
    return {"cycle": cycle, "n_train": len(X), "model": str(path), "quality": q}


class StoreRecorder:
    """The loop's persistence, over the run store."""

    def __init__(self, study: Study, log=print):
        self.study, self.log = study, log

    def training_data(self):
        return training_data(self.study)

    def training_weights(self):
        return training_weights(self.study)

    def n_simulations(self) -> int:
        """Designs simulated for the loop's budget (a design on more realisations later counts once)."""
        rows = [r for r in self.study.store.simulations() if r["origin"] in ("benchmark", "lhs", "infill")]
        return len({design_key(r) for r in rows})

    def get_cycle(self, cycle):
        for c in self.study.store.cycles():
            if c["cycle"] == cycle:
                return c
        return None

    def save_cycle(self, cycle, **fields):
        if "infill_index" in fields:
            fields["infill_ids"] = fields.pop("infill_index")
        fields.pop("n_failed", None)
        self.study.store.upsert_cycle(cycle, **fields)

    def _model_path(self, cycle) -> Path:
        return self.study.store.subdir("models") / f"loop_cycle{cycle:03d}.pt"

    def load_surrogate(self, cycle):
        rec = self.get_cycle(cycle)
        if not rec or not rec.get("surrogate_path"):
            return None
        path = self.study.store.root / rec["surrogate_path"]
        if not path.exists():
            return None
        try:
            model = load_surrogate(self.study, path)
        except ModelMismatchError as exc:  # stored by an older version: the cycle retrains it (seeded, the same data)
            self.log(f"cycle {cycle}: {exc}")
            return None
        return model if model.meta_.get("trained_by") == "loop" else None  # not one `crosswind train` stored

    def save_surrogate(self, cycle, model) -> str:
        path = model.save(
            self._model_path(cycle), extra={"config_hash": self.study.loaded.config_hash, "trained_by": "loop"}
        )
        return str(path.relative_to(self.study.store.root))

    def load_front(self, cycle):
        rec = self.get_cycle(cycle)
        if not rec or not rec.get("front_path"):
            return None
        return load_front_file(self.study.store.root / rec["front_path"])

    def save_front(self, cycle, front) -> str:
        return save_front_file(self.study.store.subdir("fronts") / f"front_cycle{cycle:03d}.npz", front, self.study)
