"""Published closed-form formulas (Kim, Song & Koo 2021; Hosoi & Tanifuji 2012; Nadal)."""

from __future__ import annotations

import math


def wind_force(speed: float, *, cy: float, area: float, density: float = 1.275) -> float:
    """Side force F = Cy·A·ρ·v²/2 [N] for wind speed [m/s], area [m²], density [kg/m³]."""
    return 0.5 * cy * area * density * speed**2


def relative_wind(wind_speed: float, wind_angle: float, train_speed: float) -> tuple[float, float]:
    """Relative wind speed u [m/s] and yaw angle β [rad] for natural wind w at angle α to the
    track and train speed v (Hosoi & Tanifuji): u = √(w² + v² + 2wv cos α),
    β = arccos((w cos α + v)/u)."""
    u = math.sqrt(wind_speed**2 + train_speed**2 + 2 * wind_speed * train_speed * math.cos(wind_angle))
    return u, math.acos(max(-1.0, min(1.0, (wind_speed * math.cos(wind_angle) + train_speed) / u)))


def nadal(flange_angle: float, friction: float) -> float:
    """Nadal's limit (Q/P) = (tan γ − μ)/(1 + μ tan γ), γ flange angle [rad]."""
    t = math.tan(flange_angle)
    return (t - friction) / (1 + friction * t)


def hosoi_lateral_friction(
    friction: float, attack_angle: float, normal_force: float, *, eps: float = 1.5, kappa_coeff: float = 1030.0
) -> float:
    """Effective lateral friction f_y/N = μ·(κψ/N)/[μ^ε + (κψ/N)^ε]^(1/ε) with
    κ/N = 1030·N^(-1/3) (Hertz contact at the flange; N in newtons), ψ attack angle [rad];
    scalars or numpy arrays."""
    import numpy as np

    k = kappa_coeff * np.power(normal_force, -1.0 / 3.0) * np.maximum(attack_angle, 0.0)
    f = friction * k / (friction**eps + k**eps) ** (1.0 / eps)
    return float(f) if np.ndim(f) == 0 else f


def hosoi_critical(
    flange_angle: float, friction: float, attack_angle: float, normal_force: float, wheelset_roll: float = 0.0
) -> float:
    """Attack-angle-modified critical derailment coefficient (Hosoi & Tanifuji):
    (Q/P)_cri = (tan(γ+φ) − f_y/N)/(1 + (f_y/N)·tan(γ+φ))."""
    import numpy as np

    f = hosoi_lateral_friction(friction, attack_angle, normal_force)
    t = np.tan(flange_angle + wheelset_roll)
    out = (t - f) / (1 + f * t)
    return float(out) if np.ndim(out) == 0 else out
