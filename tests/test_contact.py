"""Contact geometry, Hertz and creep-law facts."""

import math

import numpy as np
import pytest

from sim.contact.geometry import tabulate
from sim.contact.hertz import hertz_contact, kalker_coefficients
from sim.contact.law import ContactConstants
from sim.contact.profiles import load_profile

from .conftest import CONFIGS
from .reference import wheel_force


@pytest.fixture(scope="module")
def table():
    w = load_profile(CONFIGS / "profiles/MBench_S1002_v3.prw", "wheel")
    r = load_profile(CONFIGS / "profiles/MBench_UIC60_v3.prr", "rail")
    return tabulate(w, r, track_gauge=1.435, flange_back_spacing=1.360)


def test_profiles_point_the_right_way():
    w = load_profile(CONFIGS / "profiles/MBench_S1002_v3.prw", "wheel")
    r = load_profile(CONFIGS / "profiles/MBench_UIC60_v3.prr", "rail")
    # flange (lowest wheel point) lies towards the track centre (-y for the left wheel)
    assert w.y[np.argmin(w.z)] < -0.04
    # rail head is crowned upward: the top is near the middle, the flanks far below
    assert abs(r.y[np.argmax(r.z)]) < 0.01 and r.z.min() < -0.03


def test_manchester_benchmark_anchors(table):
    """S1002/UIC60, gauge 1435 mm: centred contact angle 0.029 rad, flange contact of the
    wheel at a lateral shift of 6.5 mm (contact angle 1.159 rad) - published anchors."""
    i0 = int(np.argmin(np.abs(table.shift)))
    assert table.contact_angle[i0] == pytest.approx(0.029, abs=0.008)
    assert table.flange_contact_shift() * 1e3 == pytest.approx(6.5, abs=0.5)
    k = int(np.argmin(np.abs(table.shift - 0.0075)))
    assert table.contact_angle[k] == pytest.approx(1.159, abs=0.1)
    # rolling radius grows towards the flange (the effect that steers a wheelset)
    assert np.all(np.diff(table.radius_change[(table.shift > -0.005) & (table.shift < 0.006)]) >= -1e-6)


def test_hertz_circular_contact_matches_closed_form():
    # crossed cylinders of equal radius R: equivalent sphere R, a = (3NR/(4E*))^(1/3), δ = a²/R
    E, nu, N, R = 2.1e11, 0.3, 1e4, 0.5
    h = hertz_contact(
        wheel_radius=R,
        rail_crown_radius=R,
        wheel_transverse_radius=math.inf,
        young_modulus=E,
        poisson_ratio=nu,
        normal_force=N,
    )
    e_star = E / (2 * (1 - nu**2))
    a = (3 * N * R / (4 * e_star)) ** (1 / 3)
    assert h.a_ref == pytest.approx(a, rel=1e-6) and h.b_ref == pytest.approx(a, rel=1e-6)
    assert h.delta_ref == pytest.approx(a * a / R, rel=1e-6)
    assert h.c_hertz == pytest.approx(N / (a * a / R) ** 1.5, rel=1e-6)


def test_kalker_limits():
    c11, c22, _ = kalker_coefficients(0.1, 1.0)  # a/b = 0.1, ν = 0.25
    assert c11 == pytest.approx(math.pi**2 / (4 * 0.75), rel=0.02)
    assert c22 == pytest.approx(math.pi**2 / 4, rel=0.03)


def _constants(mu=0.3):
    return ContactConstants(
        speed=97.2,
        wheel_radius=0.43,
        half_span=0.75,
        c_hertz=9.1e10,
        damping=0.0,
        damping_depth=1e-6,
        friction=mu,
        shear_modulus=8.2e10,
        ab_per_delta=0.36,
        c11=4.4,
        c22=4.0,
        c23=1.8,
    )


def _kin(**kw):
    base = {"xd": 0.0, "z": 0.0, "roll": 0.0, "yaw": 0.0, "yd": 0.0, "zd": 0.0, "rolld": 0.0, "yawd": 0.0}
    base.update(kw)
    return base


GEO = {"rise": 8e-5, "sin_delta": 0.0, "cos_delta": 1.0, "dr": 0.0, "e": 0.0}
RAIL = {"z": 0.0, "zd": 0.0, "yd": 0.0}


def test_hertz_normal_force_and_lift_off():
    k = _constants()
    f = wheel_force(1.0, k, _kin(), GEO, RAIL)
    assert f["N"] == pytest.approx(9.1e10 * 8e-5**1.5, rel=1e-9)
    lifted = wheel_force(1.0, k, _kin(z=1e-3), GEO, RAIL)
    assert lifted["N"] == 0.0 and lifted["Fy"] == 0.0 and lifted["Fz"] == 0.0


def test_creep_force_linear_then_saturates_at_mu_n():
    k = _constants()
    small = wheel_force(1.0, k, _kin(yaw=1e-6), GEO, RAIL)
    smaller = wheel_force(1.0, k, _kin(yaw=0.5e-6), GEO, RAIL)
    assert small["Fy"] == pytest.approx(2 * smaller["Fy"], rel=1e-3)  # Kalker linear range
    big = wheel_force(1.0, k, _kin(yaw=0.05), GEO, RAIL)
    n = big["N"]
    assert math.hypot(big["Fx"], big["Fy"]) == pytest.approx(k.friction * n, rel=1e-6)


def test_the_solver_and_the_metrics_read_the_same_forces():
    """One kernel: the vertical force the solver's contact element applies to each wheelset equals
    the sum of the two wheels' P the post-processing reads, at an arbitrary state off rest."""
    from sim.metrics import wheel_forces
    from sim.model import build

    from .conftest import scenario

    b = build(scenario("scenario.solver.end_time=0.1 s"))
    uf = next(f for f in b.keep_alive if getattr(f, "__name__", "") == "uf")
    rng = np.random.default_rng(3)
    q = rng.normal(0.0, [1e-3, 2e-3, 2e-5, 1e-4, 0.0, 1e-3], (4, 6))
    v = rng.normal(0.0, [1e-2, 2e-2, 1e-3, 1e-3, 0.0, 1e-2], (4, 6))
    gen = np.asarray(uf(None, 0.0, 0, q.ravel(), v.ravel())).reshape(4, 6)
    f = wheel_forces(b, np.zeros(1), q[:, None, :], v[:, None, :])
    np.testing.assert_allclose(gen[:, 2], f["P"][0::2, 0] + f["P"][1::2, 0], rtol=1e-12)
    np.testing.assert_allclose(gen[:, 1], f["Q"][0::2, 0] + f["Q"][1::2, 0], rtol=1e-12, atol=1e-9)
