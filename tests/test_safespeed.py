"""Safe running speed and characteristic wind curves."""

import json
import subprocess
import sys

import pytest

from optimise.bracket import Bracket, SearchError, bracket_search
from optimise.limits import Criterion
from optimise.speedlimit import SearchRequest, safe_speed
from sim.result import SimResult
from sim.transforms import ScenarioError, with_speed

from .conftest import CONFIGS, scenario

STRAIGHT_AERO = (
    "--set",
    "scenario.track=tracks/straight_smooth.yaml",
    "--set",
    "scenario.wind=loads/crh380a_aero_assumed.yaml",
    "--set",
    "scenario.solver.end_time=3 s",
    "--set",
    "scenario.wind.ramp_time=1 s",
)


def _fake(threshold, calls):
    def evaluate(asks):
        calls.append(len(asks))
        out = {}
        for i, x in asks:
            value = x / threshold[i] * 0.9  # reaches the 0.9 limit at the threshold
            out.setdefault(i, []).append((x, SimResult("ok", metrics={"en14067_unloading": value})))
        return out

    return evaluate


def test_bracket_search_narrows_every_bracket_in_lock_step():
    calls = []
    thr = [137.0, 262.0, 500.0]
    res = bracket_search(
        [Bracket(100.0, 400.0) for _ in thr], _fake(thr, calls), Criterion("en14067_unloading", 0.9), tolerance=5.0
    )
    assert res[0].safe <= 137.0 < res[0].unsafe and res[0].unsafe - res[0].safe <= 5.0
    assert res[1].safe <= 262.0 < res[1].unsafe and res[1].unsafe - res[1].safe <= 5.0
    assert res[2].safe == 400.0 and res[2].unsafe is None  # holds over the whole range
    assert calls[0] == 3 * 4  # first round: both ends and 2 interior points of every bracket
    # 300 km/h wide to ≤ 5 with 2 interior points per round: 3× narrower each round
    assert len(calls) <= 1 + 4


def test_a_failed_or_derailed_run_counts_as_failing_and_is_kept():
    c = Criterion("en14067_unloading", 0.9)
    assert c.holds(SimResult("flange_climb", metrics={"en14067_unloading": 0.5})) == (False, 0.5)
    assert c.holds(SimResult("failed")) == (False, None)
    margin = Criterion("nadal_margin", 0.0)  # higher is better
    assert margin.holds(SimResult("ok", metrics={"nadal_margin": 0.2}))[0]
    with pytest.raises(SearchError, match="not one of"):
        Criterion("unloading", 0.9)


def test_bad_requests_are_refused_with_the_reason():
    sc = scenario()
    with pytest.raises(SearchError, match="load table"):
        safe_speed(sc, SearchRequest(Criterion("en14067_unloading", 0.9), tolerance=1), wind_speed=20,
                   speed_range=(30, 100), executor=None)  # fmt: skip
    aero = scenario("scenario.wind=loads/crh380a_aero_assumed.yaml")
    with pytest.raises(ScenarioError, match="no curve layout"):
        safe_speed(aero, SearchRequest(Criterion("en14067_unloading", 0.9), tolerance=1, radius=5000.0),
                   wind_speed=20, speed_range=(30, 100), executor=None)  # fmt: skip


def test_on_a_curve_the_simulated_time_follows_the_speed():
    sc = scenario(config="curve.yaml")
    lay = sc.track.layout
    a, b = with_speed(sc, 50.0), with_speed(sc, 100.0)
    assert a.solver.end_time == pytest.approx(2 * b.solver.end_time)
    assert b.solver.end_time * 100.0 > lay.approach + lay.transition_in + lay.circle


def _cli(*args):
    out = subprocess.run(
        [sys.executable, "-c", "from pipeline.cli import main; main()", *args],
        capture_output=True,
        text=True,
        check=False,
        timeout=900,
    )
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


@pytest.mark.slow
def test_safe_speed_decreases_as_the_wind_gets_stronger():
    res = {}
    for w in (25, 30):
        r = _cli("safe-speed", str(CONFIGS / "quick.yaml"), "--wind-speed", str(w), *STRAIGHT_AERO,
                 "--speed-min", "150", "--tolerance", "60", "--json")  # fmt: skip
        assert {"safe_speed_kmh", "criterion", "evaluations"} <= set(r)
        assert r["criterion"] == "en14067_unloading <= 0.9"
        # an absolute answer names what it rests on: the ASSUMED coefficient table
        assert r["wind_loads"]["basis"] == "ASSUMED" and r["wind_loads"]["file"].endswith("crh380a_aero_assumed.yaml")
        res[w] = r
    assert res[25]["safe_speed_kmh"] is not None and res[30]["safe_speed_kmh"] is not None
    assert res[30]["safe_speed_kmh"] < res[25]["safe_speed_kmh"]
    for r in res.values():  # the answer is bracketed by simulations on both sides
        holds = [e["speed_kmh"] for e in r["evaluations"] if e["holds"]]
        assert max(holds) == pytest.approx(r["safe_speed_kmh"])
        # every run that produced the metric says where it peaked (the binding wheelset or bogie)
        assert all(e["where"] for e in r["evaluations"] if e["value"] is not None)


@pytest.mark.slow
def test_cwc_writes_the_curve_and_its_plot(tmp_path):
    r = _cli("cwc", str(CONFIGS / "quick.yaml"), "--out", str(tmp_path), "--speeds", "200,350",
             "--wind-min", "10", "--wind-max", "45", "--tolerance", "8", *STRAIGHT_AERO, "--json")  # fmt: skip
    crit = [p["critical_wind_ms"] for p in r["points"]]
    assert all(c is not None for c in crit)
    assert crit[1] < crit[0]  # faster trains meet a stronger relative wind: lower critical wind
    for name in ("cwc.json", "cwc.csv", "cwc.png"):
        assert (tmp_path / name).stat().st_size > 100


SHORT_CURVE = (
    "scenario.track=tracks/curve_r7000_tbt3352.yaml",
    "scenario.track.layout.transition_in=100 m",
    "scenario.track.layout.circle=60 m",
    "scenario.track.layout.transition_out=100 m",
)


@pytest.mark.slow
def test_an_early_unloading_stop_fails_only_runs_whose_full_metric_fails():
    """Property over speeds, winds and radii on irregular track: whenever the model ends
    a run early as 'unloaded', the same run simulated to its end breaks the criterion too; and the
    search's evaluator never reports an 'unloaded' run whose own metric holds."""
    from optimise.speedlimit import stopping_early
    from sim.simulate import simulate
    from sim.transforms import with_radius, with_wind, without_early_stop

    crit = Criterion("en14067_unloading", 0.9)
    straight = scenario("scenario.wind=loads/crh380a_aero_assumed.yaml", "scenario.solver.end_time=3 s",
                        "scenario.wind.ramp_time=1 s")  # fmt: skip
    curve = scenario("scenario.wind=loads/crh380a_aero_assumed.yaml", "scenario.wind.ramp_time=1 s", *SHORT_CURVE)
    cases = [(straight, None, 300, 30), (straight, None, 350, 45), (curve, 4500.0, 300, 20), (curve, 7000.0, 250, 40)]
    stopped = 0
    for base, radius, v_kmh, wind in cases:
        sc = with_speed(with_wind(with_radius(base, radius), wind), v_kmh / 3.6)
        early = simulate(stopping_early(sc, crit))
        full = simulate(without_early_stop(sc))
        assert full.status in ("ok", "wheel_lift", "flange_climb"), full.reason
        if early.status == "unloaded":
            stopped += 1
            assert crit.broken_by(early.metrics["en14067_unloading"]), early
            assert crit.broken_by(full.metrics["en14067_unloading"]), (v_kmh, wind, radius, full.metrics)
        elif full.status == "ok":  # not stopped: the run is the full run
            assert early.metrics["en14067_unloading"] == pytest.approx(full.metrics["en14067_unloading"])
    assert stopped >= 1  # 45 m/s across the track at 350 km/h unloads the leeward side completely


def test_full_unloading_window_makes_every_postprocessed_unloading_complete():
    """Both wheels of one bogie side carrying nothing for the window: every post-processing method
    reads ΔQ/Q0 and D at least 0.9 (the premise of the early stop)."""
    import numpy as np

    from sim.metrics import compute_metrics, full_unloading_window
    from sim.params import Postprocess

    fs, p_st, speed, duration = 500.0, 60e3, 97.2, 20.0
    t = np.arange(0.0, duration, 1.0 / fs)
    for pp in (Postprocess(method=m) for m in ("raw", "lowpass", "sliding_mean", "percentile", "section_percentile")):
        hold = full_unloading_window(pp, 255.0, speed, duration)
        P = np.full((8, t.size), p_st) + 3e3 * np.sin(2 * np.pi * 7.0 * t)
        Q = np.zeros_like(P)
        gone = (t >= 10.0) & (t < 10.0 + hold)
        P[5, gone] = P[7, gone] = 0.0  # rear bogie, right wheels
        P[4, gone] = P[6, gone] = 2 * p_st
        m = compute_metrics(P, Q, t, static_wheel_load=p_st, pp=pp, output_rate=255.0, speed=speed)["metrics"]
        assert m["en14067_unloading"] >= 0.9 and m["overturning_coefficient"] >= 0.9, (pp.method, m)
        shorter = (t >= 10.0) & (t < 10.0 + 0.3 * hold)
        P2 = np.full((8, t.size), p_st)
        P2[5, shorter] = P2[7, shorter] = 0.0
        m2 = compute_metrics(P2, Q, t, static_wheel_load=p_st, pp=pp, output_rate=255.0, speed=speed)["metrics"]
        if pp.method != "raw":  # a shorter unloading is not read as complete by a windowed metric
            assert m2["en14067_unloading"] < 0.9, (pp.method, m2)


def test_an_unloaded_stop_whose_metric_holds_is_simulated_again_in_full():
    """The evaluator trusts an early stop only where its own metric breaks the criterion."""
    from optimise.speedlimit import _evaluator

    class Fake:
        def __init__(self):
            self.calls = []

        def run(self, fn, queue):
            for tid, (sc, _design) in queue:
                stop = sc.solver.stop_at_full_unloading
                self.calls.append((sc.speed, stop))
                if stop and sc.speed == 80.0:  # stopped, but its metric holds: undecided
                    r = SimResult("unloaded", metrics={"en14067_unloading": 0.5})
                elif stop and sc.speed == 90.0:  # stopped, its metric broken: trusted
                    r = SimResult("unloaded", metrics={"en14067_unloading": 1.0})
                else:
                    r = SimResult("ok", metrics={"en14067_unloading": 0.6})
                yield tid, {"kind": "result", "value": r}

    base = scenario("scenario.solver.stop_at_full_unloading=true")
    ex = Fake()
    make = lambda i, x: with_speed(base, x)  # noqa: E731  (x in m/s)
    out = _evaluator(make, {}, ex, 0, Criterion("en14067_unloading", 0.9))([(0, 80.0), (0, 90.0)])
    assert ex.calls == [(80.0, True), (90.0, True), (80.0, False)]
    (first, r0), (second, r1) = out[0]
    assert (first, r0.status, second, r1.status) == (80.0, "ok", 90.0, "unloaded")


class _SeedExecutor:
    """Runs nothing: each task's unloading is 0.5 + 0.1 × its track seed, and seed ``derails`` climbs
    its flange; records (task, seed) in the order asked."""

    def __init__(self, derails=None):
        self.calls, self.derails = [], derails

    def run(self, fn, queue):
        for tid, (sc, _design) in queue:
            seed = sc.track.irregularity.seed
            self.calls.append((tid, seed))
            status = "flange_climb" if seed == self.derails else "ok"
            yield tid, {"kind": "result", "value": SimResult(status, metrics={"en14067_unloading": 0.5 + 0.1 * seed})}


def test_a_point_judged_over_realisations_runs_on_every_seed_and_holds_by_their_aggregate():
    """Seeds 1, 2, 5 give 0.6, 0.7, 1.0 against the 0.9 limit: the worst realisation breaks it (max),
    their mean (0.767) does not; a realisation that derails fails the point whatever the aggregate."""
    from optimise.speedlimit import _evaluator
    from sampling.realisations import RobustSpec

    base = scenario()  # TB/T 3352 spectral track
    crit = Criterion("en14067_unloading", 0.9)
    for aggregate, holds in (("max", False), ("mean", True)):
        ex = _SeedExecutor()
        spec = RobustSpec(track_seeds=(1, 2, 5), aggregate=aggregate)
        # two points (10 and 20 m/s), each its own scenario, each on the three seeds
        out = _evaluator(lambda i, x: with_speed(base, x), {}, ex, 0, crit, spec)([(0, 10.0), (0, 20.0)])
        assert ex.calls == [(0, 1), (1, 2), (2, 5), (3, 1), (4, 2), (5, 5)]
        (x0, r0), (x1, r1) = out[0]
        assert (x0, x1) == (10.0, 20.0) and r0.metrics["en14067_unloading"] == pytest.approx(
            1.0 if aggregate == "max" else 2.3 / 3
        )
        assert crit.holds(r0)[0] is holds
        assert {s: p["metrics"]["en14067_unloading"] for s, p in r0.realisations.items()} == pytest.approx(
            {"1": 0.6, "2": 0.7, "5": 1.0}
        )
    out = _evaluator(lambda i, x: base, {}, _SeedExecutor(derails=1), 0, crit, RobustSpec((1, 2, 5), "mean"))(
        [(0, 10.0)]
    )
    r = out[0][0][1]
    assert r.status == "flange_climb" and "seed 1" in r.reason and not crit.holds(r)[0]


def test_a_search_over_realisations_reports_every_seed_and_refuses_a_track_without_them():
    from optimise.bracket import bracket_search as search
    from optimise.speedlimit import _evaluator
    from sampling.realisations import RobustSpec

    spec = RobustSpec(track_seeds=(1, 2), aggregate="max")
    evaluate = _evaluator(lambda i, x: scenario(), {}, _SeedExecutor(), 0, Criterion("en14067_unloading", 0.9), spec)
    (b,) = search([Bracket(1.0, 2.0)], evaluate, Criterion("en14067_unloading", 0.9), tolerance=0.5, points=1)
    e = b.evaluations[0]
    assert e["realisations"] == {"1": {"status": "ok", "value": pytest.approx(0.6)},
                                 "2": {"status": "ok", "value": pytest.approx(0.7)}}  # fmt: skip
    smooth = scenario("scenario.track=tracks/straight_smooth.yaml", "scenario.wind=loads/crh380a_aero_assumed.yaml")
    with pytest.raises(SearchError, match=r"track seeds \[1, 2\].*no random realisations"):
        safe_speed(smooth, SearchRequest(Criterion("en14067_unloading", 0.9), tolerance=5.0, robust=spec),
                   wind_speed=20, speed_range=(50.0, 100.0), executor=None)  # fmt: skip


def test_the_cli_refuses_bad_track_seeds_naming_the_option(quick_path):
    bad = {"1,x": "--track-seeds: '1,x' is not", "1,1": "--track-seeds: track_seeds: seeds must be distinct"}
    for seeds, msg in bad.items():
        p = subprocess.run(
            [sys.executable, "-c", "from pipeline.cli import main; main()", "safe-speed", str(quick_path),
             "--wind-speed", "20", "--track-seeds", seeds],
            capture_output=True, text=True,
        )  # fmt: skip
        assert p.returncode == 2, p.stderr
        assert msg in p.stderr


def test_a_characteristic_wind_curve_over_realisations_says_which_it_was_judged_on():
    from optimise.speedlimit import characteristic_wind_curve
    from sampling.realisations import RobustSpec

    aero = scenario("scenario.wind=loads/crh380a_aero_assumed.yaml")
    spec = RobustSpec(track_seeds=(1, 2), aggregate="max")  # 0.6 and 0.7: every point holds 0.9
    crit = Criterion("en14067_unloading", 0.9)
    res = characteristic_wind_curve(aero, SearchRequest(crit, tolerance=5.0, points=1, robust=spec),
                                    train_speeds=[50.0], wind_range=(10.0, 20.0), executor=_SeedExecutor())  # fmt: skip
    assert res.realisations == {"track_seeds": [1, 2], "aggregate": "max", "sources": ["track", "wind", "aero"]}
    (point,) = res.points
    assert point.first_failing_wind_ms is None and point.critical_wind_ms == 20.0
    assert all(set(e["realisations"]) == {"1", "2"} for e in point.runs)


class _SourceExecutor:
    """Runs nothing: each task's unloading is (w / 20 m/s) × (1 + 0.1 (track seed mod 5 − 2)) × the
    wind's side-force factor for its coefficient seed; records (track seed, coefficient seed)."""

    def __init__(self):
        self.calls = []

    def run(self, fn, queue):
        from sim.wind import coefficient_factors

        for tid, (sc, _design) in queue:
            track, aero = sc.track.irregularity.seed, sc.wind.coefficient_uncertainty.seed
            self.calls.append((track, aero))
            value = sc.wind.history.mean_speed / 20.0 * (1 + 0.1 * (track % 5 - 2)) * coefficient_factors(sc.wind)[0][1]
            yield tid, {"kind": "result", "value": SimResult("ok", metrics={"en14067_unloading": value})}


def test_a_split_band_searches_each_random_source_alone_and_holds_the_others_as_configured():
    """--split-band on a scenario whose track and stated coefficient uncertainty are both random:
    one search per source more, each drawing only its own source from the seeds (the other at its
    configured seed); with the coefficients' σ zero their band collapses to a point while the
    track's spans its scatter."""
    from optimise.speedlimit import characteristic_wind_curve
    from sampling.realisations import RobustSpec

    crit = Criterion("en14067_unloading", 0.9)
    spec = RobustSpec(track_seeds=(1, 2, 3, 4, 5), aggregate="quantile", level=0.8)
    for sd, collapses in ((0.0, True), (0.3, False)):
        sc = scenario("scenario.wind=loads/crh380a_aero_assumed.yaml",
                      f"scenario.wind.coefficient_uncertainty={{side: {sd}}}")  # fmt: skip
        ex = _SourceExecutor()
        req = SearchRequest(crit, tolerance=0.2, points=1, robust=spec, split=True)
        res = characteristic_wind_curve(sc, req, train_speeds=[50.0], wind_range=(10.0, 30.0), executor=ex)
        (point,) = res.points
        parts = point.band_parts_ms
        assert set(parts) == {"track", "aero"}
        track_seed = sc.track.irregularity.seed
        # the whole band draws both from seed k; the track alone k and the coefficients' configured 0;
        # the coefficients alone k and the track's configured seed
        assert all(t == a or a == 0 or t == track_seed for t, a in ex.calls)
        assert any(a == 0 and t != track_seed for t, a in ex.calls)  # the track alone
        assert any(t == track_seed and a not in (0, t) for t, a in ex.calls)  # the coefficients alone
        assert parts["track"][1] - parts["track"][0] > 1.0
        assert (parts["aero"][0] == parts["aero"][1]) is collapses
