"""`crosswind safe-speed` and `crosswind cwc`: speed limits under crosswind from simulations.

Inputs at the edge are km/h and m/s (labelled); the searches in :mod:`optimise.speedlimit`
work in SI. The characteristic wind curve is written as JSON, CSV and a PNG plot.
"""

from __future__ import annotations

import json
import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from optimise.limits import criteria_from
from optimise.speedlimit import SearchRequest, characteristic_wind_curve, safe_speed
from pipeline.errors import ConfigError
from pipeline.study.opening import executor_for
from pipeline.study.schema import Loaded
from sampling.realisations import RealisationError, RobustSpec
from sim.units import m_per_s


def robust_spec(
    track_seeds: str | None, aggregate: str, level: float = 0.8, sources: str | None = None
) -> RobustSpec | None:
    """The searches' realisations from the CLI: ``track_seeds`` "1,2,3" (None: the track as
    configured), the aggregate over them (``level``: the cvar and quantile level) and the random
    inputs a seed draws (``sources`` "track,wind,aero"; None: all)."""
    if track_seeds is None:
        if sources is not None:
            raise ConfigError(f"--sources {sources!r}: give --track-seeds too (the realisations the sources draw)")
        return None
    try:
        seeds = tuple(int(x) for x in track_seeds.split(",") if x.strip())
    except ValueError:
        raise ConfigError(f"--track-seeds: {track_seeds!r} is not a comma-separated list of integers") from None
    kw = {} if sources is None else {"sources": tuple(x.strip() for x in sources.split(",") if x.strip())}
    try:
        return RobustSpec(track_seeds=seeds, aggregate=aggregate, level=level, **kw)
    except RealisationError as exc:  # its message starts with the field it refuses
        field = str(exc).split(" ", 1)[0]
        option = {"aggregate": "--aggregate", "level": "--level", "sources": "--sources"}.get(field, "--track-seeds")
        raise ConfigError(f"{option}: {exc}") from None


@dataclass(frozen=True)
class SpeedSearch:
    """A speed search as the CLI asks for it: the criterion (``metric`` and ``limit``, comma separated:
    every one of them, :func:`optimise.limits.criteria_from`), the curve ``radius_m`` [m] (None: the
    track as configured), the design (a file or 'benchmark'), the realisations and the band split, and
    where it runs (``workers``, a Dask ``scheduler``)."""

    metric: str = "en14067_unloading"
    limit: str = "0.9"
    radius_m: float | None = None
    design: str = "benchmark"
    robust: RobustSpec | None = None
    split: bool = False
    floor_first: bool = False
    workers: int | None = None
    scheduler: str | None = None

    def request(self, loaded: Loaded, tolerance: float, points: int) -> SearchRequest:
        """The search's own request (SI): the design read against ``loaded``'s design space."""
        space = loaded.experiment.design_space_obj()
        return SearchRequest(
            criterion=criteria_from(self.metric, str(self.limit)),
            tolerance=tolerance,
            radius=self.radius_m,
            design_si=space.to_si(space.read_design(self.design)),
            points=points,
            robust=self.robust,
            split=self.split,
            floor_first=self.floor_first,
        )


def run_safe_speed(
    loaded: Loaded,
    ask: SpeedSearch,
    *,
    wind_speed_ms: float,
    speed_range_kmh: tuple[float, float],
    tolerance_kmh: float,
) -> dict:
    """Highest train speed [km/h] meeting the criterion at the given natural wind [m/s] (judged over the
    realisations asked for, if any; the band per random source too when split)."""
    exp = loaded.experiment
    ex = executor_for(exp.sampling, ask.workers, ask.scheduler)
    try:
        res = safe_speed(
            exp.build_scenario(),
            ask.request(loaded, m_per_s(tolerance_kmh), points=max(1, getattr(ex, "workers", 2))),
            wind_speed=wind_speed_ms,
            speed_range=(m_per_s(speed_range_kmh[0]), m_per_s(speed_range_kmh[1])),
            executor=ex,
        )
    finally:
        getattr(ex, "close", lambda: None)()
    return {**res.to_dict(), "wind_loads": loaded.wind_basis()}


def run_cwc(
    loaded: Loaded,
    ask: SpeedSearch,
    *,
    train_speeds_kmh: list[float],
    wind_range_ms: tuple[float, float],
    tolerance_ms: float,
    out_dir: Path,
) -> dict:
    """Characteristic wind curve: critical natural wind [m/s] per train speed [km/h] (judged over the
    realisations asked for, if any; each band per random source too when split); writes cwc.json,
    cwc.csv and cwc.png to ``out_dir``."""
    exp = loaded.experiment
    sc = exp.build_scenario()
    ex = executor_for(exp.sampling, ask.workers, ask.scheduler)
    try:
        res = characteristic_wind_curve(
            sc,
            ask.request(loaded, tolerance_ms, points=1),
            train_speeds=[m_per_s(v) for v in train_speeds_kmh],
            wind_range=wind_range_ms,
            executor=ex,
        )
    finally:
        getattr(ex, "close", lambda: None)()
    out_dir.mkdir(parents=True, exist_ok=True)
    res = res.to_dict()
    res["wind"] = sc.wind.name
    res["wind_loads"] = loaded.wind_basis()
    res["vehicle"] = sc.vehicle.name
    res["track"] = sc.track.name
    res["wind_angle_deg"] = float(np.degrees(sc.wind.wind_angle))
    (out_dir / "cwc.json").write_text(json.dumps(res, indent=2))
    import pandas as pd

    pd.DataFrame([{k: v for k, v in p.items() if k != "runs"} for p in res["points"]]).to_csv(
        out_dir / "cwc.csv", index=False
    )
    res["plot"] = str(plot_cwc(res, out_dir / "cwc.png", wind_range_ms))
    res["files"] = [str(out_dir / "cwc.json"), str(out_dir / "cwc.csv")]
    return res


def plot_cwc(res: dict, path: Path, wind_range: tuple[float, float]) -> Path:
    """Critical wind speed against train speed, with the searched range and the open ends marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pts = res["points"]
    v = [p["speed_kmh"] for p in pts]
    w = [p["critical_wind_ms"] for p in pts]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    found = [(a, b) for a, b in zip(v, w, strict=True) if b is not None]
    if found:
        ax.plot(*zip(*found, strict=True), "o-", color="C0", label=f"critical wind ({res['criterion']})")
    for p in pts:
        if p["first_failing_wind_ms"] is not None and p["critical_wind_ms"] is not None:
            ax.vlines(p["speed_kmh"], p["critical_wind_ms"], p["first_failing_wind_ms"], color="C0", lw=3, alpha=0.3)
        mid = p.get("crossing_wind_ms")
        if mid is not None and p["first_failing_wind_ms"] is not None:
            ax.plot(p["speed_kmh"], mid, "x", color="C1", ms=7)
        if p.get("band_ms"):
            lo, hi = p["band_ms"]
            mid = mid if mid is not None else lo
            err = [[max(mid - lo, 0.0)], [max(hi - mid, 0.0)]]
            ax.errorbar(p["speed_kmh"], mid, yerr=err, color="C1", capsize=4, lw=1)
        if p["first_failing_wind_ms"] is None:
            ax.plot(p["speed_kmh"], wind_range[1], "^", color="C2")
        if p["critical_wind_ms"] is None:
            ax.plot(p["speed_kmh"], wind_range[0], "v", color="C3")
    ax.axhspan(0, wind_range[0], color="0.9", label="below the searched range")
    ax.set_xlabel("train speed [km/h]")
    ax.set_ylabel(f"critical natural wind speed at {res['wind_angle_deg']:.0f}° to the track [m/s]")
    where = "straight track" if res["radius_m"] is None else f"curve R {res['radius_m']:g} m"
    if res.get("realisations"):
        rs = res["realisations"]
        drawn = "/".join(rs.get("sources") or ["track"])
        level = f"{rs['level']:g}-" if rs.get("level") is not None else ""
        where += f", {level}{rs['aggregate']} over realisation seeds {rs['track_seeds']} ({drawn})"
    bands = "\norange x: the limit crossed (linear between the bracket's ends)" + (
        ", with its 90 % bootstrap band over the seeds" if any(p.get("band_ms") for p in pts) else ""
    )
    ax.set_title(
        "\n".join(
            textwrap.wrap(
                f"Characteristic wind curve: {res['vehicle']}; {where}; wind loads "
                f"{res['wind_loads']['basis']} ({Path(res['wind_loads']['file']).name})",
                90,
            )
        )
        + f"\nblue: highest wind that held, bar = bracket left by the search{bands}",
        fontsize=8,
    )
    ax.set_ylim(0, wind_range[1] * 1.08)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
