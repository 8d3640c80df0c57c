"""Curved track with cant: geometry, and the forces a curve must produce."""

import numpy as np
import pytest

from sim.model import contact_setup
from sim.params import CurveLayout
from sim.simulate import simulate
from sim.track import LAYOUT_CHANNELS, layout_geometry

from .conftest import scenario

G = 9.81
V_KMH = 250.0
CURVE = (
    "scenario.track=tracks/straight_smooth.yaml",
    "scenario.wind=loads/no_wind.yaml",
    f"scenario.speed={V_KMH} km/h",
    "scenario.solver.end_time=5.5 s",
    "scenario.track.layout.kind=curve",
    "scenario.track.layout.direction=left",
    "scenario.track.layout.radius=4000 m",
    "scenario.track.layout.approach=10 m",
    "scenario.track.layout.transition_in=100 m",
    "scenario.track.layout.circle=300 m",
    "scenario.track.layout.transition_out=100 m",
)


def _run(*extra):
    sc = scenario(*CURVE, *extra)
    r = simulate(sc, history=True)
    assert r.status == "ok", r.reason
    h = r.history
    window = h["t"] > 4.0  # every wheelset well inside the circle, transients from the transition gone
    return sc, r, h, window


def _mass_height(sc):
    v = sc.vehicle
    parts = [(v.carbody.mass, v.carbody.cg_height), (2 * v.bogie.mass, v.bogie.cg_height)]
    parts.append((4 * v.wheelset.mass, v.geometry.wheel_radius))
    return sum(m for m, _ in parts), sum(m * h for m, h in parts)


def test_layout_heading_versine_and_balance_cant():
    lay = CurveLayout(
        radius="2000 m", approach="10 m", transition_in="100 m", circle="200 m", transition_out="100 m",
        balance_speed="250 km/h",
    )  # fmt: skip
    geo = layout_geometry(lay, 600.0)
    # heading turned at the exit: half of each transition plus the circle, over R
    assert geo.heading[-1] == pytest.approx((50 + 200 + 50) / 2000, rel=1e-3)
    # balance cant h = S sin(atan(V²/(R g))) (≈ V² S / (R g), Jia et al. 2023)
    v = V_KMH / 3.6
    assert lay.cant_height == pytest.approx(1.5 * np.sin(np.arctan(v**2 / (2000 * G))), rel=1e-9)
    assert lay.cant_height == pytest.approx(v**2 * 1.5 / (2000 * G), rel=0.04)  # small-angle form
    # inside the circle the centre line bends with curvature 1/R: second difference of Y
    g = geo.at(np.array([200.0, 210.0, 220.0]))
    assert (g["lateral"][0] - 2 * g["lateral"][1] + g["lateral"][2]) / 100.0 == pytest.approx(1 / 2000, rel=1e-3)
    assert g["roll"][1] == pytest.approx(-np.arcsin(lay.cant_height / 1.5), rel=1e-9)  # left curve: right rail up
    # the compiled per-step lookup reads the same geometry, to the last bit, at any route position
    X = np.random.default_rng(3).uniform(-5.0, 610.0, 7)
    assert np.array_equal(geo.at_few(X), np.stack([geo.at(X)[n] for n in LAYOUT_CHANNELS]))
    assert [geo.segment(x) for x in (5, 50, 200, 350, 500)] == [
        "approach", "transition in", "circle", "transition out", "exit",
    ]  # fmt: skip


@pytest.mark.slow
def test_balanced_cant_leaves_no_net_lateral_force_nor_unloading():
    sc, r, h, w = _run("scenario.track.layout.balance_speed=250 km/h")
    p_st = r.static_wheel_load_kN * 1e3
    P, Q = h["P"][:, w], h["Q"][:, w]
    assert abs(Q.sum(axis=0).mean()) < 0.005 * p_st  # the pseudo-forces cancel
    assert np.abs(Q[0::2] + Q[1::2]).max() < 0.1 * p_st  # only the bogies' steering forces remain
    assert (np.abs(P[0::2] - P[1::2]) / 2).max() < 0.05 * p_st  # no load transfer to the outer rail
    # the straight car body spans the chord between the bogie centres: measured from the track
    # centre line below it, it sits inwards by the versine a²/(2R) with the suspension unloaded
    a_b = sc.vehicle.geometry.semi_bogie_distance
    assert h["carbody_lateral"][w].mean() == pytest.approx(a_b**2 / (2 * 4000.0), abs=1.5e-3)
    loc = r.max_location["wheelset_lateral_force_kN"]
    assert loc["segment"] in ("transition in", "circle", "transition out") and loc["track_position_m"] > 0


@pytest.mark.slow
def test_cant_deficiency_loads_the_outer_wheels_by_the_quasi_static_amount():
    sc, r, h, w = _run("scenario.track.layout.cant=0 mm")
    mass, mh = _mass_height(sc)
    a = (V_KMH / 3.6) ** 2 / 4000.0  # uncompensated lateral acceleration [m/s²]
    P, Q = h["P"][:, w], h["Q"][:, w]
    # the rails carry the centrifugal force towards the centre (+y for a left curve)
    assert Q.sum(axis=0).mean() == pytest.approx(mass * a, rel=0.03)
    outer, inner = P[1::2], P[0::2]  # right rail is the outer one
    assert np.all(outer.mean(axis=1) > inner.mean(axis=1))
    # moment balance about the centre line: a rigid vehicle transfers Σ m h a / b0; the
    # suspension rolls the body outwards, which adds to it
    b0 = contact_setup(sc)[0].half_contact_span
    rigid = mh * a / b0
    transfer = (outer.sum(axis=0) - inner.sum(axis=0)).mean()
    assert 1.0 < transfer / rigid < 1.4


def test_a_curve_by_speed_group_gives_each_train_its_groups_cant_and_transitions():
    """Jia et al. (2023) Table 2 for R 7000 m: 105 mm / 220 m up to 250 km/h, 151 mm / 350 m at
    300 km/h, 175 mm / 590 m at 350 km/h (and above)."""
    from sim.transforms import with_speed

    sc = scenario("scenario.track=tracks/curve_r7000_jia_tbt3352.yaml")
    lay = sc.track.layout
    for kmh, cant, trans in ((150, 0.105, 220.0), (250, 0.105, 220.0), (260, 0.151, 350.0), (350, 0.175, 590.0),
                             (400, 0.175, 590.0)):  # fmt: skip
        c = lay.for_speed(kmh / 3.6)
        assert (c.cant, c.transition_in, c.transition_out) == pytest.approx((cant, trans, trans))
    # a speed search's run covers the group's own transitions
    s = with_speed(sc, 250 / 3.6)
    assert s.solver.end_time == pytest.approx((50 + 220 + 200 + 110 + 2 * (8.75 + 1.25)) / (250 / 3.6), rel=1e-6)


def test_speed_groups_are_refused_with_a_fixed_cant_or_out_of_order():
    from pipeline.errors import ConfigError

    track = "scenario.track=tracks/curve_r7000_jia_tbt3352.yaml"
    with pytest.raises(ConfigError, match="leave out"):
        scenario(track, "scenario.track.layout.cant=100 mm")
    with pytest.raises(ConfigError, match="increasing up_to"):
        scenario(
            track,
            "scenario.track.layout.speed_groups=[{up_to: 300 km/h, cant: 151 mm, transition: 350 m}, "
            "{up_to: 250 km/h, cant: 105 mm, transition: 220 m}]",
        )
