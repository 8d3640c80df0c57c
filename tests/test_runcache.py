"""The benchmarks' run cache: a killed benchmark resumes, a model change never reuses its runs."""

import json

from benchmarks.runcache import RunCache
from sim.simulate import MODEL_VERSION


def test_rows_come_back_by_key_with_their_model_version_and_others_are_not_reused(tmp_path):
    path = tmp_path / "runs.jsonl"
    cache = RunCache(path)
    cache.add({"key": "a", "value": 1.0})
    again = RunCache(path)
    assert "a" in again and again["a"]["value"] == 1.0 and again["a"]["model_version"] == MODEL_VERSION
    with path.open("a") as f:  # a row simulated with another model version, and one from before versions
        f.write(json.dumps({"key": "old", "value": 2.0, "model_version": "0"}) + "\n")
        f.write(json.dumps({"key": "unversioned", "value": 3.0}) + "\n")
    third = RunCache(path)
    assert "old" not in third and third.stale == 1
    assert "unversioned" in third and third.unversioned == 1
