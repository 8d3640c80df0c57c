import json
import os
import re
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from pipeline.cli import app

from .conftest import CONFIGS

runner = CliRunner()
TINY = ["--set", "scenario.solver.end_time=1 s"]


def cli(*args, timeout=600):
    return subprocess.run(
        [sys.executable, "-c", "from pipeline.cli import main; main()", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def test_help_lists_the_stages():
    res = runner.invoke(app, ["--help"])
    assert res.exit_code == 0
    for stage in ("sample", "simulate", "train", "optimise", "report", "run", "status", "export"):
        assert stage in res.output


def test_bad_config_exits_2_with_the_path(tmp_path):
    res = cli("simulate", str(CONFIGS / "quick.yaml"), "--set", "scenario.speed=350")
    assert res.returncode == 2
    assert "scenario.speed" in res.stderr and "no unit" in res.stderr
    res = cli("simulate", str(CONFIGS / "quick.yaml"), "--design", str(tmp_path / "none.json"))
    assert res.returncode == 2 and "expected 'benchmark' or a JSON file" in res.stderr


@pytest.mark.slow
def test_simulate_json_and_history(tmp_path):
    design = tmp_path / "d.json"
    design.write_text(
        json.dumps(
            {"c1": 12, "alpha": 1.2, "k0x": 4e7, "k0y": 1e7, "k0z": 4e7, "k1x": 9e5, "k1y": 9e5, "k1z": 9e5, "k4": 4e6}
        )
    )
    res = cli(
        "simulate",
        str(CONFIGS / "quick.yaml"),
        "--design",
        str(design),
        "--json",
        *TINY,
        "--save-history",
        str(tmp_path / "h"),
        "--plot",
    )
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert set(out) >= {"status", "metrics", "max_location", "simulated_time_s", "wall_time_s", "model_hash"}
    assert set(out["metrics"]) >= {
        "derailment_coefficient",
        "vertical_force_kN",
        "wheel_load_reduction",
        "wheelset_lateral_force_kN",
        "overturning_coefficient",
    }
    assert (tmp_path / "h" / "history.csv").exists() and (tmp_path / "h" / "wheelset2.png").exists()
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({**json.loads(design.read_text()), "c1": 50}))
    res = cli("simulate", str(CONFIGS / "quick.yaml"), "--design", str(bad), *TINY)
    assert res.returncode == 2 and "c1 = 50 kN*s/m (allowed 5 .. 20)" in res.stderr


def _ppid(pid: str) -> int:
    try:
        return int(Path(f"/proc/{pid}/stat").read_text().split()[3])
    except OSError:
        return -1


def _alive_group(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
        return True
    except OSError:
        return False


def _cmd(pid: str) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


def _pool_workers_once_stored(db: Path, pid: int, n: int) -> list[str]:
    """Wait (up to 300 s) until ``db`` holds ``n`` finished simulations; then the pool's worker
    processes of the coordinator ``pid``."""
    deadline = time.time() + 300
    done = 0
    while time.time() < deadline and done < n:
        time.sleep(0.3)
        if db.exists():
            try:
                done = sqlite3.connect(db).execute("SELECT COUNT(*) FROM simulations WHERE status = 'ok'").fetchone()[0]
            except sqlite3.Error:
                pass
    return [p.name for p in Path("/proc").iterdir()
            if p.name.isdigit() and _ppid(p.name) == pid and "spawn_main" in _cmd(p.name)]  # fmt: skip


@pytest.mark.slow
def test_kill_9_during_sampling_loses_only_what_was_in_flight(tmp_path):
    run = tmp_path / "run"
    args = [
        sys.executable,
        "-c",
        "from pipeline.cli import main; main()",
        "sample",
        str(CONFIGS / "quick.yaml"),
        "--run-dir",
        str(run),
        "--n",
        "8",
        "--workers",
        "2",
        *TINY,
    ]
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    db = run / "store.sqlite"
    workers = _pool_workers_once_stored(db, proc.pid, 3)
    assert workers, "expected the pool's worker processes"
    os.kill(proc.pid, signal.SIGKILL)  # the coordinator only: its workers must not linger as orphans
    proc.wait()
    deadline = time.time() + 30
    while time.time() < deadline and any(Path(f"/proc/{w}").exists() and "spawn_main" in _cmd(w) for w in workers):
        time.sleep(0.5)
    assert not [w for w in workers if Path(f"/proc/{w}").exists() and "spawn_main" in _cmd(w)]
    if _alive_group(proc.pid):  # tidy up anything left in the session
        os.killpg(proc.pid, signal.SIGKILL)
    con = sqlite3.connect(db)
    before = dict(con.execute("SELECT id, wall_time_s FROM simulations WHERE status = 'ok'").fetchall())
    con.close()
    assert 3 <= len(before) < 9
    res = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    con = sqlite3.connect(db)
    rows = con.execute("SELECT id, status, wall_time_s, attempts FROM simulations").fetchall()
    assert len(rows) == 9 and all(r[1] == "ok" for r in rows)  # 8 LHS + benchmark, no duplicates
    after = {r[0]: r[2] for r in rows}
    assert all(after[i] == w for i, w in before.items())  # finished ones were not redone


@pytest.mark.slow
def test_ctrl_c_stops_the_workers_records_no_failure_and_the_run_resumes(tmp_path):
    run = tmp_path / "run"
    args = [sys.executable, "-c", "from pipeline.cli import main; main()", "sample", str(CONFIGS / "quick.yaml"),
            "--run-dir", str(run), "--n", "8", "--workers", "2", "--set", "scenario.solver.end_time=20 s"]  # fmt: skip
    # as from a terminal: SIGINT at its default (a shell's background job, as CI may run, inherits it ignored)
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))  # fmt: skip
    db = run / "store.sqlite"
    workers = _pool_workers_once_stored(db, proc.pid, 1)  # the first run stored, seven more to go
    assert workers, "expected the pool's worker processes"
    assert proc.poll() is None, "the sampling ended before it could be interrupted"
    status = Path(f"/proc/{proc.pid}/status").read_text()
    caught = int(next(ln.split()[1] for ln in status.splitlines() if ln.startswith("SigCgt:")), 16)
    if not caught & (1 << (signal.SIGINT - 1)):  # this environment keeps SIGINT from the interpreter
        os.killpg(proc.pid, signal.SIGKILL)
        pytest.skip("the coordinator does not catch SIGINT here: " + " ".join(ln for ln in status.splitlines()
                                                                               if ln.startswith("Sig")))  # fmt: skip
    os.killpg(proc.pid, signal.SIGINT)  # what a terminal's Ctrl-C does: the whole process group
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr.decode()[-2000:]
    assert "interrupted" in stderr.decode()
    assert not [w for w in workers if Path(f"/proc/{w}").exists() and "spawn_main" in _cmd(w)]
    con = sqlite3.connect(db)
    statuses = [r[0] for r in con.execute("SELECT status FROM simulations")]
    con.close()
    assert "ok" in statuses and set(statuses) <= {"ok", "pending"}  # an interrupted run is not stored as failed
    res = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    rows = sqlite3.connect(db).execute("SELECT status FROM simulations").fetchall()
    assert len(rows) == 9 and all(r[0] == "ok" for r in rows)


@pytest.mark.slow
def test_run_end_to_end_status_report_and_resume(tmp_path):
    run = tmp_path / "run"
    sets = [
        *TINY,
        "--set",
        "sampling.n_initial=8",
        "--set",
        "optimiser.population=30",
        "--set",
        "optimiser.generations=15",
        "--set",
        "optimiser.partitions=2",
        "--set",
        "optimiser.max_cycles=2",
        "--set",
        "optimiser.infill_k=2",
        "--set",
        "surrogate.epochs=300",
    ]
    res = cli("run", str(CONFIGS / "quick.yaml"), "--run-dir", str(run), *sets)
    assert res.returncode == 0, res.stderr
    st = cli("status", str(run), "--json")
    status = json.loads(st.stdout)
    assert set(status) >= {"simulations", "cycles", "converged", "chosen"}
    assert status["cycles"] and {"criterion_pct", "hypervolume", "n_front"} <= set(status["cycles"][0])
    assert set(status["chosen"]) == {"design", "predicted", "simulated"}
    html = (run / "report" / "index.html").read_text()
    from .test_report import markup_of

    assert "<img" in html and not re.search(r"""(src|href)=["']?(https?:|//)""", markup_of(html))
    n = status["simulations"]
    again = cli("run", str(CONFIGS / "quick.yaml"), "--run-dir", str(run), *sets)
    assert again.returncode == 0, again.stderr
    assert json.loads(cli("status", str(run), "--json").stdout)["simulations"] == n  # nothing simulated twice
    exp = cli("export", str(run), "--format", "csv")
    assert exp.returncode == 0 and Path(run / "simulations.csv").exists()


def test_a_corrupt_store_is_one_line_naming_the_file(tmp_path):
    (tmp_path / "store.sqlite").write_text("not a database")
    res = cli("status", str(tmp_path))
    assert res.returncode == 2
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and str(tmp_path / "store.sqlite") in lines[0] and "not a crosswind run store" in lines[0]


def test_only_domain_errors_exit_2_anything_else_is_a_failure_with_its_traceback(monkeypatch):
    import sys

    import pipeline.cli as cli_mod
    import pipeline.study.records as stages
    from optimise.bracket import SearchError

    def boom(run_dir):
        raise ValueError("operands could not be broadcast together")  # a bug, not bad input

    monkeypatch.setattr(stages, "status", boom)
    monkeypatch.setattr(sys, "argv", ["crosswind", "status", "somewhere"])
    with pytest.raises(ValueError, match="broadcast"):
        cli_mod.main()

    def refused(run_dir):
        raise SearchError("speed range must satisfy 0 < min < max")

    monkeypatch.setattr(stages, "status", refused)
    with pytest.raises(SystemExit) as exit_:
        cli_mod.main()
    assert exit_.value.code == 2


BAD = "scenario.speed=fast"  # a speed without a unit


@pytest.mark.parametrize(
    "args, names",
    [
        (["simulate", "{q}", "--set", BAD], ["scenario.speed", "fast"]),
        (["sample", "{q}", "--run-dir", "{tmp}/r", "--set", BAD], ["scenario.speed", "fast"]),
        (["train", "{q}", "--run-dir", "{tmp}/r", "--set", BAD], ["scenario.speed"]),
        (["optimise", "{q}", "--run-dir", "{tmp}/r", "--set", BAD], ["scenario.speed"]),
        (["report", "{q}", "--run-dir", "{tmp}/r", "--set", BAD], ["scenario.speed"]),
        (["run", "{q}", "--run-dir", "{tmp}/r", "--set", BAD], ["scenario.speed"]),
        (["status", "{tmp}/none"], ["does not exist"]),
        (["export", "{tmp}/none"], ["does not exist"]),
        (["modes", "{q}", "--set", BAD], ["scenario.speed"]),
        (
            ["safe-speed", "{q}", "--wind-speed", "20", "--aggregate", "median", "--track-seeds", "1,2"],
            ["--aggregate", "median"],
        ),
        (["cwc", "{q}", "--out", "{tmp}/c", "--speeds", "fast"], ["--speeds", "fast"]),
        (["safe-speed", "{q}", "--wind-speed", "20", "--alpha", "0.9"], ["--alpha 0.9", "now --level"]),
        (["contact", "{setting}", "--yaw", "80"], ["--yaw", "80"]),
        (["simulate", "{q}", "--set", "scenario.vehicle=vehicles/ktx_power_car.yaml"], ["k4", "ktx_power_car.yaml"]),
    ],
)
def test_every_command_refuses_bad_input_with_exit_2_naming_the_field(tmp_path, args, names):
    """Bad input on any command: exit 2, one message that names the offending field and value, and no
    traceback (the classes of the packages' errors say they are bad input; no module-name table)."""
    subs = {"q": str(CONFIGS / "quick.yaml"), "tmp": str(tmp_path), "setting": str(CONFIGS / "contact/mbench_a22.yaml")}
    res = cli(*[a.format(**subs) for a in args], timeout=300)
    assert res.returncode == 2, (args, res.stdout[-500:], res.stderr[-2000:])
    assert "Traceback" not in res.stderr and all(n in res.stderr for n in names), res.stderr[-2000:]


def test_status_reads_in_a_dozen_lines_and_keeps_the_units(capsys):
    """`crosswind status` without --json: a line per cycle and per verified metric, the units in
    brackets printed as written (the console's markup would swallow "[kN]")."""
    from pipeline.cli.study import _print_status

    verified = {"mean_diff_pct": -9.5, "ci_low_pct": -15.7, "ci_high_pct": -3.3, "n": 10, "verdict": "shown"}
    runs = {"runs": 3, "simulated_s": 60.0, "wall_s": 50.0, "cpu_s": 40.0}
    _print_status(
        {
            "experiment": "x",
            "simulations": 3,
            "by_status": {"ok": 2, "failed": 1},
            "cycles": [
                {"cycle": 0, "criterion_pct": 40.0, "hypervolume": 0, "n_front": 4, "n_train": 3, "stage": "evaluated"}
            ],
            "accounting": {
                "designs": {"lhs": runs},
                "realisation_runs": {},
                "sample_wall_s": 120.0,
                "loop_wall_s": None,
            },
            "converged": False,
            "chosen": {
                "design": {"c1": 7.6},
                "verification": {"vertical_force_kN": verified},
                "verification_verdict": "P [kN]",
            },
        }
    )
    err = capsys.readouterr().err
    assert "P [kN]: -9.5 % [-15.7, -3.3] on 10 unseen seeds, shown" in err and "verification: P [kN]" in err
    assert "x: 3 simulations (ok 2, failed 1)" in err and "cost: 3 runs, 40 CPU s; sampling 2.0 min wall" in err
    assert len(err.splitlines()) < 12
    _print_status(
        {
            "experiment": "old",
            "simulations": 1,
            "by_status": {"ok": 1},
            "cycles": [],
            "accounting": {"designs": {"lhs": {**runs, "cpu_s": 0.0}}, "realisation_runs": {}},
            "converged": False,
            "chosen": None,
        }
    )
    assert "cost: 3 runs, 0 CPU s (not recorded for 3)" in capsys.readouterr().err  # a store from before CPU times
