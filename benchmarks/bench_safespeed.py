"""Cost of a safe-speed search: simulations, rounds and wall time of
`optimise.speedlimit.safe_speed` on the quick config with the assumed coefficient table.

Prints the safe speed found, the number of simulations and rounds, the wall time, the
median wall time per simulation in the workers, and how many runs the full-unloading stop
cut short.

Usage: python benchmarks/bench_safespeed.py [--config configs/quick.yaml] [--wind 25] [--workers 2]
       [--tolerance 10] [--radius R] [--set dotted.path=value ...]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from optimise.limits import Criterion  # noqa: E402
from optimise.speedlimit import SearchRequest, safe_speed  # noqa: E402
from pipeline.study.config import load  # noqa: E402
from sampling.executors import LocalPool  # noqa: E402
from sim.units import m_per_s  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default=str(ROOT / "configs/quick.yaml"))
    ap.add_argument("--wind", type=float, default=25.0, help="natural wind speed [m/s]")
    ap.add_argument("--radius", type=float, default=None, help="curve radius [m]")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--tolerance", type=float, default=10.0, help="[km/h]")
    ap.add_argument("--set", action="append", default=None)
    args = ap.parse_args()
    sets = args.set or [
        "scenario.track=tracks/straight_smooth.yaml",
        "scenario.wind=loads/crh380a_aero_assumed.yaml",
        "scenario.solver.end_time=4 s",
    ]
    sc = load(args.config, sets).experiment.build_scenario()
    ex = LocalPool(args.workers, timeout_s=900)
    t0 = time.perf_counter()
    req = SearchRequest(Criterion("en14067_unloading", 0.9), m_per_s(args.tolerance), radius=args.radius,
                        points=args.workers)  # fmt: skip
    r = safe_speed(sc, req, wind_speed=args.wind, speed_range=(m_per_s(100), m_per_s(400)), executor=ex)
    wall = time.perf_counter() - t0
    ev = r.evaluations
    per = [e["wall_time_s"] for e in ev if e["wall_time_s"]]
    cut = [e for e in ev if e["status"] == "unloaded"]
    print(f"config {args.config} {sets}; wind {args.wind} m/s, radius {args.radius}, {args.workers} workers")
    print(
        f"safe speed {r.safe_speed_kmh:.1f} km/h (fails at {r.unsafe_speed_kmh}) with {len(ev)} simulations "
        f"in {wall:.1f} s wall; median {statistics.median(per):.2f} s per simulation; "
        f"{len(cut)} stopped early at full unloading"
    )


if __name__ == "__main__":
    main()
