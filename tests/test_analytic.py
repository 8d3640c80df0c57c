"""Closed-form models against hand calculations."""

import json
import math
import subprocess
import sys

import pytest

from sim.analytic.formulas import hosoi_critical, hosoi_lateral_friction, nadal, relative_wind, wind_force
from sim.analytic.kim2d import amplification, harmonic_unloading, natural_frequencies, static_unloading
from sim.analytic.vehicle2d import load_vehicle2d

from .conftest import CONFIGS

KTX = CONFIGS / "vehicles/ktx_power_car_2d.yaml"


@pytest.fixture(scope="module")
def q():
    return load_vehicle2d(KTX).model()


def test_nadal_65_deg_mu_04():
    # (tan 65° − 0.4)/(1 + 0.4 tan 65°) = (2.14451 − 0.4)/(1 + 0.85780) = 0.93902
    assert nadal(math.radians(65), 0.4) == pytest.approx(0.93902, abs=1e-5)


def test_hosoi_hand_calculation():
    # ψ = 10 mrad, N = 50 kN: κψ/N = 1030·50000^(-1/3)·0.01 = 0.27962;
    # f = 0.4·0.27962/(0.4^1.5 + 0.27962^1.5)^(1/1.5) = 0.20574; (2.14451 − f)/(1 + f·2.14451) = 1.34529
    assert hosoi_lateral_friction(0.4, 0.01, 5e4) == pytest.approx(0.20574, abs=1e-4)
    assert hosoi_critical(math.radians(65), 0.4, 0.01, 5e4) == pytest.approx(1.34529, abs=1e-4)
    # large attack angle: full friction, Nadal again
    assert hosoi_critical(math.radians(65), 0.4, 1.0, 5e4) == pytest.approx(nadal(math.radians(65), 0.4), abs=2e-3)


def test_wind_force_and_relative_wind():
    # KTX: 0.5·0.6·70.5·1.275·30² = 24 269.625 N
    assert wind_force(30.0, cy=0.6, area=70.5, density=1.275) == pytest.approx(24269.625, rel=1e-9)
    u, beta = relative_wind(20.0, math.pi / 2, 50.0)
    assert u == pytest.approx(math.hypot(20, 50)) and beta == pytest.approx(math.atan2(20, 50))


def test_static_unloading_matches_the_global_moment_balance(q):
    # summing the three roll equations: Pt·(d + h2 + h1u + h1l + h0) = (R_RV − R_LV)·e0,
    # and R_RV + R_LV = (m0 + m1 + m2)·g, so ΔQ/Q0 = Pt·H/(e0·W)
    pt = 10_000.0
    H = q.d + q.h2 + q.h1u + q.h1l + q.h0
    expected = pt * H / (q.e0 * (q.m0 + q.m1 + q.m2) * 9.81)
    r = static_unloading(q, pt)
    assert r["unloading_ratio"] == pytest.approx(expected, rel=1e-9)
    assert r["wheel_forces_N"]["lateral"] == pytest.approx(pt, rel=1e-9)


def test_no_wind_no_unloading_and_wind_direction_symmetry(q):
    assert static_unloading(q, 0.0)["unloading_ratio"] == pytest.approx(0.0, abs=1e-12)
    a, b = static_unloading(q, 8000.0), static_unloading(q, -8000.0)
    assert a["signed_unloading_ratio"] == pytest.approx(-b["signed_unloading_ratio"], rel=1e-12)
    # a curve's lateral acceleration in the wind direction adds to the unloading
    assert static_unloading(q, 8000.0, lateral_acceleration=0.5)["unloading_ratio"] > a["unloading_ratio"]


def test_frequencies_formula(q):
    A, B, C = 2 * q.k2l / q.m2, 2 * q.k2l * q.h2**2 / q.I2, 2 * q.k2v * q.e2**2 / q.I2
    f = natural_frequencies(q)
    w1, w2 = 2 * math.pi * f["lateral_hz"], 2 * math.pi * f["roll_hz"]
    assert w1**2 + w2**2 == pytest.approx(A + B + C, rel=1e-12)  # trace
    assert w1**2 * w2**2 == pytest.approx(A * C, rel=1e-12)  # determinant
    assert w1 < w2


def test_resonance_peak_at_the_natural_frequency(q):
    fn = natural_frequencies(q)["lateral_hz"]
    ratios = [amplification(f, fn, 0.1)[0] for f in (0.5 * fn, 0.98 * fn, fn, 1.02 * fn, 2 * fn)]
    assert ratios[2] == pytest.approx(1 / (2 * 0.1), rel=1e-9)
    assert max(ratios) in ratios[1:4]
    near = harmonic_unloading(q, 10_000.0, 1000.0, fn, 0.1)["unloading_ratio"]
    far = harmonic_unloading(q, 10_000.0, 1000.0, 3 * fn, 0.1)["unloading_ratio"]
    assert near > far


@pytest.mark.slow
def test_cli_json_keys():
    def run(*a):
        res = subprocess.run(
            [sys.executable, "-c", "from pipeline.cli import main; main()", "analytic", *a, "--json"],
            capture_output=True,
            text=True,
            timeout=60,
        )
        assert res.returncode == 0, res.stderr
        return json.loads(res.stdout)

    u = run("unloading", "--vehicle", str(KTX), "--wind-speed", "40")
    assert set(u["wheel_forces_N"]) == {"right_vertical", "left_vertical", "lateral"} and 0 < u["unloading_ratio"] < 1
    assert set(run("frequencies", "--vehicle", str(KTX))) == {"lateral_hz", "roll_hz"}
    h = run("harmonic", "--vehicle", str(KTX), "--mean-wind", "45", "--fluctuation", "4.5", "--frequency", "0.5")
    assert {"unloading_ratio", "amplitude_ratio"} <= set(h)
    n = run("nadal", "--flange-angle", "65", "--friction", "0.4")
    assert n["critical_derailment_coefficient"] == pytest.approx(0.939, abs=1e-3)
