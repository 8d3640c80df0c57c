"""Modes of the linearised exudyn vehicle against hand calculations and Kim's 2-D model."""

import json
import math
import subprocess
import sys

import pytest

from sim.analytic.kim2d import natural_frequencies
from sim.analytic.vehicle2d import load_vehicle2d
from sim.modes import vehicle_modes

from .conftest import CONFIGS, scenario

CALM = ("scenario.track.irregularity={kind: none}", "scenario.wind.scale=0")


def _find(modes, prefix):
    return next(m for m in modes if m["name"].startswith(prefix))


def test_car_body_bounce_matches_the_series_spring_estimate():
    sc = scenario(*CALM)
    v = sc.vehicle
    k_air = 4 * v.secondary.k2z
    p = v.primary
    k_pri = 8 * p.k0z * p.k1z / (p.k0z + p.k1z)
    k = 1 / (1 / k_air + 1 / k_pri)  # air springs in series with the primary springs
    f_hand = math.sqrt(k / v.carbody.mass) / (2 * math.pi)  # 0.670 Hz
    bounce = _find(vehicle_modes(sc), "car-body bounce")
    assert bounce["frequency_hz"] == pytest.approx(f_hand, rel=0.05)
    assert 0 < bounce["damping_ratio"] < 1


def test_ktx_sway_frequencies_agree_with_kims_2d_model():
    sc = scenario(*CALM, "scenario.vehicle=vehicles/ktx_power_car.yaml", "scenario.speed=300 km/h")
    modes = vehicle_modes(sc, max_hz=5)
    kim = natural_frequencies(load_vehicle2d(CONFIGS / "vehicles/ktx_power_car_2d.yaml").model())
    lower, upper = _find(modes, "car-body lower sway"), _find(modes, "car-body upper sway")
    # measured: upper sway 2.29 Hz vs Kim's 2.51 Hz, lower sway 0.67 Hz vs 0.94 Hz. The 3-D model
    # adds the bogie and primary compliance in series, and its wheelsets are held laterally only by
    # the wheel–rail contact (gravitational stiffness, creep), where Kim's quarter model clamps them
    # with k0l = 100 kN/mm: both of its frequencies are upper bounds.
    assert 0.85 * kim["roll_hz"] < upper["frequency_hz"] < kim["roll_hz"]
    assert 0.6 * kim["lateral_hz"] < lower["frequency_hz"] < kim["lateral_hz"]


@pytest.mark.slow
def test_modes_cli_json():
    res = subprocess.run(
        [
            sys.executable,
            "-c",
            "from pipeline.cli import main; main()",
            "modes",
            str(CONFIGS / "quick.yaml"),
            "--json",
            "--max-hz",
            "3",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stderr
    modes = json.loads(res.stdout)
    assert modes and all(set(m) == {"name", "frequency_hz", "damping_ratio"} for m in modes)
    assert any(m["name"].startswith("car-body yaw") for m in modes)
