"""Crosswind loads: coefficients with the relative wind, time histories, and the vehicle's
response to them."""

import math

import numpy as np
import pytest

from sim.modes import vehicle_modes
from sim.simulate import simulate
from sim.wind import aero_loads, loads_at, steady_loads, wind_speed

from .conftest import CONFIGS, scenario

AERO = "scenario.wind=loads/crh380a_aero_assumed.yaml"
SMOOTH = "scenario.track=tracks/straight_smooth.yaml"


def test_coefficients_at_the_cfd_condition_give_the_papers_load_table():
    table = scenario()
    sc = scenario(AERO)
    f, m = loads_at(sc.wind, 10.0, train_speed=sc.speed, cg_height=sc.vehicle.carbody.cg_height)
    f0, m0 = steady_loads(table.wind)
    np.testing.assert_allclose(f, f0, rtol=1e-3, atol=1.0)
    np.testing.assert_allclose(m, m0, rtol=1e-3, atol=1.0)


def test_relative_wind_yaw_angle_and_mirror():
    sc = scenario(AERO)
    v = sc.speed
    _, _, beta = aero_loads(sc.wind, 15.0, v)
    assert beta == pytest.approx(math.atan(15.0 / v), rel=1e-9)  # square to the track: tan β = w/v
    head_on = sc.wind.model_copy(update={"wind_angle": 0.0})
    f, m, beta0 = aero_loads(head_on, 15.0, v)
    assert beta0 == pytest.approx(0.0, abs=1e-6) and f[1] == pytest.approx(0.0, abs=1e-6)
    # stronger wind: larger yaw angle and side force; wind from the left mirrors y and the y-moments
    f30, m30, b30 = aero_loads(sc.wind, 30.0, v)
    f15, m15, _ = aero_loads(sc.wind, 15.0, v)
    assert b30 > beta and f30[1] > 2.0 * f15[1]
    left = sc.wind.model_copy(update={"from_side": "left"})
    fl, ml, _ = aero_loads(left, 30.0, v)
    np.testing.assert_allclose(fl, f30 * [1, -1, 1])
    np.testing.assert_allclose(ml, m30 * [-1, 1, -1])
    # on a curve turning left the wind from the right comes more from behind: yaw angle grows
    _, _, b_turn = aero_loads(sc.wind, 30.0, v, heading=0.3)
    assert b_turn > b30


def test_moment_reference_height_moves_the_side_force_to_the_cg():
    sc = scenario(AERO)
    a = sc.wind.aero.model_copy(update={"moment_reference_height": 0.0})  # moments about rail level
    wind = sc.wind.model_copy(update={"aero": a})
    h = sc.vehicle.carbody.cg_height
    f, m_cg, _ = aero_loads(wind, 15.0, sc.speed, cg_height=h)
    _, m_ref, _ = aero_loads(sc.wind, 15.0, sc.speed)
    # M_cg = M_rail + (p_rail − p_cg) × F: the side force at rail level rolls the body to windward
    assert m_cg[0] == pytest.approx(m_ref[0] + h * f[1], rel=1e-9)


def test_gust_history_and_position_timing():
    sc = scenario(
        "scenario.wind.history.kind=gust",
        "scenario.wind.history.mean_speed=15 m/s",
        "scenario.wind.history.peak_speed=30 m/s",
        "scenario.wind.history.start_time=3 s",
        "scenario.wind.history.rise_time=1 s",
        "scenario.wind.history.hold_time=6 s",
    )
    w = sc.wind
    assert wind_speed(w, 2.9) == pytest.approx(15.0)
    assert wind_speed(w, 3.5) == pytest.approx(22.5)  # half-way up the 1 − cos rise
    assert wind_speed(w, 6.0) == pytest.approx(30.0)
    assert wind_speed(w, 3.5, gust_start=3.5) == pytest.approx(15.0)


def _unloading(r):
    """EN 14067-6 unloading ΔQ/Q0 of the more unloaded bogie against time."""
    P = r.history["P"]
    p_st = r.static_wheel_load_kN * 1e3
    sides = [P[0:4:2].sum(0), P[1:4:2].sum(0), P[4:8:2].sum(0), P[5:8:2].sum(0)]
    return 1.0 - np.min(sides, axis=0) / 2.0 / p_st


def _run(*sets, end):
    sc = scenario(SMOOTH, f"scenario.solver.end_time={end}", *sets)
    r = simulate(sc, history=True)
    assert r.status == "ok", r.reason
    return r


@pytest.mark.slow
def test_gust_unloads_more_than_the_steady_wind_of_the_same_mean():
    # a gust to 21 m/s doubles the loads ((21/15)^2 = 1.96); at 25 m/s (x2.8) the front bogie,
    # which carries most of the head car's side force, climbs its leeward flange on smooth track
    steady = _run("scenario.wind.history.mean_speed=15 m/s", end="6 s")
    gust = _run(
        "scenario.wind.history.kind=gust",
        "scenario.wind.history.mean_speed=15 m/s",
        "scenario.wind.history.peak_speed=21 m/s",
        "scenario.wind.history.start_time=2.5 s",
        "scenario.wind.history.hold_time=2 s",
        end="6 s",
    )
    assert gust.metrics["en14067_unloading"] > 1.5 * steady.metrics["en14067_unloading"]
    assert gust.max_location["en14067_unloading"]["time_s"] > 2.5  # during the gust, not the ramp


@pytest.mark.slow
def test_harmonic_wind_at_the_sway_frequency_resonates():
    sc = scenario(SMOOTH, "scenario.wind.scale=0")
    sway = next(m for m in vehicle_modes(sc, max_hz=3) if m["name"].startswith("car-body lower sway"))
    f_n = sway["frequency_hz"]
    amp = {}
    for f in (0.25 * f_n, f_n, 2.5 * f_n):
        r = _run(
            "scenario.wind.history.kind=harmonic",
            "scenario.wind.history.amplitude=2 m/s",
            f"scenario.wind.history.frequency={f:.4f} Hz",
            "scenario.wind.scale=0.5",  # half the paper's load: the leading wheelsets stay off their flanges
            end="14.5 s",
        )
        u = _unloading(r)
        late = r.history["t"] > 7.0
        amp[f] = u[late].max() - u[late].min()
    # the linear response (measured: 0.073 / 0.156 / 0.070 at 0.25, 1 and 2.5 f_n; under the full load
    # the flange impacts of the leading wheelset answer the 1.5 Hz forcing too, 0.47 there)
    # single-mode estimate: amplification 1/(2ζ) ≈ 1.9 at resonance (ζ ≈ 0.26), ≈ 1 well below it
    # and smaller above it (the car body's other modes, up to the 1.7 Hz yaw, keep it from vanishing)
    assert amp[f_n] > 1.3 * amp[0.25 * f_n]
    assert amp[f_n] > 1.3 * amp[2.5 * f_n]


def test_paper_table_read_with_x_along_the_flow_puts_the_side_force_ahead_of_the_cg():
    """The paper prints its table with x along the relative flow (inlet velocity +x, drag > 0):
    mapped into x-forward wind axes, pitch and yaw change sign, side, lift and roll keep theirs,
    and the head car's side force acts 7.4 m ahead of its centre of gravity (M_z = x·F_y)."""
    w = scenario().wind
    assert w.table_axes == "x_with_flow"
    f, m = steady_loads(w)
    printed = w.model_copy(update={"table_axes": "x_forward"})
    f0, m0 = steady_loads(printed)
    np.testing.assert_array_equal(f, f0)
    np.testing.assert_array_equal(m, m0 * [1, -1, -1])
    assert m[2] / f[1] == pytest.approx(376525 / 50744, rel=1e-9) and m[2] / f[1] > 7.0
    # the mapping is a mirror: applying it twice gives the table back
    from sim.wind import table_in_wind_axes

    once = table_in_wind_axes(w)
    names = ("side_force", "lift_force", "roll_moment", "pitch_moment", "yaw_moment")
    twice = table_in_wind_axes(w.model_copy(update=dict(zip(names, once, strict=True))))
    assert twice == (w.side_force, w.lift_force, w.roll_moment, w.pitch_moment, w.yaw_moment)


def test_table_axes_is_refused_with_coefficients():
    from pipeline.errors import ConfigError

    with pytest.raises(ConfigError, match="table_axes"):
        scenario(AERO, "scenario.wind.table_axes=x_with_flow")


def test_the_moving_point_spectrum_keeps_the_variance_and_is_von_karmans_at_rest():
    """Cooper's moving-point spectrum: cos²θ S_u + sin²θ S_v with U → √(U² + V²) integrates to σ² at
    any train speed, and is the stationary along-wind spectrum when the train stands."""
    from scipy.integrate import quad

    from sim.turbulence import moving_point_psd, von_karman_u

    sigma, length, mean = 3.0, 40.0, 15.0
    for v in (0.0, 97.2):
        total = quad(lambda n, v=v: moving_point_psd(np.array([n]), sigma, length, mean, v)[0], 0, np.inf, limit=400)[0]
        assert total == pytest.approx(sigma**2, rel=1e-3)
    n = np.logspace(-3, 1, 50)
    assert np.allclose(moving_point_psd(n, sigma, length, mean, 0.0), von_karman_u(n, sigma, length, mean))
    # a running train sees the energy at higher frequencies: less below 0.05 Hz, more above 0.5 Hz
    fast = moving_point_psd(n, sigma, length, mean, 97.2)
    rest = von_karman_u(n, sigma, length, mean)
    assert np.all(fast[n < 0.05] < rest[n < 0.05]) and np.all(fast[n > 0.5] > rest[n > 0.5])


def test_en1991_annex_b_spectrum_keeps_the_variance_at_rest_and_moving():
    """EN 1991-1-4 (B.1), nS/σ² = 6.8 f_L/(1 + 10.2 f_L)^(5/3): its integral is σ² at rest, and the
    moving-point spectrum built on it keeps σ² too; at 0.1 Hz, U 15 m/s, L 40 m the standard's
    value nS/σ² = 6.8·0.267/(1 + 10.2·0.267)^(5/3) = 1.813/8.93 = 0.203."""
    from scipy.integrate import quad

    from sim.turbulence import en1991_u, moving_point_psd

    sigma, length, mean = 2.0, 40.0, 15.0
    rest = quad(lambda n: en1991_u(np.array([n]), sigma, length, mean)[0], 0, np.inf, limit=400)[0]
    moving = quad(lambda n: moving_point_psd(np.array([n]), sigma, length, mean, 97.2, "en1991")[0], 0, np.inf,
                  limit=400)[0]  # fmt: skip
    assert rest == pytest.approx(sigma**2, rel=1e-3) and moving == pytest.approx(sigma**2, rel=1e-3)
    assert 0.1 * en1991_u(np.array([0.1]), 1.0, length, mean)[0] == pytest.approx(0.203, abs=0.0005)


def test_realised_gusts_have_the_target_mean_variance_and_spectrum_over_many_seeds():
    """40 seeded 160 s gusts: mean ~0, the variance of the band realised, and Welch's estimate of the
    spectrum within its error of the target in every octave from 0.05 to 10 Hz."""
    from scipy.integrate import quad
    from scipy.signal import welch

    from sim.turbulence import moving_point_psd

    from .reference import realise_gust

    sigma, length, mean, v = 3.0, 40.0, 15.0, 97.2
    gusts = [realise_gust(sigma, length, mean, v, 160.0, seed) for seed in range(40)]
    u = np.stack([g.u for g in gusts])
    dt = gusts[0].dt
    T = u.shape[1] * dt
    band = quad(lambda n: moving_point_psd(np.array([n]), sigma, length, mean, v)[0], 1 / T, 0.5 / dt, limit=400)[0]
    assert abs(u.mean()) < 0.05 * sigma
    assert u.var(axis=1).mean() == pytest.approx(band, rel=0.05)
    f, p = welch(u, fs=1 / dt, nperseg=1024, axis=1)
    p = p.mean(axis=0)
    target = moving_point_psd(f[1:], sigma, length, mean, v)
    for lo in (0.05, 0.1, 0.2, 0.4, 0.8, 1.6, 3.2, 6.4):
        sel = (f[1:] >= lo) & (f[1:] < 2 * lo)
        assert p[1:][sel].mean() == pytest.approx(target[sel].mean(), rel=0.15), lo
    assert gusts[0](0.0) == gusts[0].u[0] and realise_gust(sigma, length, mean, v, 160.0, 0).u.tolist() == u[0].tolist()


def test_the_admittance_filters_each_gust_line_by_vickerys_formula_and_keeps_its_variance_budget():
    """With an admittance length ℓ the same seed's gust is the quasi-steady one with every Fourier line
    scaled by χ = 1 / (1 + (2nℓ/W)^(4/3)) (Vickery 1965); over 40 seeds its variance is the integral
    of χ²S within the estimator's error, less than without; a train's cars share it, a scenario's
    wind carries it to the gusts."""
    from scipy.integrate import quad

    from sim.turbulence import moving_point_psd, vickery_admittance
    from sim.wind import turbulent_gusts

    from .reference import realise_gust

    sigma, length, mean, v, ell = 3.0, 40.0, 15.0, 97.2, 9.5
    w = float(np.hypot(mean, v))
    plain = realise_gust(sigma, length, mean, v, 160.0, 3)
    felt = realise_gust(sigma, length, mean, v, 160.0, 3, admittance_length=ell)
    f = np.fft.rfftfreq(plain.u.size, plain.dt)
    ratio = np.abs(np.fft.rfft(felt.u)[1:]) / np.abs(np.fft.rfft(plain.u)[1:])
    np.testing.assert_allclose(ratio, np.sqrt(vickery_admittance(f[1:], ell, w)), rtol=1e-9)
    assert vickery_admittance(np.array([w / (2 * ell)]), ell, w)[0] == pytest.approx(0.25)  # χ = 1/2 at 2nℓ/W = 1
    u = np.stack([realise_gust(sigma, length, mean, v, 160.0, k, admittance_length=ell).u for k in range(40)])
    T = u.shape[1] * plain.dt
    band = quad(lambda n: moving_point_psd(np.array([n]), sigma, length, mean, v)[0]
                * vickery_admittance(np.array([n]), ell, w)[0], 1 / T, 0.5 / plain.dt, limit=400)[0]  # fmt: skip
    assert u.var(axis=1).mean() == pytest.approx(band, rel=0.05) and band < 0.9 * sigma**2
    gusty = ("scenario.wind.history.kind=turbulent", "scenario.wind.history.turbulence_intensity=0.2")
    sc = scenario(*gusty, "scenario.wind.history.admittance_length=9.5 m")
    (g,) = turbulent_gusts([sc.wind], [0.0], sc)
    (g0,) = turbulent_gusts([scenario(*gusty).wind], [0.0], scenario(*gusty))
    assert 0.5 * g0.u.std() < g.u.std() < g0.u.std()


def test_a_turbulent_wind_of_zero_intensity_is_the_steady_wind_bit_for_bit():
    from sim.simulate import simulate

    base = ("scenario.solver.end_time=2.5 s",)
    steady = simulate(scenario(*base))
    calm = simulate(scenario(*base, "scenario.wind.history.kind=turbulent"))
    assert steady.ok and calm.metrics == steady.metrics
    gusty = simulate(
        scenario(*base, "scenario.wind.history.kind=turbulent", "scenario.wind.history.turbulence_intensity=0.2")
    )
    assert gusty.metrics["derailment_coefficient"] != steady.metrics["derailment_coefficient"]


def test_the_cars_gusts_lag_the_head_cars_and_decorrelate_as_davenports_coherence_says():
    """Three cars 0, 25 and 400 m behind the head car in one field (350 km/h, 15 m/s, σ 3 m/s), 60
    seeds of 160 s: every car's gust keeps the moving-point variance; the car d behind meets the
    head car's field τ = d·V/W² later; and at zero lag on their own paths, the correlation of two
    cars' gusts is Σ S(n) γ(n, b) / Σ S(n) with γ = exp(−C n b / W), b = d·U/W, whatever their
    distance: 0.77 at 25 m, 0.24 at 400 m."""
    from sim.turbulence import moving_point_psd, realise_gusts

    sigma, length, mean, v, C = 3.0, 40.0, 15.0, 97.2, 10.0
    d = np.array([0.0, 25.0, 400.0])
    w = np.hypot(mean, v)
    runs = [realise_gusts(sigma, length, mean, v, 160.0, seed, d, decay=C) for seed in range(60)]
    u = np.stack([[g.u for g in r] for r in runs])  # (seed, car, sample), each on its own path's time
    var = u.var(axis=2).mean(axis=0)
    assert var[1] == pytest.approx(var[0], rel=0.05) and var[2] == pytest.approx(var[0], rel=0.05)
    g = runs[0]
    assert [g[j].t0 - g[0].t0 for j in (1, 2)] == pytest.approx(d[1:] * v / w**2, rel=1e-12)  # the lag τ
    n = np.fft.rfftfreq(u.shape[2], g[0].dt)[1:]
    S = moving_point_psd(n, sigma, length, mean, v)
    for j in (1, 2):
        theory = float(np.sum(S * np.exp(-C * n * d[j] * mean / w / w)) / np.sum(S))
        est = np.mean(
            np.sum(u[:, 0] * u[:, j], axis=1) / np.sqrt(np.sum(u[:, 0] ** 2, axis=1) * np.sum(u[:, j] ** 2, axis=1))
        )
        assert est == pytest.approx(theory, abs=0.04), (d[j], theory)
    assert float(np.sum(S * np.exp(-C * n * 25 * mean / w / w)) / np.sum(S)) == pytest.approx(0.77, abs=0.01)


def test_the_cars_of_a_train_meet_one_turbulent_field():
    """A three-car train in a turbulent wind runs, each car's own wind turbulent with the same field;
    a car whose turbulent wind names another field (here another seed) is refused, naming the car;
    a realisation seed reseeds every car's gusts."""
    from pipeline.errors import ConfigError
    from pipeline.study.config import load
    from sampling.realisations import with_track_seed
    from sim.simulate import simulate

    sets = [f"scenario.train.cars.{i}.wind.history.{k}" for i in range(3) for k in ("kind=turbulent",
            "turbulence_intensity=0.15")]  # fmt: skip
    with pytest.raises(ConfigError, match="train car 'tail': its turbulent wind .* differs from car 'head'"):
        load(CONFIGS / "three_car_quick.yaml", [*sets, "scenario.train.cars.2.wind.history.seed=4"])
    sc = load(CONFIGS / "three_car_quick.yaml", [*sets, "scenario.solver.end_time=0.6 s"]).experiment.build_scenario()
    assert {c.wind.history.seed for c in with_track_seed(sc, 9).train.cars} == {9}
    r = simulate(sc)
    assert r.ok and r.per_car is not None and len(r.per_car) == 3


def test_a_realisation_seed_draws_the_track_and_the_gusts_together():
    """Realisation k sets the track irregularity's seed and the turbulent wind's seed to k (common
    random numbers), from streams of their own; a smooth track with a turbulent wind still has
    realisations, a smooth track in a steady wind has none."""
    from sampling.realisations import RealisationError, with_track_seed

    gusty = ("scenario.wind.history.kind=turbulent", "scenario.wind.history.turbulence_intensity=0.15")
    sc = with_track_seed(scenario(*gusty), 5)
    assert sc.track.irregularity.seed == 5 and sc.wind.history.seed == 5
    smooth = scenario("scenario.track=tracks/straight_smooth.yaml", *gusty)
    assert with_track_seed(smooth, 6).wind.history.seed == 6
    with pytest.raises(RealisationError, match="not turbulent"):
        with_track_seed(scenario("scenario.track=tracks/straight_smooth.yaml"), 6)


def test_coefficients_read_from_a_csv_are_the_tables_own():
    """A wind-tunnel CSV (yaw_deg, side, lift, roll, pitch, yaw) gives the same coefficients as the
    YAML lists it was written from; a CSV without a column is refused, naming the column."""
    from pipeline.errors import ConfigError
    from pipeline.study.config import load

    a = load(CONFIGS / "quick.yaml", ["scenario.wind=loads/crh380a_aero_assumed.yaml"]).experiment.scenario.wind.aero
    b = load(CONFIGS / "quick.yaml", ["scenario.wind=loads/crh380a_aero_from_csv.yaml"]).experiment.scenario.wind.aero
    for k in ("side", "lift", "roll", "pitch", "yaw"):
        assert getattr(b, k) == getattr(a, k)
    assert b.yaw_angle == pytest.approx(a.yaw_angle, rel=1e-12) and "crh380a_aero_assumed.csv" in b.source
    with pytest.raises(ConfigError, match=r"columns \['pitch'\] missing"):
        wind = "{name: w, source: s, aero: {table: ../tests/data/aero_no_pitch.csv, reference_area: 10 m^2, "
        load(CONFIGS / "quick.yaml", [f"scenario.wind={wind}reference_length: 3 m}}}}"])


def test_a_stated_coefficient_uncertainty_draws_factors_of_its_size_per_realisation():
    """coefficient_uncertainty (relative σ per load component): over 4000 seeds each factor has mean
    1 and the stated σ (within 4 standard errors); zero σ leaves the loads bit for bit; a realisation
    seed draws the factors only when 'aero' is among its sources, the track seed then untouched."""
    from sampling.realisations import RobustSpec, with_track_seed
    from sim.wind import coefficient_factors, loads_at

    sc = scenario("scenario.wind.coefficient_uncertainty={side: 0.1, lift: 0.2, roll: 0.15, pitch: 0, yaw: 0.05}")
    f = np.array([np.concatenate(coefficient_factors(with_track_seed(sc, s).wind)) for s in range(4000)])
    sd = np.array([0.0, 0.1, 0.2, 0.15, 0.0, 0.05])  # x, side, lift | roll, pitch, yaw
    assert np.all(np.abs(f.mean(axis=0) - 1.0) <= 4 * sd / np.sqrt(4000) + 1e-12)
    assert f.std(axis=0, ddof=1) == pytest.approx(sd, rel=0.05, abs=1e-12)
    plain, zero = scenario(), scenario("scenario.wind.coefficient_uncertainty={}")
    for t in (1.0, 3.0):
        assert [x.tolist() for x in loads_at(zero.wind, t)] == [x.tolist() for x in loads_at(plain.wind, t)]
    only = with_track_seed(sc, 7, RobustSpec(track_seeds=(1,), sources=("aero",)).sources)
    assert only.wind.coefficient_uncertainty.seed == 7 and only.track.irregularity.seed == sc.track.irregularity.seed
    assert with_track_seed(sc, 7, ("track",)).wind.coefficient_uncertainty.seed == 0
