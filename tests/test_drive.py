"""Traction and braking (Jia et al. 2023): the train's speed follows Newton's second law,
the treads carry the drive, the couplings carry it between the cars."""

import numpy as np
import pytest

from pipeline.errors import ConfigError
from pipeline.study.config import load
from sim.motion import car_mass, effective_mass, reference_motion
from sim.parts.couplings import coupler_force
from sim.simulate import simulate

from .conftest import CONFIGS, scenario
from .reference import theoretical_acceleration

SMOOTH = ("scenario.track=tracks/straight_smooth.yaml", "scenario.wind.scale=0")
TRACTION = "scenario.drive={mode: traction, force: 5.75 kN}"
BRAKING = "scenario.drive={mode: braking, force: 30 kN}"
JIA_CARS = "scenario.train.cars=[{name: head}, {name: middle, motored: false}, {name: tail}]"  # no wind


def _run(*sets, end="2 s"):
    sc = scenario(*SMOOTH, f"scenario.solver.end_time={end}", *sets)
    r = simulate(sc, history=True)
    assert r.status == "ok", r.reason
    return sc, r


def _slope(t, y, after=1.0):
    sel = t >= after
    return np.polyfit(t[sel], y[sel], 1)[0]


@pytest.mark.parametrize("drive", [TRACTION, BRAKING])
def test_train_speed_changes_by_net_tread_force_over_its_mass(drive):
    """Constant tread forces on smooth straight track: the train's acceleration (measured from its
    speed, the wheelsets' own motion included) is the net force over the mass — with the
    wheelsets' rotary inertia I_yy/r0², whose spin speeds up or slows down with the train."""
    sc, r = _run(drive)
    h = r.history
    a = _slope(h["t"], h["train_speed"])
    v = sc.vehicle
    force = 4 * 5.75e3 if "traction" in drive else -30e3
    m_eff = car_mass(v) + 4 * v.wheelset.inertia_yy / v.geometry.wheel_radius**2
    assert effective_mass(sc) == pytest.approx(m_eff)
    assert a == pytest.approx(force / m_eff, rel=0.01)
    # without the rotary inertia (Jia et al.'s "theoretical" figure) the train would run ~3 % faster
    assert theoretical_acceleration(sc) == pytest.approx(force / car_mass(v))
    assert abs(a) < abs(theoretical_acceleration(sc))
    # the rails push the bodies with what accelerates them: Σ X = (m bodies) · a, the spins take the rest
    late = h["t"] >= 1.0
    x_total = h["X"][:, late].sum(axis=0).mean()
    assert x_total == pytest.approx(car_mass(v) * a, rel=0.02)
    assert r.train_speed_kmh["end"] == pytest.approx(sc.speed * 3.6 + a * 2.0 * 3.6, abs=0.2)


def test_driven_wheels_spin_faster_than_they_roll_and_braked_wheels_slower():
    """The drive's torque turns into a tread force through creep: a driven wheel turns faster than
    V/r0, a braked one slower (longitudinal creepage of the sign of the force)."""
    for drive, sign in ((TRACTION, 1.0), (BRAKING, -1.0)):
        _, r = _run(drive, end="1.5 s")
        x = r.history["X"][:, -30:].mean(axis=1)  # every wheel, forward positive
        assert np.all(sign * x > 0.0)


def test_without_a_drive_the_speed_stays_constant():
    """No drive: the reference motion is the constant scenario speed, the wheelsets keep to it."""
    sc, r = _run(end="0.5 s")
    assert sc.drive is None and reference_motion(sc).constant and r.train_speed_kmh is None
    assert np.abs(r.history["train_speed"] - sc.speed).max() < 1e-3  # m/s


def test_a_braking_that_would_stop_the_train_is_refused_with_its_figures():
    with pytest.raises(ConfigError) as e:
        load(CONFIGS / "quick.yaml", ["scenario.drive={mode: braking, force: 900 kN}", "scenario.solver.end_time=20 s"])
    msg = str(e.value)
    assert "drive" in msg and "km/h" in msg and "end_time" in msg
    with pytest.raises(ConfigError, match="force"):
        load(CONFIGS / "quick.yaml", ["scenario.drive={mode: braking, force: -3 kN}"])
    with pytest.raises(ConfigError, match="mode"):
        load(CONFIGS / "quick.yaml", ["scenario.drive={mode: coast, force: 3 kN}"])


@pytest.mark.slow
def test_couplers_pull_the_trailer_and_a_fixed_train_moves_as_one_body():
    """Head and tail cars motored, the middle a trailer (Jia et al.): in steady traction the two
    couplers together give the middle car its share of the acceleration — each beyond its
    backlash, following its stiffness — and a fixed connection keeps the car bodies together."""
    sc, r = _run("scenario.train=trains/crh380a_three_car_ivs.yaml", JIA_CARS, TRACTION, end="3 s")
    h, cp = r.history, sc.train.couplings[0]
    a = _slope(h["t"], h["train_speed"])
    assert a == pytest.approx(8 * 5.75e3 / effective_mass(sc), rel=0.01)
    # each car body's coupling points: its centre's x plus its pitch θ times the points' height
    # below the centre (a rotation about y moves a point at height dz by θ·dz along x)
    dz = cp.height - sc.vehicle.carbody.cg_height
    x = {name: c["longitudinal"] + c["pitch"] * dz for name, c in h["carbody_per_car"].items()}
    late = h["t"] >= 2.0
    pull = coupler_force((x["head"] - x["middle"])[late], 0.0, cp.coupler_stiffness, cp.backlash)
    push = coupler_force((x["tail"] - x["middle"])[late], 0.0, cp.coupler_stiffness, cp.backlash)
    share = effective_mass(sc) / 3 * a
    assert pull.mean() + push.mean() == pytest.approx(share, rel=0.01)
    assert pull.mean() > 0.2 * share and push.mean() > 0.2 * share  # both couplers beyond their backlash

    sc, r = _run("scenario.train=trains/crh380a_three_car_fixed.yaml", JIA_CARS, TRACTION, end="3 s")
    x = np.array([c["longitudinal"] + c["pitch"] * dz for c in r.history["carbody_per_car"].values()])
    gap = x[:-1] - x[1:]  # front car's coupling point ahead of the next car's [m]
    assert np.abs(gap).max() < 5e-5  # m: the car bodies move as one, within 0.05 mm
    # ... and the stand-in spring deflects by the force it carries, half the trailer's share each
    k_fixed = sc.train.couplings[0].fixed_stiffness
    late = r.history["t"] >= 2.0
    assert gap[0, late].mean() == pytest.approx(share / 2 / k_fixed, rel=0.1)
    assert gap[1, late].mean() == pytest.approx(-share / 2 / k_fixed, rel=0.1)


def test_a_freely_spinning_wheelset_carries_no_net_tread_force():
    """Torque balance about the axle: a wheelset that spins freely (no drive torque) and runs
    steadily cannot take a net longitudinal force from the rails, X_L + X_R ≈ 0 (to the rolling
    radius difference, r_L X_L = −r_R X_R), even in flange contact where the two wheels' rolling
    radii differ most. With the spin fixed at V/r0 the rails hold the wheelset against its
    rolling-radius difference and the sum is not zero."""
    sets = ("scenario.track=tracks/straight_smooth.yaml", "scenario.solver.end_time=3 s")
    for spin in ("free", "fixed"):
        r = simulate(scenario(*sets, f"scenario.solver.wheelset_spin={spin}"), history=True)
        assert r.status == "ok", r.reason
        x = r.history["X"][:, -60:].mean(axis=1).reshape(4, 2)  # (wheelset, L/R) [N]
        net, scale = np.abs(x.sum(axis=1)), np.abs(x).max(axis=1)
        if spin == "free":
            assert np.all(net <= 0.05 * scale + 20.0)
        else:
            assert net.max() > 1e3  # N: the flanging wheelset is held against its rolling-radius difference


def test_the_curve_run_time_follows_the_braking_train():
    """A speed search on a curve sets the run time so the train reaches half the exit transition;
    braking, it needs longer than at constant speed, as far as its reference motion says."""
    from sim.transforms import train_length, with_speed

    sc = scenario("scenario.track=tracks/curve_r7000_jia_tbt3352.yaml", BRAKING)
    out = with_speed(sc, 250 / 3.6)
    lay = sc.track.layout.for_speed(250 / 3.6)
    route = lay.approach + lay.transition_in + lay.circle + 0.5 * lay.transition_out + train_length(sc)
    assert reference_motion(out).distance(out.solver.end_time) == pytest.approx(route, rel=1e-3)
    assert out.solver.end_time > route / (250 / 3.6)


def test_a_lighter_trailer_accelerates_the_train_by_its_own_mass(tmp_path):
    """Head and tail cars motored, the middle one a 15 % lighter trailer of its own vehicle file:
    the train accelerates at the traction over the train's own effective mass (1 %), which is
    lighter than three head cars by the trailer's missing mass."""
    from .test_train import _train_with_own_vehicles

    sets = (_train_with_own_vehicles(tmp_path, 0.85), "scenario.train.cars.1.motored=false", "scenario.wind.scale=0")
    sc, r = _run(*sets, TRACTION, end="3 s")
    m_eff = effective_mass(sc)
    three_heads = 3 * (car_mass(sc.vehicle) + 4 * sc.vehicle.wheelset.inertia_yy / sc.vehicle.geometry.wheel_radius**2)
    assert three_heads - m_eff == pytest.approx(0.15 * sc.vehicle.carbody.mass, rel=1e-9)
    a = _slope(r.history["t"], r.history["train_speed"])
    assert a == pytest.approx(8 * 5.75e3 / m_eff, rel=0.01)
