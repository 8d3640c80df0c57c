"""Physical facts the vehicle model must reproduce (the paper's checks and more).

Each test runs the real exudyn model for a few simulated seconds (about 0.3 s wall per
simulated second at h = 2 ms).
"""

import numpy as np
import pytest

from sim.simulate import simulate

from .conftest import scenario

pytestmark = pytest.mark.slow  # every test here runs the vehicle model for seconds

SMOOTH = "scenario.track=tracks/straight_smooth.yaml"
NO_WIND = "scenario.wind=loads/no_wind.yaml"
G = 9.81


def run(*overrides, end="2 s", design=None):
    sc = scenario(*overrides, f"scenario.solver.end_time={end}")
    r = simulate(sc, design, history=True)
    assert r.status == "ok", r.reason
    return sc, r


def _mass(sc):
    v = sc.vehicle
    return v.carbody.mass + 2 * v.bogie.mass + 4 * v.wheelset.mass


def test_static_weight_balance_and_symmetry():
    sc, r = run(SMOOTH, NO_WIND, end="1 s")
    h = r.history
    late = h["t"] > 0.5
    P, Q = h["P"][:, late], h["Q"][:, late]
    assert P.sum(axis=0).mean() == pytest.approx(_mass(sc) * G, rel=1e-4)
    np.testing.assert_allclose(P[0::2], P[1::2], rtol=1e-6)  # left = right
    assert np.abs(Q.sum(axis=0)).max() < 1.0  # no net lateral force [N]
    assert r.static_wheel_load_kN == pytest.approx(_mass(sc) * G / 8e3, rel=1e-9)


def test_steady_side_force_is_balanced_by_the_rails():
    """Paper's check 1: constant side force on a smooth straight track."""
    side = 50.744e3
    sc, r = run(SMOOTH, NO_WIND, "scenario.wind.side_force=50744 N", "scenario.wind.ramp_time=0.5 s", end="8 s")
    h = r.history
    steady = h["t"] > 3.0  # averages out the slow (~0.3 Hz) car-body sway
    total_q = h["Q"][:, steady].sum(axis=0).mean()
    assert total_q == pytest.approx(-side, rel=0.02)  # equal and opposite
    assert h["P"][:, steady].sum(axis=0).mean() == pytest.approx(_mass(sc) * G, rel=1e-3)


def test_sine_vertical_irregularity_gives_1_hz_wheelset_motion():
    """Paper's check 2: A = 0.5 mm, λ = 97.2 m at 97.2 m/s -> 1 Hz vertical motion."""
    sc, r = run("scenario.track=tracks/straight_sine.yaml", NO_WIND, "scenario.speed=349.92 km/h", end="8 s")
    h = r.history
    t = h["t"]
    sel = t > 3.0
    for z in h["wheelset_vertical"]:
        zz = z[sel] - z[sel].mean()
        spec = np.abs(np.fft.rfft(zz * np.hanning(zz.size)))
        f = np.fft.rfftfreq(zz.size, t[1] - t[0])
        assert f[np.argmax(spec[1:]) + 1] == pytest.approx(1.0, abs=0.15)
        assert zz.std() * np.sqrt(2) == pytest.approx(0.5e-3, rel=0.15)  # follows the rail


def test_wind_from_the_other_side_mirrors_the_result():
    """Mirror symmetry to the solver's accuracy: the two runs differ by the Newton tolerance
    (3e-5 N at 1e-8), and the second wheelset's flange contact, reached at 0.6 s with free spins,
    amplifies that difference about 10⁵ times (measured 5.8 N at 1e-8, 57 N at 1e-4): 30 N is
    0.05 % of the static wheel load, where a sign or side error in the model shows kN."""
    tight = ("scenario.solver.relative_tolerance=1e-8", "scenario.solver.absolute_tolerance=1e-8")
    ov = (SMOOTH, "scenario.wind.ramp_time=0.5 s", *tight)
    _, right = run(*ov, "scenario.wind.from_side=right", end="2 s")
    _, left = run(*ov, "scenario.wind.from_side=left", end="2 s")
    hr, hl = right.history, left.history
    np.testing.assert_allclose(hr["P"][0::2], hl["P"][1::2], rtol=0.0, atol=30.0)
    np.testing.assert_allclose(hr["Q"][0::2], -hl["Q"][1::2], rtol=0.0, atol=30.0)
    for k, v in right.metrics.items():
        assert left.metrics[k] == pytest.approx(v, rel=1e-3, abs=1e-4)


def test_doubling_the_side_force_raises_unloading():
    base = ("scenario.wind.ramp_time=0.5 s",)
    _, one = run(*base, end="2 s")
    _, two = run(*base, "scenario.wind.side_force=101488 N", end="2 s")
    assert two.metrics["wheel_load_reduction"] > 1.5 * one.metrics["wheel_load_reduction"] - 0.05
    assert two.metrics["en14067_unloading"] > one.metrics["en14067_unloading"]
    assert two.metrics["wheelset_lateral_force_kN"] > one.metrics["wheelset_lateral_force_kN"]
    # the flange-climb margin (Hosoi-modified Nadal limit minus Q/P) is positive at the paper's load
    # and shrinks (at twice the side force the leading bogie's leeward wheels reach the limit)
    assert one.metrics["nadal_margin"] > 0
    assert two.metrics["nadal_margin"] < one.metrics["nadal_margin"]


def test_same_config_and_seed_give_identical_histories():
    _, a = run(end="1 s")
    _, b = run(end="1 s")
    np.testing.assert_array_equal(a.history["P"], b.history["P"])
    _, c = run("scenario.track.irregularity.seed=99", end="1 s")
    assert not np.allclose(a.history["P"], c.history["P"])


def test_no_hunting_on_the_benchmark_at_350_kmh():
    """Lateral wheelset motion stays small and does not grow (smooth track, no wind,
    a lateral kick from a short alignment irregularity is the only excitation)."""
    _, r = run(NO_WIND, end="4 s")
    y = np.abs(r.history["wheelset_lateral"])
    t = r.history["t"]
    assert y.max() < 3e-3
    assert y[:, t > 3].max() <= 1.5 * y[:, (t > 1) & (t < 2)].max() + 1e-4


def test_an_overturning_wind_stops_the_run_with_wheel_lift():
    """Three times the paper's loads unload the windward wheels completely (D = 1) and lift them a
    few mm, short of the 28 mm flange height, so a 2 mm limit is set here. (Twice the loads unload
    them too, but with the contact geometry over the wheelset roll the front bogie's wheels hop
    less than 1 mm there, held by the leeward flanges.)"""
    sc = scenario("scenario.wind.scale=3.0", "scenario.solver.end_time=4 s", "scenario.solver.max_wheel_lift=2 mm")
    r = simulate(sc)
    assert r.status == "wheel_lift" and "off its rail" in r.reason
    assert r.metrics["overturning_coefficient"] > 0.9  # metrics up to the stop are kept


def test_a_failing_design_is_reported_not_raised():
    sc = scenario(SMOOTH, "scenario.wind.scale=40", "scenario.wind.ramp_time=0.2 s", "scenario.solver.end_time=2 s")
    r = simulate(sc)
    assert r.status in ("flange_climb", "wheel_lift", "diverged", "solver_failed")
    assert r.reason


def test_a_gust_raises_unloading_over_the_steady_wind_of_the_same_mean():
    gust = "scenario.wind.history={kind: gust, peak_speed: 25 m/s, start_time: 2.5 s, rise_time: 1 s, hold_time: 1.5 s}"
    _, steady = run(SMOOTH, end="5 s")
    _, gusty = run(SMOOTH, gust, end="5 s")
    for k in ("wheel_load_reduction", "en14067_unloading", "overturning_coefficient", "wheelset_lateral_force_kN"):
        assert gusty.metrics[k] > 1.3 * steady.metrics[k], k


def test_harmonic_wind_at_the_sway_frequency_beats_off_resonance():
    """Lower sway of the benchmark vehicle: 0.59 Hz (crosswind modes); 3 Hz is far above both sways."""

    def roll_response(freq):
        h = f"scenario.wind.history={{kind: harmonic, amplitude: 5 m/s, frequency: {freq} Hz}}"
        _, r = run(SMOOTH, h, "scenario.wind.ramp_time=1 s", end="9 s")
        t, roll = r.history["t"], r.history["carbody_roll"]
        return roll[t > 4].std()

    assert roll_response(0.59) > 2.0 * roll_response(3.0)


def test_a_released_system_leaves_nothing_behind_in_the_worker():
    """exudyn's C++ system holds the Python pre-step function and the function holds the system, a
    cycle the garbage collector cannot see: without sim.model.release every run's system and its
    sensor data stayed in a worker (9.7 GB after 360 runs). Released, the pre-step function is
    collected; not released, it is not."""
    import gc
    import weakref

    from sim.model import build, release, solver_settings

    sc = scenario("scenario.solver.end_time=0.1 s")
    alive = {}
    for rel in (False, True):
        b = build(sc)
        b.mbs.SolveDynamic(solver_settings(sc))
        ref = weakref.ref(b.keep_alive[-1])
        if rel:
            release(b)
        del b
        gc.collect()
        alive[rel] = ref() is not None
    assert alive == {False: True, True: False}


def test_a_solution_carries_what_post_processing_needs_after_the_system_is_freed():
    """The solver step returns a typed Solution read before the exudyn system is released; post-
    processing it afterwards gives simulate's own result, and its states obey the weight balance:
    the wheels carry the vehicle's weight and the car body's vertical acceleration dies out."""
    from sim.model import build, release
    from sim.simulate import _post_process
    from sim.solution import solve

    sc = scenario(SMOOTH, NO_WIND, "scenario.solver.end_time=1 s")
    built = build(sc)
    sol = solve(built, sc)
    release(built)
    assert sol.stop is None and sol.solver_ok and sol.simulated_time_s == pytest.approx(1.0)
    n = sol.t.size
    assert sol.wheelset_q.shape == (4, n, 6) and sol.carbody_a.shape == (1, n, 6) and sol.bogie_q.shape == (2, n, 6)
    late = sol.t > 0.5
    assert sol.forces["P"][:, late].sum(axis=0).mean() == pytest.approx(_mass(sc) * G, rel=1e-4)
    assert np.abs(sol.carbody_a[0, late, 2]).max() < 0.05  # [m/s²]: at rest vertically
    direct = simulate(sc)
    post = _post_process(sol, sc, history=False)
    assert post["metrics"] == direct.metrics and post["max_location"] == direct.max_location
