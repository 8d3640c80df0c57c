"""The report builds from a small stored run, has every section, no external references, and
renders in a real browser with every image loaded."""

import os
import re
import shutil
import subprocess

import pytest

from pipeline.report import build_report
from pipeline.study.config import load
from pipeline.study.opening import make_executor, open_study
from pipeline.study.optimise import stage_optimise
from pipeline.study.sample import stage_sample

from .conftest import CONFIGS

# results pass through trained networks: CI runs these again under other SIMD kernels (.ci/run)
pytestmark = [pytest.mark.numerics, pytest.mark.slow]

SMALL = [
    "scenario.solver.end_time=1 s",
    "sampling.n_initial=8",
    "optimiser.population=30",
    "optimiser.generations=15",
    "optimiser.partitions=2",
    "optimiser.max_cycles=1",
    "optimiser.infill_k=3",
    "surrogate.epochs=300",
    "surrogate.cv_folds=3",
    # the store's optimistic-infill path (pool saved with the front, infill ids into candidates) and polishing
    "surrogate.kind=ensemble",
    "surrogate.ensemble_size=3",
    "optimiser.infill_strategy=optimistic",
    "optimiser.polish=final",
    # the decision on simulations of the three best predicted front designs and of every design simulated before
    "optimiser.decision.confirm=3",
    "optimiser.decision.include_simulated=true",
]


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    run = tmp_path_factory.mktemp("run")
    study = open_study(load(CONFIGS / "quick.yaml", SMALL), run)
    ex = make_executor(study, workers=2)
    stage_sample(study, ex)
    stage_optimise(study, ex, log=lambda m: None)
    path = build_report(study)
    study.store.close()
    return path


def test_every_section_figure_and_table_is_present(report):
    html = report.read_text()
    for section in (
        "What was studied",
        "Outcome: benchmark vs chosen design",
        "Pareto front",
        "Chosen design",
        "Convergence",
        "Surrogate quality",
        "Time histories, wheelset 2",
        "Sensitivity",
        "Reproducibility",
    ):
        assert f">{section}<" in html, section
    import json as _json

    from pipeline.study.sensitivity import MIN_R2
    from pipeline.study.store import RunStore

    st = RunStore(report.parent.parent, writer=False, create=False)
    chosen = _json.loads(st.get_meta("chosen"))
    bench = next(r for r in st.simulations() if r["origin"] == "benchmark")
    r2 = [c for c in st.cycles() if c["stage"] == "evaluated"][-1]["quality"]["r2"]
    sens = _json.loads(st.get_meta("sensitivity"))
    st.close()
    learnt = any(v >= MIN_R2 for v in r2.values())
    assert bool(sens["metrics"]) == learnt  # the stage stored what the report drew
    assert html.count("<img") == (6 if learnt else 5)  # the sensitivity figure only where the surrogate learnt
    assert ("No sensitivity is shown" in html) == (not learnt)
    worse = any(chosen["simulated"][k] > bench["metrics"][k] for k in bench["metrics"] if k in chosen["predicted"])
    assert ("the chosen design is worse than the benchmark" in html) == worse  # exactly when it is worse somewhere
    out = report.parent
    for name in ("pareto_front", "pareto_variables", "convergence", "parity", "histories", *(("sensitivity",) *
                                                                                            learnt)):  # fmt: skip
        assert (out / f"{name}.png").stat().st_size > 10_000
    for table in (
        "outcome",
        "chosen_design",
        "decision_shortlist",
        "cycles",
        "surrogate_cv",
        "max_locations",
        "reproducibility",
    ):
        assert (out / f"{table}.csv").exists()
    md = (out / "report.md").read_text()
    assert "| metric | limit | benchmark |" in md and "![" in md


def markup_of(html: str) -> str:
    """The page without its scripts' bodies (plotly.js carries URLs in strings it never loads); the
    script tags themselves, with any src, stay."""
    return re.sub(r"(<script\b[^>]*>).*?(</script>)", r"\1\2", html, flags=re.S)


def test_html_is_self_contained(report):
    html = markup_of(report.read_text())
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:|//|file:)""", html)
    assert not re.search(r"""src\s*=\s*["'](?!data:)""", html)
    assert "@import" not in html and "<link" not in html
    # the interactive figures: the designs' two and the time histories, the library inline once
    assert html.count('class="plotly-graph-div"') == 3 and ">Explore the designs<" in html
    assert report.read_text().count("* plotly.js v") == 1


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.skipif(CHROMIUM is None and not os.environ.get("CI"), reason="Chromium is not installed here")
def test_report_renders_in_headless_chromium(report, tmp_path):
    assert CHROMIUM, "CI must install Chromium (Debian package 'chromium')"
    flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={tmp_path / 'profile'}",
        "--virtual-time-budget=5000",
    ]
    dom = subprocess.run([CHROMIUM, *flags, "--dump-dom", report.as_uri()], capture_output=True, text=True, timeout=120)
    m = re.search(r'data-images="(\d+)/(\d+)"', dom.stdout)
    assert m, dom.stderr[-2000:]
    images = report.read_text().count("<img")  # five figures, six where the sensitivity is shown
    assert images >= 5 and m.group(1) == m.group(2) == str(images)  # every image the page holds decoded
    assert dom.stdout.count('class="main-svg"') >= 2  # plotly drew its figures offline
    shot = report.parent / "screenshot.png"
    subprocess.run(
        [CHROMIUM, *flags, "--window-size=1200,5000", f"--screenshot={shot}", report.as_uri()],
        capture_output=True,
        timeout=120,
    )
    assert shot.stat().st_size > 50_000


_BRUSH_PROBE = """
<script>
// test probe, not part of the report: drags along one parallel-coordinates axis as a user would
// (mouse events on plotly's brush overlay) and writes what the figure then holds into the page
window.addEventListener('load', function () {
  setTimeout(function () {
    var gd = Array.from(document.querySelectorAll('.plotly-graph-div'))
      .find(function (g) { return g._fullData && g._fullData[0].type === 'parcoords'; });
    var tr = gd._fullData[0], k = tr.dimensions.findIndex(function (d) { return d.label === AXIS; });
    var out = {groups: Array.from(tr.line.color), labels: tr.dimensions.map(function (d) { return d.label; })};
    var bg = gd.querySelectorAll('.axis-brush')[k].querySelector('.background').getBoundingClientRect();
    var r = tr.dimensions[k].range, y = function (v) { return bg.top + (1 - (v - r[0]) / (r[1] - r[0])) * bg.height; };
    var x = bg.left + bg.width / 2, y0 = y(VHI), y1 = y(VLO);
    function ev(type, el, y) {
      el.dispatchEvent(new MouseEvent(type, {bubbles: true, cancelable: true, view: window,
                                             clientX: x, clientY: y, buttons: 1}));
    }
    ev('mousedown', gd.querySelectorAll('.axis-brush')[k].querySelector('.background'), y0);
    ev('mousemove', document, (y0 + y1) / 2);
    ev('mousemove', document, y1);
    ev('mouseup', document, y1);
    setTimeout(function () {
      var range = gd.data[0].dimensions[k].constraintrange;
      var vals = Array.from(gd._fullData[0].dimensions[k].values), a = tr.dimensions.findIndex(
        function (d) { return d.label === 'alpha'; });
      var alpha = Array.from(tr.dimensions[a].values);
      out.range = range;
      out.kept_alpha = alpha.filter(function (v, i) { return vals[i] >= range[0] && vals[i] <= range[1]; });
      document.body.setAttribute('data-probe', JSON.stringify(out));
    }, 500);
  }, 1500);
});
</script>
"""


def _probed(report, tmp_path, probe: str) -> dict:
    """The report opened offline in headless Chromium with a test ``probe`` script added; what the
    probe wrote into the page's ``data-probe`` attribute (JSON)."""
    import html as html_mod
    import json

    page = tmp_path / "probe.html"
    page.write_text(report.read_text().replace("</body>", probe + "</body>"), encoding="utf-8")
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
             "--disable-component-update", "--disable-sync", f"--user-data-dir={tmp_path / 'profile'}",
             "--virtual-time-budget=10000", "--window-size=1200,4000"]  # fmt: skip
    dom = subprocess.run([CHROMIUM, *flags, "--dump-dom", page.as_uri()], capture_output=True, text=True, timeout=180)
    m = re.search(r'data-probe="([^"]*)"', dom.stdout)
    assert m, dom.stderr[-2000:]
    return json.loads(html_mod.unescape(m.group(1)))


_ZOOM_PROBE = """
<script>
// test probe, not part of the report: zooms one panel of the time histories and reads every panel's axis
window.addEventListener('load', function () {
  setTimeout(function () {
    var gd = Array.from(document.querySelectorAll('.plotly-graph-div')).pop();
    var out = {n: gd._fullData.length, len: gd._fullData.map(function (t) { return t.x.length; }),
               names: gd._fullData.map(function (t) { return t.name; })};
    Plotly.relayout(gd, {'xaxis4.range': [T0, T1]}).then(function () {
      var L = gd._fullLayout;
      out.ranges = Object.keys(L).filter(function (k) { return /^xaxis\\d*$/.test(k); }).map(function (k) {
        return L[k].range; });
      document.body.setAttribute('data-probe', JSON.stringify(out));
    });
  }, 1500);
});
</script>
"""


def test_the_histories_simulated_on_the_pool_are_those_simulated_in_this_process(report, tmp_path):
    """The benchmark's and the chosen design's histories, simulated on the study's pool of two
    workers, are the very arrays this process simulates for the same designs: where a run goes
    changes nothing in it."""
    import json

    import numpy as np

    from pipeline.study.histories import load_history, simulate_histories
    from pipeline.study.store import RunStore

    copy = tmp_path / "run"
    shutil.copytree(report.parent.parent, copy)
    shutil.rmtree(copy / "histories")
    st = RunStore(copy, writer=False, create=False)
    chosen = json.loads(st.get_meta("chosen"))["design"]
    st.close()
    study = open_study(load(CONFIGS / "quick.yaml", SMALL), copy)
    try:
        assert simulate_histories(study, chosen, None, log=lambda m: None) == ["benchmark", "chosen"]
        for name, x in (("benchmark", study.space.benchmark()), ("chosen", study.space.vector(chosen))):
            pooled, here = load_history(report.parent.parent, name, x), load_history(copy, name, x)
            assert pooled is not None and here is not None and pooled.keys() == here.keys()
            for k, v in pooled.items():
                assert np.array_equal(v, here[k]), (name, k)
    finally:
        study.store.close()


@pytest.mark.skipif(CHROMIUM is None and not os.environ.get("CI"), reason="Chromium is not installed here")
def test_time_histories_zoom_together_benchmark_and_chosen(report, tmp_path):
    """The interactive time histories hold the benchmark and the chosen design in each of the six
    panels at the stored histories' full resolution; zooming one panel's time axis zooms them all."""
    from pipeline.study.histories import load_history

    study = open_study(load(CONFIGS / "quick.yaml", SMALL), report.parent.parent, writer=False)
    hb = load_history(study.store.root, "benchmark", study.space.benchmark())
    study.store.close()
    t0, t1 = 0.3, 0.6
    got = _probed(report, tmp_path, _ZOOM_PROBE.replace("T0", str(t0)).replace("T1", str(t1)))
    assert got["n"] == 12 and sorted(set(got["names"])) == ["benchmark", "chosen"]
    assert set(got["len"]) == {len(hb["t"])}
    assert len(got["ranges"]) == 6 and all(r == pytest.approx([t0, t1]) for r in got["ranges"])


@pytest.mark.skipif(CHROMIUM is None and not os.environ.get("CI"), reason="Chromium is not installed here")
def test_parallel_coordinates_hold_every_design_and_a_brush_keeps_the_designs_in_its_range(report, tmp_path):
    """Rendered offline in headless Chromium: the parallel-coordinates figure draws one line per
    simulated design (each once), one per final-front design and one for the benchmark and the
    chosen design; a drag along the Q/P ÷ limit axis (mouse events, as a user brushes) leaves exactly
    the designs the run store says lie in the brushed range."""
    import json

    import numpy as np

    from optimise.decision import Decision
    from pipeline.study.records import load_front_file, successful_rows
    from pipeline.study.store import RunStore

    run = report.parent.parent
    st = RunStore(run, writer=False, create=False)
    study = open_study(load(CONFIGS / "quick.yaml", SMALL), run, writer=False)
    chosen = Decision.from_dict(json.loads(st.get_meta("chosen")))
    front = load_front_file(st.root / chosen.front_path)
    rows = [r for r in successful_rows(study) if r["metrics"]]
    limit = study.limits[0]
    qp = [r["metrics"]["derailment_coefficient"] / limit for r in rows] + list(front.F[:, 0] / limit)
    qp.append(chosen.simulated["derailment_coefficient"] / limit)

    probe = _BRUSH_PROBE.replace("AXIS", json.dumps("Q/P ÷ limit"))  # from the median Q/P to 1.1 x the largest
    probe = probe.replace("VLO", f"{np.median(qp):.6g}").replace("VHI", f"{1.1 * max(qp):.6g}")
    got = _probed(report, tmp_path, probe)
    groups = np.array(got["groups"])
    assert (groups == 1).sum() == len(front)  # one line per front design
    assert (groups == 0).sum() + (groups == 2).sum() == len(rows) and (groups == 2).sum() == 1 == (groups == 3).sum()

    lo, hi = got["range"]
    assert 0 <= lo < hi  # the drag made a brush
    alpha = [r["design"]["alpha"] for r in rows] + list(front.X[:, study.space.names.index("alpha")])
    alpha.append(chosen.design["alpha"])
    expected = sorted(a for a, q in zip(alpha, qp, strict=True) if lo <= q <= hi)
    assert 0 < len(expected) < len(alpha)  # the brush keeps some designs and drops others
    assert sorted(got["kept_alpha"]) == pytest.approx(expected, rel=1e-9)
    study.store.close()
    st.close()


def test_report_is_written_while_another_process_holds_the_run(report):
    from pipeline.study.store import RunStore

    run = report.parent.parent
    holder = RunStore(run)  # "the study is running"
    try:
        study = open_study(load(CONFIGS / "quick.yaml", SMALL), run, writer=False)
        path = build_report(study)
        study.store.close()
    finally:
        holder.close()
    assert path.exists()


def test_optimistic_pool_is_stored_and_its_picks_are_simulated(report):
    """The cycle's infill ids index the pool-then-front candidates; each picked design was simulated."""
    import json

    import numpy as np

    from optimise.infill import candidates
    from pipeline.study.records import load_front_file
    from pipeline.study.store import RunStore

    st = RunStore(report.parent.parent, writer=False, create=False)
    c = st.cycles()[0]
    front = load_front_file(st.root / c["front_path"])
    Xc, _ = candidates(front)
    infill = [r for r in st.simulations() if r["origin"] == "infill" and r["cycle"] == 0]
    chosen = json.loads(st.get_meta("chosen"))
    st.close()
    # polish: final -> the design comes from the polished front, stored beside the cycle's own
    assert chosen["front_path"].endswith("_polished.npz") and (st.root / chosen["front_path"]).exists()
    assert "optimiser.polish: final" in report.read_text()
    polished = load_front_file(st.root / chosen["front_path"])
    moved = int((~np.all(np.isclose(polished.X, front.X), axis=1)).sum())
    assert f"{moved} of {len(front.X)} NSGA-III points moved" in report.read_text()
    assert len(front.pool_X) > 0 and len(c["infill_ids"]) == 3
    assert sum(i < len(front.pool_X) for i in c["infill_ids"]) == 1  # ⌊3/2⌋ from the pool
    assert len(infill) == 3
    simulated = np.array([list(r["design"].values()) for r in infill])  # stored in the design space's order
    for i in c["infill_ids"]:
        assert np.abs(simulated - Xc[i]).max(axis=1).min() < 1e-9 * np.abs(Xc[i]).max()


def test_final_polish_is_guarded_by_the_final_surrogates_training_data(report):
    """The polished front is the final cycle's front polished with the guards fed the data the final
    surrogate was trained on (not the cycle's own re-simulations): polishing it again here from the
    stored surrogate and those samples gives the stored front exactly, and no moved point ends
    farther from those samples than it started. Which points move depends on the machine's floating
    point, so that is not asserted."""
    import json

    import numpy as np

    from optimise.loop import decision_front
    from optimise.problem import nearest_distance
    from pipeline.study.optimise import loop_settings
    from pipeline.study.records import load_front_file, successful_rows, training_data
    from pipeline.study.train import StoreRecorder

    study = open_study(load(CONFIGS / "quick.yaml", SMALL), report.parent.parent, writer=False)
    try:
        rec = StoreRecorder(study)
        c = study.store.cycles()[0]
        raw = load_front_file(study.store.root / c["front_path"])
        polished = load_front_file(study.store.root / json.loads(study.store.get_meta("chosen"))["front_path"])
        X, Y = training_data(study, successful_rows(study))
        X, Y = X[: c["n_train"]], Y[: c["n_train"]]
        again = decision_front(rec.load_surrogate(0), raw, study.space, study.limits, loop_settings(study), X, Y)
    finally:
        study.store.close()
    assert np.array_equal(again.X, polished.X) and np.array_equal(again.F, polished.F)
    moved = ~np.all(np.isclose(polished.X, raw.X), axis=1)
    d0 = nearest_distance(raw.X, X, study.space)
    d1 = nearest_distance(polished.X, X, study.space)
    assert np.all(d1[moved] <= d0[moved] + 1e-12)


def test_decision_is_confirmed_on_the_shortlists_simulations(report):
    """With decision.confirm 3 the three best predicted front designs are simulated with the real
    model; with include_simulated the chosen design has the smallest simulated worst metric/limit
    ratio of the shortlist and every design simulated before, and comes from the front exactly when
    a shortlisted design holds that minimum."""
    import json

    from pipeline.study.store import RunStore
    from sim.metrics import METRIC_KEYS

    st = RunStore(report.parent.parent, writer=False, create=False)
    chosen = json.loads(st.get_meta("chosen"))
    sims = st.simulations()
    n_front = st.cycles()[-1]["n_front"]
    st.close()
    exp = load(CONFIGS / "quick.yaml", SMALL).experiment
    limits = [getattr(exp.limits, k) for k in METRIC_KEYS]

    def ratio(r):
        return max(r["metrics"][k] / lim for k, lim in zip(METRIC_KEYS, limits, strict=True))

    ok = {r["id"]: ratio(r) for r in sims if r["status"] == "ok" and r["origin"] != "single"}
    short = chosen["shortlist"]
    assert len(short) == min(3, n_front) and len({e["front_index"] for e in short}) == len(short)
    pred = [e["score_predicted"] for e in short]
    assert pred == sorted(pred)
    for e in short:
        assert e["score_simulated"] == (pytest.approx(ok[e["simulation_id"]]) if e["simulation_id"] in ok else None)
    best_short = min(ok[e["simulation_id"]] for e in short if e["simulation_id"] in ok)
    assert ok[chosen["simulation_id"]] == pytest.approx(min(ok.values()))
    assert chosen["from_front"] == (best_short == min(ok.values()))
    assert chosen["simulated"] == next(r for r in sims if r["id"] == chosen["simulation_id"])["metrics"]
    assert "Chosen on simulations (optimiser.decision.confirm: 3)" in report.read_text()


def test_an_optimistic_front_is_warned_about(tmp_path):
    """The shortlist table warns when its designs simulate clearly worse than predicted, and only then."""
    from optimise.decision import Candidate, Decision
    from pipeline.report.chosen import shortlist
    from pipeline.report.document import Doc

    def html(pred, sim):
        doc = Doc(tmp_path)
        short = tuple(
            Candidate(front_index=i, simulation_id=i, status="ok", score_predicted=p, score_simulated=q)
            for i, (p, q) in enumerate(zip(pred, sim, strict=True))
        )
        chosen = Decision(
            cycle=0, design={}, predicted={}, simulated={}, status="ok", simulation_id=0, from_front=True,
            origin="candidate", method="min_worst_ratio", confirm=len(short), score_simulated=sim[0],
            front_path=None, raw_front_path=None, n_polished=None, shortlist=short,
        )  # fmt: skip
        shortlist(doc, chosen, {})
        return "".join(doc.html)

    assert "optimistic" in html([0.598, 0.598, 0.598], [0.735, 0.731, 0.772])  # the real GP loop's case
    assert "optimistic" not in html([0.6095, 0.6096, 0.6107], [0.6104, 0.6109, 0.6099])  # the ensemble's
    # shortlisted runs that ran but broke a constraint (no simulated score) are said to, not ranked "– of 0"
    broke = html([0.95, 0.951], [None, None])
    assert "none of them met the constraints on simulation, so the best predicted one was kept" in broke
    assert "ok, breaks a constraint" in broke
    assert "of 0" not in broke


def test_the_train_figure_draws_every_car_with_its_ratios():
    """A train's report figure: one car body per car, coloured by its worst ratio, and five bars
    per car and design (the ratios the per-car metrics give)."""
    from pipeline.report import figures
    from sim.metrics import METRIC_KEYS

    base = dict(zip(METRIC_KEYS, (0.8, 160.0, 0.8, 55.5, 0.9), strict=True))
    limits = {c: dict(base) for c in ("head", "middle", "tail")}
    limits["middle"]["wheelset_lateral_force_kN"] = 50.0  # a lighter car: its own, lower H limit
    per = {c: {k: limits[c][k] * f for k in METRIC_KEYS} for c, f in (("head", 0.9), ("middle", 0.3), ("tail", 0.5))}
    fig = figures.train_cars(per, per, limits, centre_distance=25.75, semi_bogie=8.75, semi_wheelbase=1.25)
    top, bars = fig.axes
    assert len(top.patches) == 3 + 6  # three car bodies, six bogie frames
    heights = sorted({round(p.get_height(), 6) for p in bars.patches})
    assert heights == [0.3, 0.5, 0.9] and len(bars.patches) == 3 * 2 * 5
    assert [t.get_text().split("\n")[0] for t in top.texts[:3]] == ["head", "middle", "tail"]


def test_a_surrogate_that_learnt_nothing_gets_no_sensitivity_figure_and_the_report_says_why(tmp_path):
    """Not a numerics test: no surrogate is trained or read; the stage reads the stored cross-validation,
    stores why nothing is shown, and the report's section says so."""
    import json as _json
    from types import SimpleNamespace

    from pipeline.report.document import Doc
    from pipeline.report.quality import sensitivity
    from pipeline.study.sensitivity import stage_sensitivity

    r2 = {"derailment_coefficient": -0.23, "vertical_force_kN": -0.02, "wheel_load_reduction": -0.1,
          "wheelset_lateral_force_kN": -0.05, "overturning_coefficient": 0.1}  # fmt: skip
    cycles = [{"stage": "evaluated", "cycle": 3, "quality": {"r2": r2}, "surrogate_path": "no/such/file"}]
    meta = {}
    store = SimpleNamespace(cycles=lambda: cycles, set_meta=lambda k, v: meta.__setitem__(k, _json.dumps(v)),
                            get_meta=meta.get, root=tmp_path)  # fmt: skip
    study = SimpleNamespace(store=store, space=SimpleNamespace(names=["c1", "alpha"]))
    stored = stage_sensitivity(study)
    assert stored["metrics"] == {} and stored["left_out"] == r2 and stored["cycle"] == 3
    doc = Doc(tmp_path)
    sensitivity(SimpleNamespace(doc=doc, store=store, cycles=cycles))
    text = "".join(doc.html)
    assert "No sensitivity is shown" in text and "Q/P [-] (-0.23)" in text and "<img" not in text
    # a stored sensitivity of an earlier cycle is not shown as the final surrogate's
    doc = Doc(tmp_path)
    sensitivity(SimpleNamespace(doc=doc, store=store, cycles=[{**cycles[0], "cycle": 4}]))
    assert "No sensitivity is stored for the final cycle" in "".join(doc.html)
