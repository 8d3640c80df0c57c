"""Sperling's ride index (GB/T 5599): the formula on known signals, and the vehicle's ride on track."""

import numpy as np
import pytest

from sim.ride import floor_accelerations, sperling_index, sperling_weighting

from .conftest import scenario
from .reference import sperling_sine


@pytest.mark.parametrize("direction", ["lateral", "vertical"])
@pytest.mark.parametrize("f", [1.0, 4.0, 8.0, 30.0])
def test_a_sine_reads_the_published_formula(direction, f):
    """W = 7.08 (A³ F(f) / f)^0.1 with A in g and GB/T 5599's F(f), for a harmonic of known amplitude."""
    rate, amp = 255.0, 0.4
    t = np.arange(0.0, 10.0, 1.0 / rate)
    a_g = amp / 9.81
    expected = 7.08 * (a_g**3 * float(sperling_weighting(f, direction)) / f) ** 0.1
    assert sperling_sine(amp, f, direction) == pytest.approx(expected, rel=1e-12)
    assert sperling_index(amp * np.sin(2 * np.pi * f * t), rate, direction) == pytest.approx(expected, rel=1e-6)


def test_weighting_is_continuous_at_its_knees_and_lines_combine_as_tenth_powers():
    # F(f) meets itself where its pieces change (GB/T 5599: 5.9 and 20 Hz vertical, 5.4 and 26 Hz
    # lateral), within the 5 % its rounded coefficients leave (0.8·5.4² = 23.3 against 650/5.4² = 22.3)
    for d, knees in (("vertical", (5.9, 20.0)), ("lateral", (5.4, 26.0))):
        for k in knees:
            lo, hi = sperling_weighting([k - 1e-9, k + 1e-9], d)
            assert lo == pytest.approx(hi, rel=0.05)
    rate = 255.0
    t = np.arange(0.0, 5.0, 1.0 / rate)
    two = 0.3 * np.sin(2 * np.pi * 2.0 * t) + 0.2 * np.sin(2 * np.pi * 10.0 * t)
    w1, w2 = sperling_sine(0.3, 2.0, "lateral"), sperling_sine(0.2, 10.0, "lateral")
    assert sperling_index(two, rate, "lateral") == pytest.approx((w1**10 + w2**10) ** 0.1, rel=1e-6)


def test_floor_point_kinematics():
    acc = np.zeros((3, 6))
    acc[:, 5] = 2.0  # yaw acceleration [rad/s²]
    acc[:, 3] = 1.0  # roll acceleration
    acc[:, 4] = 0.5  # pitch acceleration
    ay, az = floor_accelerations(acc, 8.75, -0.5)
    assert ay == pytest.approx(2.0 * 8.75 + 0.5) and az == pytest.approx(-0.5 * 8.75)


def test_a_rougher_track_rides_worse():
    """The same car on the same realisation with every irregularity amplitude doubled: both of
    Sperling's indices grow (no wind, smooth start)."""
    from sim.simulate import simulate

    calm = ("scenario.wind.scale=0", "scenario.solver.end_time=3 s", "scenario.track.fade_in_length=20 m")
    mild = simulate(scenario(*calm, "scenario.track.irregularity.amplitude_scale=0.5"))
    rough = simulate(scenario(*calm, "scenario.track.irregularity.amplitude_scale=2.0"))
    for k in ("sperling_lateral", "sperling_vertical"):
        assert 0.5 < mild.metrics[k] < rough.metrics[k] < 5.0
