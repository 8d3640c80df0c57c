"""Reading an experiment config: file includes, ``--set`` overrides, load cases, validation.

An experiment YAML names its vehicle, track and load-case files (paths relative to the
experiment file); they are read in place of the path. Every error names the file, the
dotted path inside it, the value, and what is allowed, before any work starts. The schema
the files are validated against is :mod:`pipeline.study.schema`.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from optimise.goals import GoalError, parse_constraint
from pipeline.errors import ConfigError
from pipeline.study.schema import INCLUDES, Experiment, Loaded
from sampling.designspace import BenchmarkMismatch, DesignError
from sampling.plan import PlanError
from sampling.realisations import CaseAggregate
from sim.errors import InputError
from sim.metrics import ALL_KEYS, METRIC_KEYS
from sim.params import (
    Scenario,
)


def _read_yaml(path: Path) -> dict:
    if not path.is_file():
        raise ConfigError(f"{path}: file not found")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML: {exc}") from exc
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping at the top level, got {type(data).__name__}")
    return data


AERO_COLUMNS = ("yaw_deg", "side", "lift", "roll", "pitch", "yaw")


def _read_aero_table(wind: Any, where: Path) -> None:
    """A wind's ``aero: {table: file.csv, …}``: the coefficients read from a CSV (columns yaw_deg,
    side, lift, roll, pitch, yaw; e.g. a wind-tunnel test's), its path relative to ``where``, into
    the lists the schema takes; the file's name goes into the source."""
    aero = wind.get("aero") if isinstance(wind, dict) else None
    if not isinstance(aero, dict) or "table" not in aero:
        return
    path = (where / str(aero.pop("table"))).resolve()
    if not path.is_file():
        raise ConfigError(f"wind.aero.table: {path}: file not found")
    import pandas as pd

    try:
        df = pd.read_csv(path, comment="#")
    except Exception as exc:  # noqa: BLE001 - any reason the CSV cannot be read
        raise ConfigError(f"wind.aero.table: {path}: not a readable CSV ({exc})") from None
    missing = [c for c in AERO_COLUMNS if c not in df.columns]
    if missing:
        raise ConfigError(f"wind.aero.table: {path}: columns {missing} missing; give {list(AERO_COLUMNS)}")
    for c in AERO_COLUMNS:
        if not pd.api.types.is_numeric_dtype(df[c]) or df[c].isna().any():
            raise ConfigError(f"wind.aero.table: {path}: column {c!r} must hold a number in every row")
    for c in AERO_COLUMNS[1:]:
        if c in aero:
            raise ConfigError(f"wind.aero: {c} given both inline and in the table {path}; give one")
        aero[c] = [float(x) for x in df[c]]
    aero["yaw_angle"] = [f"{float(x)!r} deg" for x in df["yaw_deg"]]
    aero.setdefault("source", f"coefficients read from {path.name}")


def parse_override(text: str) -> tuple[list[str], Any]:
    """``'a.b.c=value'`` -> (['a','b','c'], YAML-parsed value)."""
    if "=" not in text:
        raise ConfigError(f"--set {text!r}: expected dotted.path=value")
    key, _, raw = text.partition("=")
    path = [p for p in key.strip().split(".") if p]
    if not path:
        raise ConfigError(f"--set {text!r}: empty path")
    try:
        value = yaml.safe_load(raw) if raw.strip() else ""
    except yaml.YAMLError as exc:
        raise ConfigError(f"--set {text!r}: value is not valid YAML ({exc})") from exc
    return path, value


def _apply_override(data: dict, path: list[str], value: Any, text: str) -> None:
    """Set ``data[path] = value``, creating sections the file leaves at their defaults; a wrong
    name is then reported by the schema as an unknown key, with its dotted path. A number indexes
    a list (``scenario.train.cars.1.motored=false``: the second car)."""
    node: Any = data
    for i, p in enumerate(path):
        last = i == len(path) - 1
        where = ".".join(path[:i]) or "the config"
        if isinstance(node, list):
            if not p.isdigit() or int(p) >= len(node):
                raise ConfigError(
                    f"--set {text!r}: {where!r} is a list of {len(node)}; index it with 0..{len(node) - 1}"
                )
            if last:
                node[int(p)] = value
            else:
                node = node[int(p)]
        elif isinstance(node, dict):
            if last:
                node[p] = value
            else:
                node = node.setdefault(p, {})
        else:
            raise ConfigError(f"--set {text!r}: {where!r} is a value, not a section")


def _deep_merge(base: dict, top: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in top.items():
        out[k] = _deep_merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else copy.deepcopy(v)
    return out


def _read_experiment(path: Path, seen: tuple[Path, ...] = ()) -> dict:
    """An experiment file with ``extends: other.yaml`` merged over the file it names (sections
    merge key by key; lists and values replace). Included vehicle/track/wind/train paths of the
    extended file are made absolute, so they keep pointing where that file meant; a mapping given
    for one of them changes that included file key by key (it becomes ``{extends: file, …}``)."""
    if path in seen:
        raise ConfigError(f"{path}: extends itself through {' -> '.join(str(p) for p in seen)}")
    raw = _read_yaml(path)
    base = raw.pop("extends", None)
    if base is None:
        return raw
    if not isinstance(base, str):
        raise ConfigError(f"{path}: extends: expected a file name, got {base!r}")
    base_path = (path.parent / base).resolve()
    if not base_path.is_file():
        raise ConfigError(f"{path}: extends: {base_path} does not exist")
    base_data = _read_experiment(base_path, (*seen, path))
    for sec, key in INCLUDES:
        node = base_data.get(sec)
        if isinstance(node, dict) and isinstance(node.get(key), str):
            node[key] = str((base_path.parent / node[key]).resolve())
            top = raw.get(sec)
            if isinstance(top, dict) and isinstance(top.get(key), dict) and "extends" not in top[key]:
                top[key] = {"extends": node[key], **top[key]}
        elif isinstance(node, dict) and isinstance(node.get(key), dict) and isinstance(node[key].get("extends"), str):
            node[key]["extends"] = str((base_path.parent / node[key]["extends"]).resolve())
    return _deep_merge(base_data, raw)


def _expand(path: Path, raw: dict, parsed: list) -> tuple[dict, dict]:
    """Apply overrides and read the included vehicle/track/wind files: (data, include sources)."""
    sources: dict[tuple[str, ...], Path] = {}
    data = copy.deepcopy(raw)
    for (p, v), text in parsed:  # replacing an included file: before the includes are read
        if tuple(p) in INCLUDES:
            _apply_override(data, p, v, text)
    for key_path in INCLUDES:
        sec = data.get(key_path[0])
        got = _include(sec.get(key_path[1]), path.parent, ".".join(key_path)) if isinstance(sec, dict) else None
        if got is not None:
            inc, sub = got
            if key_path == ("scenario", "wind"):
                _read_aero_table(sub, inc.parent)
            if "base_dir" in INCLUDES[key_path].model_fields:
                sub["base_dir"] = str(inc.parent)
            if key_path == ("scenario", "train"):
                _expand_train_cars(sub, inc)
            sec[key_path[1]] = sub
            sources[key_path] = inc
        elif isinstance(sec, dict) and isinstance(sec.get(key_path[1]), dict):
            if key_path == ("scenario", "wind"):
                _read_aero_table(sec[key_path[1]], path.parent)
            if "base_dir" in INCLUDES[key_path].model_fields:
                sec[key_path[1]].setdefault("base_dir", str(path.parent))
    for (p, v), text in parsed:
        if tuple(p) not in INCLUDES:
            _apply_override(data, p, v, text)
    return data, sources


def _include(node: Any, where_dir: Path, field: str) -> tuple[Path, dict] | None:
    """An included section: a file name, or ``{extends: file.yaml, …changes}`` (the file with the
    changes merged over it key by key), relative to ``where_dir``, read as that file (its relative
    paths, and any the changes give, relative to the file's folder): (the file, its data); None for
    an inline mapping."""
    if isinstance(node, str):
        inc = (where_dir / node).resolve()
        return inc, _read_yaml(inc)
    if not isinstance(node, dict) or "extends" not in node:
        return None
    base = node["extends"]
    if not isinstance(base, str):
        raise ConfigError(f"{field}.extends: expected a file name, got {base!r}")
    inc = (where_dir / base).resolve()
    if not inc.is_file():
        raise ConfigError(f"{field}.extends: {inc} does not exist")
    return inc, _deep_merge(_read_yaml(inc), {k: v for k, v in node.items() if k != "extends"})


def _expand_train_cars(train: Any, path: Path) -> None:
    """Read each car's wind and vehicle files (paths relative to the train file ``path``; a wind
    mapping with ``extends: file.yaml`` changes that file) into the train."""
    cars = train.get("cars") if isinstance(train, dict) else None
    for i, car in enumerate(cars if isinstance(cars, list) else []):
        if not isinstance(car, dict):
            continue
        wind = _include(car.get("wind"), path.parent, f"train.cars[{i}].wind")
        if wind is not None:
            inc, car["wind"] = wind
            _read_aero_table(car["wind"], inc.parent)
        elif isinstance(car.get("wind"), dict):
            _read_aero_table(car["wind"], path.parent)
        if isinstance(car.get("vehicle"), str):
            inc, vehicle = _include(car["vehicle"], path.parent, f"train.cars[{i}].vehicle")
            car["vehicle"] = {**vehicle, "base_dir": str(inc.parent)}


CASE_KEYS = ("name", "set", "safety", "realisations", "aggregate", "race")
RACE = ("every", "promoted")  # a load case's place in a race: on every design, or on the promoted ones only


def _case_overrides(i: int, case: Any) -> tuple[str, list]:
    """A load case ``{name, set: {scenario.dotted.path: value}, safety, realisations, aggregate, race}``
    as parsed overrides."""
    where = f"load_cases[{i}]"
    if not isinstance(case, dict) or set(case) - set(CASE_KEYS) or not isinstance(case.get("name"), str):
        raise ConfigError(
            f"{where}: expected {{name: text, set: {{scenario.dotted.path: value, …}}, safety: true|false, "
            f"realisations: n, aggregate: max | 'quantile 0.9' | …, race: every | promoted}} (keys {list(CASE_KEYS)}), "
            f"got {case!r}"
        )
    if "." in case["name"]:
        raise ConfigError(
            f"{where}: name {case['name']!r}: a case name may not contain '.' (it names '<case>.<metric>')"
        )
    if not isinstance(case.get("safety", True), bool):
        raise ConfigError(f"{where} ({case['name']}): safety = {case['safety']!r}: expected true or false")
    race = case.get("race", "every")
    if race not in RACE:
        raise ConfigError(f"{where} ({case['name']}): race = {race!r}: expected one of {list(RACE)}")
    if race == "promoted" and case.get("safety", True):
        raise ConfigError(
            f"{where} ({case['name']}): race = 'promoted' with safety: true: only a case of another discipline "
            "(safety: false) may skip a race's first rung; every design is ranked on the safety cases"
        )
    n = case.get("realisations")
    if n is not None and (not isinstance(n, int) or isinstance(n, bool) or n < 1):
        raise ConfigError(f"{where} ({case['name']}): realisations = {n!r}: expected a whole number >= 1")
    sets = case.get("set") or {}
    if not isinstance(sets, dict):
        raise ConfigError(f"{where} ({case['name']}): set: expected a mapping of dotted paths to values")
    parsed = []
    for key, value in sets.items():
        path = [p for p in str(key).split(".") if p]
        if len(path) < 2 or path[0] != "scenario":
            raise ConfigError(
                f"{where} ({case['name']}): {key!r}: a load case changes the scenario only; "
                "paths start with 'scenario.' (e.g. scenario.speed, scenario.track, scenario.wind.history.kind)"
            )
        parsed.append(((path, value), f"{where}.set.{key}"))
    return case["name"], parsed


RENAMED = {
    ("robust", "alpha"): "robust.level (the quantile and cvar level; alpha names the yaw-damper factor)",
}


def _refuse_renamed(data: dict, path: Path) -> None:
    """A key that has been renamed is refused with the name it now has."""
    for keys, now in RENAMED.items():
        node = data
        for k in keys[:-1]:
            node = node.get(k) if isinstance(node, dict) else None
        if isinstance(node, dict) and keys[-1] in node:
            raise ConfigError(f"{path}: {'.'.join(keys)} = {node[keys[-1]]!r}: renamed, write {now}")


def load(path: str | Path, overrides: list[str] | tuple[str, ...] = (), *, assumed=()) -> Loaded:
    """Read, expand, override and validate an experiment config (and its load cases). ``assumed``:
    further changes [(dotted path as a list, value, label)] after the overrides, below each load
    case's own (an assumption set's, pipeline/study/assumptions.py)."""
    path = Path(path).resolve()
    raw = _read_experiment(path)
    cases_raw = raw.pop("load_cases", None)
    given = [(parse_override(text), text) for text in overrides]
    changes = [((p, v), label) for p, v, label in assumed]
    data, sources = _expand(path, raw, given + changes)
    _refuse_renamed(data, path)
    try:
        exp = Experiment.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(_format(exc, path, sources)) from None
    try:
        exp.build_scenario()
    except ValidationError as exc:
        raise ConfigError(_format(exc, path, {})) from None
    _check_design_space(exp, path, sources.get(("scenario", "vehicle")))
    if cases_raw is None:
        _check_conicity(exp.build_scenario(), path, "")
    resolved = copy.deepcopy(data)
    cases: list[tuple[str, Scenario]] = []
    if cases_raw is not None:
        resolved["load_cases"] = copy.deepcopy(cases_raw)  # as given; the model hashes cover the files they name
        cases = _load_cases(path, raw, cases_raw, given, changes)
    own = [c["name"] for c in cases_raw or () if not c.get("safety", True)]
    case_seeds = [(c["name"], c["realisations"]) for c in cases_raw or () if c.get("realisations") is not None]
    case_aggs = _case_aggregates(cases_raw or (), exp, path)
    promoted = [c["name"] for c in cases_raw or () if c.get("race", "every") == "promoted"]
    loaded = Loaded(experiment=exp, path=path, resolved=resolved, cases=cases, own=own, case_seeds=case_seeds,
                    case_aggregates=case_aggs, promoted=promoted, overrides=list(overrides),
                    sources={".".join(k): str(v) for k, v in sources.items()})  # fmt: skip
    _check_loaded(loaded, path)
    return loaded


def _load_cases(path: Path, raw: dict, cases_raw, given: list, changes: list) -> list[tuple[str, Scenario]]:
    """Each load case's scenario: the experiment with the overrides, the assumptions that act on
    it (a case without wind takes no wind assumption) and the case's own changes last."""
    if not isinstance(cases_raw, list) or not cases_raw:
        raise ConfigError(f"{path}: load_cases: expected a non-empty list of {{name, set}}, got {cases_raw!r}")
    names, cases = set(), []
    for i, case in enumerate(cases_raw):
        name, case_parsed = _case_overrides(i, case)
        if name in names:
            raise ConfigError(f"{path}: load_cases[{i}]: name {name!r} used twice")
        names.add(name)
        calm = any(p == ["scenario", "wind", "scale"] and v == 0 for (p, v), _ in case_parsed)
        acting = [c for c in changes if not (calm and c[0][0][:2] == ["scenario", "wind"])]  # no wind: none acts
        case_data, case_sources = _expand(path, raw, [*given, *acting, *case_parsed])
        _refuse_renamed(case_data, path)
        try:
            case_exp = Experiment.model_validate(case_data)
            sc = case_exp.build_scenario()
        except ValidationError as exc:
            raise ConfigError(f"load case {name!r}: " + _format(exc, path, case_sources)) from None
        _check_design_space(case_exp, path, case_sources.get(("scenario", "vehicle")))
        _check_conicity(sc, path, f"load case {name!r}: ")
        cases.append((name, sc))
    return cases


def _check_loaded(loaded: Loaded, path: Path) -> None:
    """The checks across sections: the plan, the constraints, racing against the surrogate kind,
    the screening fidelity."""
    try:
        loaded.plan()
    except PlanError as exc:
        raise ConfigError(f"{path}: load_cases / robust.track_seeds: {exc}") from None
    _check_constraints(loaded, path)
    rob = loaded.experiment.robust
    if loaded.promoted and (rob is None or not (rob.sample_rungs or rob.infill_rungs)):
        i = [n for n, _ in loaded.scenarios].index(loaded.promoted[0])
        raise ConfigError(
            f"{path}: load_cases[{i}] ({loaded.promoted[0]}): race = 'promoted': the study races no designs (give "
            "robust.rungs, robust.initial_seeds or robust.infill_rungs); without a race every design runs every case"
        )
    if rob is not None and (rob.sample_rungs or rob.infill_rungs) and loaded.experiment.surrogate.kind == "gp":
        field = "robust.initial_seeds" if rob.initial_seeds else "robust.rungs" if rob.rungs else "robust.infill_rungs"
        raise ConfigError(
            f"{path}: {field} with surrogate.kind gp: the designs' targets then stand on unequal realisations, "
            "which only the networks' weighted loss takes (paper_mlp, ensemble)"
        )
    if rob is not None and rob.screening_fidelity is not None:
        try:
            loaded.plan().at(rob.screening_fidelity)
        except InputError as exc:
            raise ConfigError(f"{path}: robust.{exc}") from None


def _check_constraints(loaded: Loaded, path: Path) -> None:
    """Every constraint names a metric a load case produces, in a form optimise.goals can read."""
    names = [n for n, _ in loaded.scenarios]
    for metric, text in loaded.experiment.constraints.items():
        where = f"{path}: constraints.{metric}"
        try:
            c = parse_constraint(metric, text)
        except GoalError as exc:
            raise ConfigError(f"{where}: {exc}") from None
        case, _, key = metric.rpartition(".")
        if case and (len(names) < 2 or case not in names):
            allowed = names if len(names) > 1 else "none: with one load case name the metric alone"
            raise ConfigError(f"{where}: {case!r} is not a load case; the cases are {allowed}")
        if not case and loaded.own:
            raise ConfigError(
                f"{where}: name the case the metric is measured in ('<case>.{key}', cases {names}): with cases of "
                "other disciplines the unnamed metric is the worst over the safety cases only"
            )
        if key not in ALL_KEYS:
            raise ConfigError(f"{where}: {key!r} is not a metric the model produces; allowed {list(ALL_KEYS)}")
        if c.reference == "limit" and key not in METRIC_KEYS:
            raise ConfigError(
                f"{where}: 'limit' refers to a safety limit; {key!r} has none (allowed with {list(METRIC_KEYS)})"
            )


def _case_aggregates(cases_raw, exp: Experiment, path: Path) -> list[tuple[str, CaseAggregate]]:
    """Each load case's own ``aggregate`` over its realisations, refused where the case has too few
    realisations to estimate it or the study has none to aggregate over."""
    out = []
    for i, c in enumerate(cases_raw):
        if c.get("aggregate") is None:
            continue
        where = f"{path}: load_cases[{i}] ({c['name']}): aggregate"
        try:
            how = CaseAggregate.parse(c["aggregate"])
        except InputError as exc:
            raise ConfigError(f"{where}: {exc}") from None
        if exp.robust is None:
            raise ConfigError(f"{where} {how.text!r}: the study has one realisation (no robust section) to aggregate")
        n = c.get("realisations") or len(exp.robust.track_seeds)
        if n < how.minimum_realisations():
            raise ConfigError(
                f"{where} {how.text!r} on {n} realisation(s): the {how.aggregate} needs at least "
                f"{how.minimum_realisations()}; give realisations: {how.minimum_realisations()} or more (with as "
                "many robust.track_seeds), or aggregate: max"
            )
        out.append((c["name"], how))
    return out


def _check_conicity(sc: Scenario, path: Path, where: str) -> None:
    """A track's stated conicity against its contact geometry (sim.model.check_conicity_claim)."""
    if sc.track.conicity_claim is None:
        return
    from sim.model import check_conicity_claim

    try:
        check_conicity_claim(sc)
    except InputError as exc:
        raise ConfigError(f"{path}: {where}scenario.track.{exc}") from None


def _check_design_space(exp: Experiment, path: Path, vehicle_file: Path | None) -> None:
    """The design space against the model it designs (the design space checks, DesignSpace.check_model)."""
    try:
        exp.design_space_obj().check_model(exp.scenario)
    except BenchmarkMismatch as exc:
        where = vehicle_file or f"{path} (scenario.vehicle)"
        raise ConfigError(
            f"{path}: {exc} ({where}, {exp.scenario.vehicle.name!r})\nset design_space.<name>.benchmark to the "
            "vehicle's values (--set design_space.alpha.benchmark=…), give the vehicle these values, or --set "
            "'design_space={}' to simulate the vehicle as it is"
        ) from None
    except DesignError as exc:
        raise ConfigError(f"{path}: {exc}") from None


def _format(exc: ValidationError, path: Path, sources: dict[tuple[str, ...], Path]) -> str:
    lines = []
    for err in exc.errors():
        loc = tuple(str(p) for p in err["loc"])
        file, inner = path, loc
        for prefix, src in sources.items():
            if loc[: len(prefix)] == prefix:
                file, inner = src, loc[len(prefix) :]
        dotted = ".".join(inner) or "(top level)"
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            msg = "unknown key (check the spelling; see the config reference in README)"
        elif err["type"] == "missing":
            msg = "required field is missing"
        value = err.get("input")
        shown = "" if err["type"] == "missing" or isinstance(value, dict) else f" = {value!r}"
        lines.append(f"{file}: {dotted}{shown}: {msg}")
    return "invalid configuration:\n  " + "\n  ".join(lines)
