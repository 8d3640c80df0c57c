"""Kim, Song & Koo (2021): 2-D quarter-vehicle model of crosswind wheel unloading.

Nine-equation static equilibrium of car body (2), bogie (1) and wheelset (0), each with
lateral x, vertical y and roll θ, under a steady wind force Pt at angle φw above horizontal,
acting d above and l beside the body centre of gravity, on straight track or a curve given as
an uncompensated lateral acceleration (the equilibrium of Kim, Song & Koo's 2-D quarter model).
Spring forces are linear in the displacements, so the system is solved exactly as a 9×9
linear system. The paper's letters (P lateral, Q vertical) are converted: here P is vertical.
The harmonic part: natural frequencies of the body on the secondary suspension and the
single-degree-of-freedom amplification of a wind Pt + Fw sin ωt, superposed on the static
solution.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..units import GRAVITY


@dataclass(frozen=True)
class QuarterModel:
    """Quarter-vehicle data, SI (masses kg, inertias kg·m², lengths m, stiffnesses N/m)."""

    m0: float
    I0: float
    m1: float
    I1: float
    m2: float
    I2: float
    h0: float
    h1u: float
    h1l: float
    h2: float
    e0: float
    e1: float
    e2: float
    d: float
    l: float
    k0l: float
    k0v: float
    k1l: float
    k1v: float
    k2l: float
    k2v: float


def _forces(q: QuarterModel, u: np.ndarray) -> dict[str, float]:
    x2, y2, t2, x1, y1, t1, x0, y0, t0 = u
    return {
        "F_H2": q.k2l * (x2 - x1 - q.h2 * t2 + q.h1u * t1),
        "F_RV2": q.k2v * (y2 - y1 + q.e2 * t2 - q.e2 * t1),
        "F_LV2": q.k2v * (y2 - y1 - q.e2 * t2 + q.e2 * t1),
        "F_H1": q.k1l * (x1 - x0 - q.h1l * t1),
        "F_RV1": q.k1v * (y1 - y0 + q.e1 * t1 - q.e1 * t0),
        "F_LV1": q.k1v * (y1 - y0 - q.e1 * t1 + q.e1 * t0),
        "R_H": q.k0l * (x0 - q.h0 * t0),
        "R_RV": q.k0v * (y0 + q.e0 * t0),
        "R_LV": q.k0v * (y0 - q.e0 * t0),
    }


def _residual(q: QuarterModel, u, pt, phi_w, c, s, extra_lateral):
    f = _forces(q, u)
    cw, sw = math.cos(phi_w), math.sin(phi_w)
    return np.array(
        [
            pt * cw + q.m2 * c - 2 * f["F_H2"],
            q.m2 * s - pt * sw - f["F_RV2"] - f["F_LV2"],
            pt * (q.d * cw + q.l * sw) + 2 * f["F_H2"] * q.h2 + (f["F_LV2"] - f["F_RV2"]) * q.e2,
            q.m1 * c + 2 * f["F_H2"] - 2 * f["F_H1"],
            q.m1 * s + f["F_RV2"] + f["F_LV2"] - f["F_RV1"] - f["F_LV1"],
            2 * f["F_H2"] * q.h1u
            + (f["F_RV2"] - f["F_LV2"]) * q.e2
            + 2 * f["F_H1"] * q.h1l
            + (f["F_LV1"] - f["F_RV1"]) * q.e1,
            2 * f["F_H1"] + q.m0 * c + extra_lateral - f["R_H"],
            q.m0 * s + f["F_LV1"] + f["F_RV1"] - f["R_RV"] - f["R_LV"],
            f["R_H"] * q.h0 + (f["F_RV1"] - f["F_LV1"]) * q.e1 + (f["R_LV"] - f["R_RV"]) * q.e0,
        ]
    )


def static_unloading(
    q: QuarterModel,
    wind_force: float,
    *,
    wind_angle: float = 0.0,
    lateral_acceleration: float = 0.0,
    running_derailment_coefficient: float = 0.0,
) -> dict:
    """Static solution for a wind force ``wind_force`` [N] on this quarter model (already the
    quarter share), wind angle [rad] above horizontal, uncompensated lateral acceleration
    [m/s²] in the wind direction, and a running derailment coefficient converted into an extra
    lateral force at the wheelset (coefficient × static wheel load)."""
    c, s = lateral_acceleration, GRAVITY
    wheel_load0 = 0.5 * (q.m0 + q.m1 + q.m2) * GRAVITY
    extra = running_derailment_coefficient * wheel_load0
    r0 = _residual(q, np.zeros(9), wind_force, wind_angle, c, s, extra)
    J = np.column_stack([_residual(q, e, wind_force, wind_angle, c, s, extra) - r0 for e in np.eye(9)])
    u = np.linalg.solve(J, -r0)
    f = _forces(q, u)
    ratio = (f["R_RV"] - f["R_LV"]) / (f["R_RV"] + f["R_LV"])
    return {
        "unloading_ratio": float(abs(ratio)),
        "signed_unloading_ratio": float(ratio),
        "wheel_forces_N": {
            "right_vertical": float(f["R_RV"]),
            "left_vertical": float(f["R_LV"]),
            "lateral": float(f["R_H"]),
        },
        "displacements": dict(
            zip(
                ["x2_m", "y2_m", "theta2_rad", "x1_m", "y1_m", "theta1_rad", "x0_m", "y0_m", "theta0_rad"],
                map(float, u),
                strict=True,
            )
        ),
        "spring_forces_N": {k: float(v) for k, v in f.items()},
    }


def natural_frequencies(q: QuarterModel) -> dict:
    """Lower (lateral sway) and upper (roll) natural frequency [Hz] of the body on the
    secondary suspension: ω² = ½[(A+B+C) ∓ √((A+B+C)² − 4AC)]."""
    A = 2 * q.k2l / q.m2
    B = 2 * q.k2l * q.h2**2 / q.I2
    C = 2 * q.k2v * q.e2**2 / q.I2
    root = math.sqrt((A + B + C) ** 2 - 4 * A * C)
    w1, w2 = math.sqrt(0.5 * (A + B + C - root)), math.sqrt(0.5 * (A + B + C + root))
    return {"lateral_hz": w1 / (2 * math.pi), "roll_hz": w2 / (2 * math.pi)}


def amplification(frequency_hz: float, natural_hz: float, damping_ratio: float) -> tuple[float, float]:
    """Amplitude ratio X·k/F0 = 1/√((1 − r²)² + (2ζr)²) and phase δ [rad] of a 1-DOF system."""
    r = frequency_hz / natural_hz
    ratio = 1.0 / math.sqrt((1 - r * r) ** 2 + (2 * damping_ratio * r) ** 2)
    return ratio, math.atan2(2 * damping_ratio * r, 1 - r * r)


def harmonic_unloading(
    q: QuarterModel,
    mean_force: float,
    fluctuation_force: float,
    frequency_hz: float,
    damping_ratio: float = 0.0,
    *,
    mode: str = "lateral",
    **static_kw,
) -> dict:
    """Peak unloading for a wind Pt + Fw sin ωt: the static solution of Pt plus the
    fluctuating part's static unloading amplified by the 1-DOF factor of the chosen mode."""
    fn = natural_frequencies(q)[f"{mode}_hz"]
    ratio, phase = amplification(frequency_hz, fn, damping_ratio)
    base = static_unloading(q, mean_force, **static_kw)
    with_fw = static_unloading(q, mean_force + fluctuation_force, **static_kw)
    dyn = ratio * (with_fw["signed_unloading_ratio"] - base["signed_unloading_ratio"])
    return {
        "unloading_ratio": float(abs(base["signed_unloading_ratio"] + dyn)),
        "amplitude_ratio": float(ratio),
        "phase_rad": float(phase),
        "natural_frequency_hz": float(fn),
        "static_unloading_ratio": base["unloading_ratio"],
    }
