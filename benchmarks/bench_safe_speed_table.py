"""Safe running speed against natural wind and curve radius, Jia et al. (2023) style.

For each radius (curves designed per speed group, ``tracks/curve_r{R}_jia_tbt3352.yaml``: cant
and transitions follow the train's speed group as in Jia et al. Table 2) and natural wind speed,
the highest train speed in [--speed-min, --speed-max] keeping BOTH of Jia et al.'s criteria:
unloading factor (Q0 − Q)/Q0 < 0.8 (here the wheel-load reduction ΔP/P̄, the same quantity per
wheelset) and derailment coefficient Q/P < 0.8; one bracketing search per criterion, the safe
speed the smaller answer. ``--train FILE`` runs the same table on a train
(``scenario.train=FILE``); ``--track-seeds 1,2,3`` judges every speed on those track realisations
(``--aggregate``, default max: every realisation must hold; ``quantile`` at ``--level``: an exceedance
probability; ``--sources``: the random inputs the seeds draw, the others as configured) instead of the
track file's one; ``--together`` judges both criteria in one search
(optimise.limits.AllOf: the worst of value / limit per run, so a quantile bounds the probability
that either breaks), ``--split-band`` adds each random source's band alone, ``--set`` overrides
the config (e.g. a turbulent wind).
Every search is cached in ``--cache`` (JSON lines), so a killed table resumes (rows are keyed by
MODEL_VERSION, so a model change never reuses them).

Usage: python benchmarks/bench_safe_speed_table.py [--config configs/curve.yaml]
       [--radii 4500,7000,9000] [--winds 15,20,25,30] [--train trains/...] [--workers 2]
       [--tolerance 10] [--track-seeds 1,2,3 [--aggregate max] [--level 0.9] [--sources track] [--split-band]]
       [--cells 7000:20,...] [--criteria U,Q] [--together] [--points 2] [--set a.b=c ...]
       [--cache runs/safe_speed_table.jsonl]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.runcache import RunCache  # noqa: E402
from optimise.limits import AllOf, Criterion  # noqa: E402
from optimise.speedlimit import SearchRequest, safe_speed  # noqa: E402
from pipeline.study.config import load  # noqa: E402
from sampling.executors import LocalPool  # noqa: E402
from sampling.realisations import RobustSpec  # noqa: E402
from sim.simulate import MODEL_VERSION  # noqa: E402
from sim.units import m_per_s  # noqa: E402

CRITERIA = (Criterion("wheel_load_reduction", 0.8), Criterion("derailment_coefficient", 0.8))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="configs/curve.yaml")
    ap.add_argument("--radii", default="4500,7000,9000")
    ap.add_argument("--winds", default="15,20,25,30")
    ap.add_argument("--train", default=None)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--tolerance", type=float, default=10.0, help="[km/h]")
    ap.add_argument("--speed-min", type=float, default=100.0, help="[km/h]")
    ap.add_argument("--speed-max", type=float, default=400.0, help="[km/h]")
    ap.add_argument("--track-seeds", default=None, help="comma-separated; default: the track file's realisation")
    ap.add_argument("--aggregate", default="max")
    ap.add_argument("--level", type=float, default=0.8, help="the quantile / cvar level")
    ap.add_argument("--split-band", action="store_true", help="each random source's band alone too")
    ap.add_argument("--sources", default=None, help="the random inputs a seed draws (track,wind,aero; default all)")
    ap.add_argument("--together", action="store_true", help="one search judging every criterion at once")
    ap.add_argument("--points", type=int, default=2, help="interior points per round (1: bisection)")
    ap.add_argument("--set", action="append", default=[], dest="sets", help="config override a.b=c")
    ap.add_argument("--cells", default=None, help="only these radius:wind cells, e.g. 7000:20,9000:20")
    ap.add_argument("--criteria", default="U,Q", help="U (unloading), Q (derailment) or both: U,Q")
    ap.add_argument("--floor-first", action="store_true", help="the lowest speed alone first (cheap where it fails)")
    ap.add_argument("--cache", default="runs/safe_speed_table.jsonl")
    a = ap.parse_args()
    robust = None
    if a.track_seeds:
        kw = {} if a.sources is None else {"sources": tuple(a.sources.split(","))}
        robust = RobustSpec(tuple(int(x) for x in a.track_seeds.split(",")), aggregate=a.aggregate, level=a.level, **kw)
    level = f" {a.level:g}" if a.aggregate in ("quantile", "cvar") else ""
    suffix = (
        ("" if robust is None else f"|seeds {a.track_seeds} {a.aggregate}{level}")
        + ("" if a.sources is None else f"|sources {a.sources}")
        + "".join(f"|{x}" for x in a.sets)
        + ("|split" if a.split_band else "")
        # a range other than the default one is another search (rows of the default keep their keys)
        + ("" if (a.speed_min, a.speed_max) == (100.0, 400.0) else f"|speeds {a.speed_min:g}-{a.speed_max:g}")
        + ("|floor first" if a.floor_first else "")
    )
    only = None if a.cells is None else {(int(r), float(w)) for r, w in (c.split(":") for c in a.cells.split(","))}
    wanted = dict(zip("UQ", CRITERIA, strict=True))
    criteria = [wanted[c] for c in a.criteria.split(",")]
    tags = a.criteria.split(",")
    if a.together and len(criteria) > 1:
        criteria, tags = [AllOf(tuple(criteria))], ["+".join(tags)]
    radii = [int(r) for r in a.radii.split(",")]
    winds = [float(w) for w in a.winds.split(",")]
    cache = RunCache(a.cache)
    done = cache.rows
    pool = LocalPool(a.workers)
    try:
        for r in radii:
            sets = [f"scenario.track=tracks/curve_r{r}_jia_tbt3352.yaml"]
            if a.train:
                sets.append(f"scenario.train={a.train}")
            sets += a.sets  # after the train, so they may set its cars
            sc = load(a.config, sets).experiment.build_scenario()
            for w in winds:
                if only is not None and (r, w) not in only:
                    continue
                for crit in criteria:
                    key = f"v{MODEL_VERSION}|{a.config}|{a.train}|{r}|{w:g}|{crit}{suffix}"
                    if key in done:
                        continue
                    t0 = time.perf_counter()
                    req = SearchRequest(crit, m_per_s(a.tolerance), points=a.points, robust=robust,
                                        split=a.split_band, floor_first=a.floor_first)  # fmt: skip
                    res = safe_speed(sc, req, wind_speed=w, speed_range=(m_per_s(a.speed_min), m_per_s(a.speed_max)),
                                     executor=pool)  # fmt: skip
                    row = {
                        "key": key,
                        "radius_m": r,
                        "wind_ms": w,
                        "criterion": str(crit),
                        "safe_kmh": res.safe_speed_kmh,
                        "unsafe_kmh": res.unsafe_speed_kmh,
                        "crossing_kmh": res.crossing_speed_kmh,
                        "band_kmh": res.band_kmh,
                        "band_parts": res.band_parts,
                        # where the criterion's metric peaked in the first failing run (which car, which wheelset)
                        "unsafe_where": next(
                            (
                                e.get("where")
                                for e in res.evaluations
                                if res.unsafe_speed_kmh is not None
                                and abs(e["speed_kmh"] - res.unsafe_speed_kmh) < 1e-6
                            ),
                            None,
                        ),
                        "simulations": len(res.evaluations),
                        "wall_s": time.perf_counter() - t0,
                    }
                    cache.add(row)
                    print(f"R {r} m, {w:g} m/s, {crit}: safe {row['safe_kmh']} km/h, crossing {row['crossing_kmh']}, "
                          f"band {row['band_kmh']}, parts {row['band_parts']}, at {row['unsafe_where']} "
                          f"({row['simulations']} points, {row['wall_s']:.0f} s)", flush=True)  # fmt: skip
    finally:
        pool.close()

    def fmt(v, unsafe):
        if v is None:
            return f"< {a.speed_min:g}"
        return f"≥ {a.speed_max:g}" if unsafe is None else f"{v:.0f}"

    what = (f"train {a.train}" if a.train else "single car") + (
        "" if robust is None else f", every speed on track seeds {a.track_seeds} ({a.aggregate} over them)"
    )
    print(f"\nsafe speed [km/h], {what}, criteria {a.criteria} (the binding one in brackets: U unloading, Q Q/P)")
    print("radius [m] | " + " | ".join(f"{w:g} m/s" for w in winds))
    for r in radii:
        cells = []
        for w in winds:
            if only is not None and (r, w) not in only:
                cells.append("")
                continue
            rows = [done[f"v{MODEL_VERSION}|{a.config}|{a.train}|{r}|{w:g}|{c}{suffix}"] for c in criteria]
            v = [(x["safe_kmh"] if x["safe_kmh"] is not None else -1.0, x) for x in rows]
            (val, row), tag = min(zip(v, tags, strict=True), key=lambda p: p[0][0])
            binding = (row.get("unsafe_where") or "").split(":")[0] if a.together else tag
            band = row.get("band_kmh")
            cross = row.get("crossing_kmh")
            extra = "" if cross is None or row["unsafe_kmh"] is None else f" x {cross:.0f}"
            extra += "" if not band else f" [{band[0]:.0f}-{band[1]:.0f}]"
            for src, part in (row.get("band_parts") or {}).items():
                pb = part.get("band_kmh")
                extra += f" {src} " + ("-" if pb is None else f"{pb[0]:.0f}-{pb[1]:.0f}")
            cells.append(f"{fmt(row['safe_kmh'], row['unsafe_kmh'])}{extra} ({binding})")
        print(f"{r} | " + " | ".join(cells))
    keys = {
        f"v{MODEL_VERSION}|{a.config}|{a.train}|{r}|{w:g}|{c}{suffix}"
        for r in radii for w in winds for c in criteria if only is None or (r, w) in only
    }  # fmt: skip
    mine = [done[k] for k in keys if k in done]
    n = 1 if robust is None else len(robust.track_seeds)
    print(f"{sum(x['simulations'] for x in mine)} points x {n} realisations, "
          f"{sum(x['wall_s'] for x in mine) / 60:.1f} min wall")  # fmt: skip


if __name__ == "__main__":
    main()
