import subprocess
import sys

import pytest

from pipeline.errors import StoreError
from pipeline.study.store import RunStore
from sim.result import SimResult


def test_plan_is_idempotent_and_results_survive_reopen(tmp_path):
    with RunStore(tmp_path / "run") as st:
        ids = st.plan([("h1", {"a": 1}), ("h2", {"a": 2})], "lhs")
        st.record(ids[0], SimResult("ok", metrics={"m": 1.0}, wall_time_s=1.0))
    with RunStore(tmp_path / "run") as st:  # a new process after a kill sees the same rows
        again = st.plan([("h1", {"a": 1}), ("h2", {"a": 2}), ("h3", {"a": 3})], "lhs")
        assert again[:2] == ids
        assert [r["id"] for r in st.pending()] == [ids[1], again[2]]
        assert st.by_ids([ids[0]])[0]["metrics"] == {"m": 1.0}
        assert st.counts() == {"ok": 1, "pending": 2}


def test_second_writer_is_refused(tmp_path):
    st = RunStore(tmp_path / "run")
    code = (
        "import sys; from pipeline.study.store import RunStore\n"
        "try:\n    RunStore(sys.argv[1])\nexcept Exception as e:\n    print(type(e).__name__, e); sys.exit(3)\n"
    )
    res = subprocess.run([sys.executable, "-c", code, str(tmp_path / "run")], capture_output=True, text=True)
    assert res.returncode == 3, res.stderr
    assert "StoreError" in res.stdout and "in use by pid" in res.stdout
    st.close()
    res = subprocess.run([sys.executable, "-c", code, str(tmp_path / "run")], capture_output=True, text=True)
    assert res.returncode == 0


def test_config_binding_refuses_another_experiment(tmp_path):
    with RunStore(tmp_path / "run") as st:
        st.bind_config("quick", "aaa", {"name": "quick"}, {})
        st.bind_config("quick", "aaa", {"name": "quick"}, {})
        with pytest.raises(StoreError, match="config hash"):
            st.bind_config("quick", "bbb", {"name": "quick"}, {})


def test_export_dataframe(tmp_path):
    with RunStore(tmp_path / "run") as st:
        (i,) = st.plan([("h1", {"c1": 10.0})], "benchmark")
        st.record(i, SimResult("ok", metrics={"derailment_coefficient": 0.3}))
        df = st.dataframe()
    assert list(df["design.c1"]) == [10.0] and list(df["metric.derailment_coefficient"]) == [0.3]


def test_model_hash_ignores_defaults_and_sees_every_real_change():
    from sim.simulate import model_hash

    from .conftest import scenario

    a = model_hash(scenario())
    assert model_hash(scenario("scenario.wind.history.kind=ramp")) == a  # the default, spelled out
    assert model_hash(scenario("scenario.wind.scale=1.1")) != a
    assert model_hash(scenario(), {"c1": 1e4}) != a


def test_a_changed_default_cannot_reuse_stale_results():
    """Model hashes cover the non-default values only, so a schema default that changes without a
    MODEL_VERSION bump would silently reuse results simulated under the old default. The recorded
    defaults (tests/model_defaults.json) must match the schema's, or MODEL_VERSION must differ from
    the recorded one. Refresh the file after bumping (or after adding a field whose default keeps
    the old behaviour): python -c "import json; from tests.reference import schema_defaults;
    from sim.simulate import MODEL_VERSION; json.dump({'model_version': MODEL_VERSION, 'defaults':
    schema_defaults()}, open('tests/model_defaults.json', 'w'), indent=1, sort_keys=True)" """
    import json

    from sim.simulate import MODEL_VERSION

    from .conftest import ROOT
    from .reference import schema_defaults

    recorded = json.loads((ROOT / "tests" / "model_defaults.json").read_text())
    now = schema_defaults()
    changed = {k: (v, now.get(k, "<removed>")) for k, v in recorded["defaults"].items() if now.get(k, "<removed>") != v}
    if recorded["model_version"] == MODEL_VERSION:
        assert not changed, f"defaults changed without a MODEL_VERSION bump: {changed}"
    new = sorted(set(now) - set(recorded["defaults"]))
    assert not new, f"new schema fields {new}: record their defaults in tests/model_defaults.json (see docstring)"
