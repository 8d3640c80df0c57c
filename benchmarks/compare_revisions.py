"""Whether two revisions of the code behave the same, bit for bit: each config run as a small study at
both revisions (a git worktree each), then their run stores and report tables compared.

Compared per config: the config hash; every stored simulation (model hash, design, origin, status,
metrics, realisations, fidelity) and every realisation run (model hash, load case, seed, role,
status, metrics), in the order they were stored; the decision (``meta.chosen``: design, predicted,
simulated, verification); and every table the report writes (``report/*.csv``), byte for byte.
Times, dates and the provenance (versions, revision, wall times: ``reproducibility.csv``) are not
compared.

    python benchmarks/compare_revisions.py --before f87ce22 --after HEAD \\
        --configs quick.yaml quick_robust.yaml two_cases.yaml three_car_quick.yaml

Prints one line per config and comparison, and exits 1 when something differs.
"""

from __future__ import annotations

import argparse
import json
import os
import sqlite3
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# a small study: the configs' own physics, budgets cut so that both revisions run in minutes
SMALL = [
    "sampling.n_initial=8",
    "optimiser.max_cycles=1",
    "optimiser.infill_k=3",
    "optimiser.population=24",
    "optimiser.generations=10",
    "surrogate.epochs=300",
    "surrogate.ensemble_size=2",
    "surrogate.cv_folds=2",
]
TIMED = {"reproducibility.csv"}  # the run's versions and wall times: not behaviour
SIM_COLUMNS = "model_hash, design, origin, cycle, status, reason, metrics, n_realisations, fidelity"
RUN_COLUMNS = "model_hash, design, load_case, seed, role, status, reason, metrics"


def worktree(rev: str, where: Path) -> Path:
    """A detached worktree of ``rev`` under ``where``."""
    path = where / rev.replace("/", "_")
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "--force", str(path), rev], check=True,
                   capture_output=True)  # fmt: skip
    return path


def run_study(tree: Path, config: str, run_dir: Path, sets: list[str]) -> tuple[int, str]:
    """``crosswind run`` from ``tree``'s code; (exit code, the last lines of its output)."""
    cmd = [sys.executable, "-c", "from pipeline.cli import main; main()", "run", str(tree / "configs" / config),
           "--run-dir", str(run_dir)] + [a for s in sets for a in ("--set", s)]  # fmt: skip
    env = {**os.environ, "PYTHONPATH": str(tree)}
    p = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True)
    return p.returncode, "\n".join((p.stdout + p.stderr).strip().splitlines()[-3:])


def _rows(db: sqlite3.Connection, table: str, columns: str) -> list[tuple]:
    have = {r[1] for r in db.execute(f"PRAGMA table_info({table})")}
    cols = [c.strip() for c in columns.split(",") if c.strip() in have]
    return db.execute(f"SELECT {', '.join(cols)} FROM {table} ORDER BY id").fetchall()


def _decision(db: sqlite3.Connection) -> dict | None:
    row = db.execute("SELECT value FROM meta WHERE key = 'chosen'").fetchone()
    if row is None:
        return None
    d = json.loads(row[0])
    keep = ("design", "predicted", "simulated", "status", "origin", "score_simulated", "recommended")
    out = {k: d.get(k) for k in keep}
    ver = d.get("verification")
    if ver:
        out["verification"] = {k: ver.get(k) for k in ("seeds", "metrics", "constraints_held", "verdict")}
    return out


def compare(a: Path, b: Path) -> dict[str, str]:
    """Each comparison of two run directories: 'same' or what differs."""
    out = {}
    da, db = sqlite3.connect(a / "store.sqlite"), sqlite3.connect(b / "store.sqlite")
    try:
        ha = da.execute("SELECT value FROM meta WHERE key = 'config_hash'").fetchone()
        hb = db.execute("SELECT value FROM meta WHERE key = 'config_hash'").fetchone()
        out["config hash"] = "same" if ha == hb else f"{ha} -> {hb}"
        for table, cols in (("simulations", SIM_COLUMNS), ("realisations", RUN_COLUMNS)):
            ra, rb = _rows(da, table, cols), _rows(db, table, cols)
            if ra == rb:
                out[table] = f"same ({len(ra)} rows)"
            else:
                first = next((i for i, (x, y) in enumerate(zip(ra, rb, strict=False)) if x != y), min(len(ra), len(rb)))
                out[table] = f"DIFFER: {len(ra)} vs {len(rb)} rows, first at row {first}"
        out["decision"] = "same" if _decision(da) == _decision(db) else "DIFFER"
    finally:
        da.close()
        db.close()
    ta = {p.name: p.read_bytes() for p in (a / "report").glob("*.csv") if p.name not in TIMED}
    tb = {p.name: p.read_bytes() for p in (b / "report").glob("*.csv") if p.name not in TIMED}
    differ = sorted(n for n in set(ta) | set(tb) if ta.get(n) != tb.get(n))
    out["report tables"] = f"same ({len(ta)} tables)" if not differ else "DIFFER: " + ", ".join(differ)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--before", required=True, help="git revision")
    ap.add_argument("--after", default="HEAD", help="git revision")
    ap.add_argument("--configs", nargs="+", default=["quick.yaml", "quick_robust.yaml", "two_cases.yaml",
                                                       "three_car_quick.yaml"])  # fmt: skip
    ap.add_argument("--set", dest="sets", action="append", default=[], help="more --set for both runs")
    ap.add_argument("--work", default=None, help="directory for the worktrees and runs (default a temporary one)")
    args = ap.parse_args()
    work = Path(args.work or tempfile.mkdtemp(prefix="crosswind_compare_"))
    work.mkdir(parents=True, exist_ok=True)
    trees = {rev: worktree(rev, work / "trees") for rev in (args.before, args.after)}
    differs = False
    print(f"{args.before} against {args.after}; small study: {' '.join(SMALL + args.sets)}")
    for config in args.configs:
        dirs = {}
        for rev, tree in trees.items():
            dirs[rev] = work / "runs" / rev.replace("/", "_") / Path(config).stem
            if not (dirs[rev] / "report" / "index.html").exists():
                code, tail = run_study(tree, config, dirs[rev], SMALL + args.sets)
                if code != 0:
                    print(f"{config}: {rev} exited {code}: {tail}")
        try:
            result = compare(dirs[args.before], dirs[args.after])
        except (sqlite3.Error, FileNotFoundError) as exc:
            print(f"{config}: not compared: {exc}")
            differs = True
            continue
        for what, verdict in result.items():
            print(f"{config}: {what}: {verdict}")
            differs |= verdict.startswith("DIFFER") or "->" in verdict
    print(f"work directory: {work}")
    sys.exit(1 if differs else 0)


if __name__ == "__main__":
    main()
