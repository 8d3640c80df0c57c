"""A benchmark's finished runs in a JSON-lines file, one row each, found again by key: a killed
benchmark resumes where it stopped and a repeated one costs nothing.

Each row records the MODEL_VERSION it was simulated with, and rows of another version are not
read back, so a model change never reuses stale runs. Rows written before this was recorded carry
no version; they are read as they are, and the cache says how many (pass a new file after a model
change)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from sim.simulate import MODEL_VERSION


class RunCache:
    """Rows by ``key(row)`` (default the row's "key"); :meth:`add` appends at once."""

    def __init__(self, path: str | Path, key=lambda row: row["key"]):
        self.path, self.key = Path(path), key
        self.path.parent.mkdir(parents=True, exist_ok=True)
        lines = self.path.read_text().splitlines() if self.path.exists() else []
        rows = [json.loads(line) for line in lines]
        self.stale = sum(1 for r in rows if r.get("model_version", MODEL_VERSION) != MODEL_VERSION)
        self.unversioned = sum(1 for r in rows if "model_version" not in r)
        self.rows = {key(r): r for r in rows if r.get("model_version", MODEL_VERSION) == MODEL_VERSION}
        if self.stale or self.unversioned:
            print(
                f"{self.path}: {self.stale} rows of another MODEL_VERSION ignored, {self.unversioned} rows without "
                f"a version read as they are (this model is version {MODEL_VERSION})",
                file=sys.stderr,
            )

    def __contains__(self, k) -> bool:
        return k in self.rows

    def __getitem__(self, k) -> dict:
        return self.rows[k]

    def add(self, row: dict) -> dict:
        row = {**row, "model_version": MODEL_VERSION}
        self.rows[self.key(row)] = row
        with self.path.open("a") as f:
            f.write(json.dumps(row) + "\n")
        return row
