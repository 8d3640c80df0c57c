"""A benchmark's finished runs in a JSON-lines file, one row each, found again by key: a killed
benchmark resumes where it stopped and a repeated one costs nothing."""

from __future__ import annotations

import json
from pathlib import Path


class RunCache:
    """Rows by ``key(row)`` (default the row's "key"); :meth:`add` appends at once."""

    def __init__(self, path: str | Path, key=lambda row: row["key"]):
        self.path, self.key = Path(path), key
        self.path.parent.mkdir(parents=True, exist_ok=True)
        lines = self.path.read_text().splitlines() if self.path.exists() else []
        self.rows = {key(row): row for row in map(json.loads, lines)}

    def __contains__(self, k) -> bool:
        return k in self.rows

    def __getitem__(self, k) -> dict:
        return self.rows[k]

    def add(self, row: dict) -> dict:
        self.rows[self.key(row)] = row
        with self.path.open("a") as f:
            f.write(json.dumps(row) + "\n")
        return row
